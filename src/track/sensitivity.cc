#include "track/sensitivity.h"

#include <limits>
#include <string>

#include "core/error.h"

namespace ellitrack::track {

std::vector<double> DofSensitivity(Objective& objective, const body::Pose& pose, double score, std::uint64_t segments,
                                   int level, std::span<const int> dofs, const SensitivityOptions& options) {
  const body::BodyModel& model = objective.model();
  if (static_cast<int>(pose.dof.size()) != model.DofCount())
    throw InvalidArgument("sensitivity: pose has " + std::to_string(pose.dof.size()) + " DoF; the model has " +
                          std::to_string(model.DofCount()));
  if (!(options.step_m > 0) || !(options.step_deg > 0)) throw InvalidArgument("sensitivity: steps must be > 0");
  const std::vector<body::Limits> limits = body::DofLimits(model);
  // The moves that fit inside the limits, and which DoF each belongs to.
  std::vector<body::Pose> moves;
  std::vector<std::size_t> owner;
  for (int d : dofs) {
    if (d < 0 || d >= model.DofCount()) throw InvalidArgument("sensitivity: DoF index " + std::to_string(d) + " out of range");
    const std::size_t i = static_cast<std::size_t>(d);
    const double step = d < 3 ? options.step_m : options.step_deg;
    for (double sign : {1.0, -1.0}) {
      const double value = pose.dof[i] + sign * step;
      if (!limits[i].Contains(value)) continue;
      body::Pose p = pose;
      p.dof[i] = value;
      moves.push_back(std::move(p));
      owner.push_back(i);
    }
  }
  std::vector<double> sum(pose.dof.size(), 0.0), count(pose.dof.size(), 0.0);
  if (!moves.empty()) {
    const std::vector<double> scores = objective.Evaluate(moves, segments, level, &pose);
    for (std::size_t k = 0; k < moves.size(); ++k) sum[owner[k]] += scores[k] - score, count[owner[k]] += 1.0;
  }
  std::vector<double> out(pose.dof.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < out.size(); ++i)
    if (count[i] > 0) out[i] = sum[i] / count[i];
  return out;
}

}  // namespace ellitrack::track
