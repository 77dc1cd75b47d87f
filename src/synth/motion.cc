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
  // Times are written with 6 decimals: round the rate to 0.001 frames/s (1/30 s -> 30, not 30.0003).
  if (m.times.size() > 1)
    m.fps = std::round(1000.0 * static_cast<double>(m.times.size() - 1) / (m.times.back() - m.times.front())) / 1000.0;
  return m;
}

}  // namespace ellitrack::synth
