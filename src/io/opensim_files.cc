#include "io/opensim_files.h"

#include <cmath>
#include <initializer_list>
#include <string_view>

#include "core/error.h"
#include "io/frame_csv.h"

namespace ellitrack::io {
namespace {

constexpr double kTimeTolerance_s = 1e-3;

std::string Number(double value, int decimals) { return FormatCsvValue(value, decimals); }

std::string Line(int row) { return "line " + std::to_string(row + 2); }

// Appends piece by piece (GCC 12 warns falsely on chains of string temporaries).
void Append(std::string& text, std::initializer_list<std::string_view> pieces) {
  for (std::string_view p : pieces) text.append(p);
}

}  // namespace

void RequireIncreasingTimes(const std::string& path, const std::vector<double>& times) {
  for (std::size_t i = 0; i < times.size(); ++i)
    if (!std::isfinite(times[i]) || (i > 0 && !(times[i] > times[i - 1])))
      throw InputError(path, Line(static_cast<int>(i)) + ": time",
                       std::isfinite(times[i]) ? "not after the row before's (" + Number(times[i - 1], 6) + " s)"
                                               : std::string("not a finite number"));
}

double RowRate(const std::string& path, const std::vector<int>& frames, const std::vector<double>& times) {
  if (frames.size() != times.size()) throw InvalidArgument("RowRate: frames and times differ in size");
  RequireIncreasingTimes(path, times);
  if (frames.size() < 2)
    throw InputError(path, Line(0) + ": time", "one row: the frame rate cannot be found from the times (give --rate)");
  const double span_frames = frames.back() - frames.front(), span_s = times.back() - times.front();
  if (!(span_frames > 0))
    throw InputError(path, Line(static_cast<int>(frames.size()) - 1) + ": frame", "the frames do not increase");
  const double rate = span_frames / span_s;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double expected = times.front() + (frames[i] - frames.front()) / rate;
    if (!(std::abs(times[i] - expected) <= kTimeTolerance_s))
      throw InputError(path, Line(static_cast<int>(i)) + ": time",
                       Number(times[i], 6) + " s, but at the first and last rows' rate (" + Number(rate, 3) +
                           " fps) frame " + std::to_string(frames[i]) + " is at " + Number(expected, 6) +
                           " s: the rows are not at one frame rate (give --rate)");
  }
  return rate;
}

std::string TrcText(const JointsTable& joints, double rate, TrcAxes axes, const std::string& file_name) {
  if (joints.rows.empty()) throw InvalidArgument("TrcText: no rows");
  if (!(rate > 0) || !std::isfinite(rate)) throw InvalidArgument("TrcText: the rate must be > 0 and finite");
  const std::size_t n = joints.joint_names.size();
  const std::string fps = Number(rate, 6);
  const std::string frames = std::to_string(joints.rows.size()), first = std::to_string(joints.rows.front().frame + 1);
  std::string text;
  const auto add = [&text](std::initializer_list<std::string_view> pieces) { Append(text, pieces); };
  add({"PathFileType\t4\t(X/Y/Z)\t", file_name, "\n"});
  add({"DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"});
  add({fps, "\t", fps, "\t", frames, "\t", std::to_string(n), "\tm\t", fps, "\t", first, "\t", frames, "\n"});
  add({"Frame#\tTime"});
  for (const std::string& name : joints.joint_names) add({"\t", name, "\t\t"});
  add({"\n\t"});
  for (std::size_t j = 1; j <= n; ++j) {
    const std::string k = std::to_string(j);
    add({"\tX", k, "\tY", k, "\tZ", k});
  }
  add({"\n\n"});
  for (const JointsRow& row : joints.rows) {
    add({std::to_string(row.frame + 1), "\t", Number(row.time, 6)});
    for (const glm::dvec3& c : row.centres) {
      const glm::dvec3 p = axes == TrcAxes::kYUp ? glm::dvec3(c.x, c.z, -c.y) : c;
      for (int a = 0; a < 3; ++a) add({"\t", std::isnan(p[a]) ? std::string("NaN") : Number(p[a], kMetreDecimals)});
    }
    add({"\n"});
  }
  return text;
}

std::string MotText(const PoseTable& poses, const std::string& name) {
  if (poses.rows.empty()) throw InvalidArgument("MotText: no rows");
  std::string text;
  Append(text, {name, "\nversion=1\nnRows=", std::to_string(poses.rows.size()), "\nnColumns=",
                std::to_string(poses.dof_names.size() + 1), "\ninDegrees=yes\nendheader\ntime"});
  for (const std::string& dof : poses.dof_names) Append(text, {"\t", dof});
  Append(text, {"\n"});
  for (const PoseRow& row : poses.rows) {
    Append(text, {Number(row.time, 6)});
    for (std::size_t d = 0; d < row.dof.size(); ++d) {
      const std::string value = Number(row.dof[d], d < 3 ? kMetreDecimals : kDegreeDecimals);
      Append(text, {"\t", value.empty() ? std::string_view("NaN") : std::string_view(value)});
    }
    Append(text, {"\n"});
  }
  return text;
}

}  // namespace ellitrack::io
