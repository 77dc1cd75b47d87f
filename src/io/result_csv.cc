#include "io/result_csv.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace ellitrack::io {
namespace {

constexpr const char* kAxisSuffix[3] = {"_x", "_y", "_z"};

PoseTable ToPoseTable(const std::string& path, FrameTable table) {
  if (table.names.empty() || table.names.back() != "score")
    throw InputError(path, "line 1", "last column must be 'score'");
  PoseTable pose;
  pose.dof_names.assign(table.names.begin(), table.names.end() - 1);
  for (auto& row : table.rows) {
    const double score = row.values.back();  // may be NaN (a frame the engine could not score)
    row.values.pop_back();
    for (std::size_t d = 0; d < row.values.size(); ++d)
      if (!std::isfinite(row.values[d]))
        throw InputError(path, "line " + std::to_string(row.line) + " (frame " + std::to_string(row.frame) + ") " +
                                   pose.dof_names[d],
                         "no finite value (empty, nan or inf): a pose needs every DoF");
    pose.rows.push_back({row.frame, row.time, std::move(row.values), score});
  }
  return pose;
}

JointsTable ToJointsTable(const std::string& path, const FrameTable& table) {
  if (table.names.empty() || table.names.size() % 3 != 0)
    throw InputError(path, "line 1", "joint columns must come in <name>_x,<name>_y,<name>_z triples");
  JointsTable joints;
  for (size_t c = 0; c < table.names.size(); c += 3) {
    const std::string& x = table.names[c];
    const std::string name = x.size() > 2 ? x.substr(0, x.size() - 2) : "";
    for (int a = 0; a < 3; ++a) {
      if (name.empty() || table.names[c + a] != name + kAxisSuffix[a])
        throw InputError(path, "line 1 column " + std::to_string(c + a + 3),
                         "'" + table.names[c + a] + "' is not '<joint>" + kAxisSuffix[a] + "'");
    }
    joints.joint_names.push_back(name);
  }
  for (const auto& row : table.rows) {
    JointsRow out{row.frame, row.time, {}};
    for (size_t c = 0; c < row.values.size(); c += 3)
      out.centres.emplace_back(row.values[c], row.values[c + 1], row.values[c + 2]);
    joints.rows.push_back(std::move(out));
  }
  return joints;
}

}  // namespace

std::vector<CsvColumn> PoseCsvColumns(const std::vector<std::string>& dof_names, int translation_count) {
  if (dof_names.empty()) throw InvalidArgument("pose.csv: no DoF names");
  std::vector<CsvColumn> columns;
  for (size_t i = 0; i < dof_names.size(); ++i)
    columns.push_back({dof_names[i], static_cast<int>(i) < translation_count ? kMetreDecimals : kDegreeDecimals});
  columns.push_back({"score", -1});
  return columns;
}

std::vector<CsvColumn> JointsCsvColumns(const std::vector<std::string>& joint_names) {
  if (joint_names.empty()) throw InvalidArgument("joints.csv: no joint names");
  std::vector<CsvColumn> columns;
  for (const auto& name : joint_names)
    for (const char* suffix : kAxisSuffix) columns.push_back({name + suffix, kMetreDecimals});
  return columns;
}

PoseCsvWriter::PoseCsvWriter(const std::string& path, const std::vector<std::string>& dof_names,
                             FrameCsvWriter::Mode mode, int translation_count)
    : writer_(path, PoseCsvColumns(dof_names, translation_count), mode) {}

void PoseCsvWriter::Write(int frame, double time, const std::vector<double>& dof, double score) {
  std::vector<double> values = dof;
  values.push_back(score);
  writer_.Write(frame, time, values);
}

std::vector<double> PoseCsvWriter::Rounded(const std::vector<double>& dof) const {
  std::vector<double> values = dof;
  values.push_back(0.0);
  values = writer_.Rounded(values);
  values.pop_back();
  return values;
}

JointsCsvWriter::JointsCsvWriter(const std::string& path, const std::vector<std::string>& joint_names,
                                 FrameCsvWriter::Mode mode)
    : writer_(path, JointsCsvColumns(joint_names), mode) {}

void JointsCsvWriter::Write(int frame, double time, const std::vector<glm::dvec3>& centres) {
  std::vector<double> values;
  for (const auto& c : centres) values.insert(values.end(), {c.x, c.y, c.z});
  writer_.Write(frame, time, values);
}

void RequireDofColumns(const std::string& path, const std::vector<std::string>& dof_names,
                       const std::vector<std::string>& names) {
  for (std::size_t i = 0; i < std::max(names.size(), dof_names.size()); ++i) {
    const std::string column = "line 1: column " + std::to_string(i + 3);  // after frame, time
    if (i >= dof_names.size())
      throw InputError(path, column, "missing DoF '" + names[i] + "' (the model has " + std::to_string(names.size()) +
                                         " DoF)");
    if (i >= names.size())
      throw InputError(path, column, "'" + dof_names[i] + "': the model has only " + std::to_string(names.size()) +
                                         " DoF");
    if (dof_names[i] != names[i])
      throw InputError(path, column, "'" + dof_names[i] + "' where the model has '" + names[i] + "'");
  }
}

PoseTable ReadPoseCsv(const std::string& path) { return ToPoseTable(path, ReadFrameCsv(path)); }

JointsTable ReadJointsCsv(const std::string& path) { return ToJointsTable(path, ReadFrameCsv(path)); }

PoseResume InspectPoseCsvResume(const std::string& path, const std::vector<std::string>& dof_names,
                                std::optional<int> keep_through, int translation_count) {
  ResumePoint point = InspectFrameCsvResume(path, PoseCsvColumns(dof_names, translation_count), keep_through);
  return {ToPoseTable(path, std::move(point.table)), point.last_frame, point.dropped_partial_line, point.cut_to};
}

JointsResume InspectJointsCsvResume(const std::string& path, const std::vector<std::string>& joint_names,
                                    std::optional<int> keep_through) {
  ResumePoint point = InspectFrameCsvResume(path, JointsCsvColumns(joint_names), keep_through);
  return {ToJointsTable(path, point.table), point.last_frame, point.dropped_partial_line, point.cut_to};
}

}  // namespace ellitrack::io
