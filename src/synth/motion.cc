#include "synth/motion.h"

#include <cmath>

#include "core/error.h"
#include "io/result_csv.h"

namespace ellitrack::synth {

Motion LoadMotion(const std::string& path, const body::BodyModel& model) {
  const io::PoseTable table = io::ReadPoseCsv(path);
  const std::vector<std::string> names = body::DofNames(model);
  for (std::size_t i = 0; i < std::max(names.size(), table.dof_names.size()); ++i) {
    const std::string column = "line 1: column " + std::to_string(i + 3);
    if (i >= table.dof_names.size())
      throw InputError(path, column, "missing DoF '" + names[i] + "' (the model has " + std::to_string(names.size()) +
                                         " DoF)");
    if (i >= names.size())
      throw InputError(path, column, "'" + table.dof_names[i] + "': the model has only " +
                                         std::to_string(names.size()) + " DoF");
    if (table.dof_names[i] != names[i])
      throw InputError(path, column, "'" + table.dof_names[i] + "' where the model has '" + names[i] + "'");
  }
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
  }
  // Times are written with 6 decimals: round the rate to 0.001 frames/s (1/30 s -> 30, not 30.0003).
  if (m.times.size() > 1)
    m.fps = std::round(1000.0 * static_cast<double>(m.times.size() - 1) / (m.times.back() - m.times.front())) / 1000.0;
  return m;
}

}  // namespace ellitrack::synth
