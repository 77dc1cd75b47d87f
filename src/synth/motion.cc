#include "synth/motion.h"

#include <cmath>

#include "body/model.h"
#include "core/error.h"
#include "io/result_csv.h"

namespace ellitrack::synth {

Motion LoadMotion(const std::string& path, const body::BodyModel& model) {
  const io::PoseTable table = io::ReadPoseCsv(path);
  io::RequireDofColumns(path, table.dof_names, body::DofNames(model));
  if (table.rows.empty()) throw InputError(path, "", "no rows");
  Motion m;
  m.file = path;
  for (const io::PoseRow& row : table.rows) {
    // (io::ReadPoseCsv has refused empty, nan and inf DoF cells, naming the line.)
    if (!std::isfinite(row.time)) throw InputError(path, "frame " + std::to_string(row.frame) + ": time", "not a number");
    if (!m.times.empty() && !(row.time > m.times.back()))
      throw InputError(path, "frame " + std::to_string(row.frame) + ": time", "times must increase");
    m.frames.push_back(row.frame);
    m.times.push_back(row.time);
    m.poses.push_back(body::Pose{row.dof});
    // A truth outside the limits is one the tracker cannot reach: refused.
    if (const std::vector<std::string> out = body::LimitViolations(model, m.poses.back()); !out.empty())
      throw InputError(path, "frame " + std::to_string(row.frame) + ": " + out.front(),
                       "outside the model's limits (ellitrack model lists them)");
  }
  if (m.times.size() < 2) return m;
  // Rows are frames of one video: evenly spaced. The rate from the first and
  // last time; a whole rate when every time is within 1 us of it (times are
  // written with 6 decimals: 1/240 s reads 0.004167, and the rate is 240, not
  // 240.01), else rounded to 0.001 frames/s (29.97).
  const double rows = static_cast<double>(m.times.size() - 1);
  const double measured = rows / (m.times.back() - m.times.front());
  // The first row more than `tolerance_s` off even spacing at `fps`; none: the row count.
  auto first_off = [&](double fps, double tolerance_s) {
    std::size_t i = 0;
    while (i < m.times.size() && std::abs(m.times[i] - m.times.front() - static_cast<double>(i) / fps) <= tolerance_s)
      ++i;
    return i;
  };
  m.fps = std::round(1000.0 * measured) / 1000.0;
  if (std::round(measured) >= 1.0 && first_off(std::round(measured), 1e-6) == m.times.size())
    m.fps = std::round(measured);
  // Below one frame per second is no video's rate: times in milliseconds?
  if (!(m.fps >= 1.0))
    throw InputError(path, "frame " + std::to_string(m.frames[1]) + ": time",
                     "the rows' rate would be " + std::to_string(m.fps) +
                         " frames/s: times are seconds (milliseconds given?)");
  // A time more than 15 % of a frame off the even spacing: not one video's frames.
  if (const std::size_t i = first_off(m.fps, 0.15 / m.fps); i < m.times.size())
    throw InputError(path, "frame " + std::to_string(m.frames[i]) + ": time",
                     "rows must be evenly spaced in time (one video's frames; the rows' rate is " +
                         std::to_string(m.fps) + " frames/s, times in seconds)");
  return m;
}

}  // namespace ellitrack::synth
