#include "track/refine.h"

#include <chrono>
#include <string>

#include "core/error.h"
#include "track/sensitivity.h"

namespace ellitrack::track {

std::vector<body::Pose> RefineStarts(const body::BodyModel& model, const std::vector<body::Pose>& poses,
                                     PredictionSpace space) {
  for (const body::Pose& p : poses)
    if (static_cast<int>(p.dof.size()) != model.DofCount())
      throw InvalidArgument("refine: a pose has " + std::to_string(p.dof.size()) + " DoF; the model has " +
                            std::to_string(model.DofCount()));
  std::vector<body::Pose> starts = poses;
  for (std::size_t i = 1; i + 1 < poses.size(); ++i) starts[i] = MidwayPose(model, poses[i - 1], poses[i + 1], space);
  return starts;
}

Schedule RefineSchedule(const Schedule& schedule, int first_round) {
  if (first_round < 0 || static_cast<std::size_t>(first_round) >= schedule.rounds.size())
    throw InvalidArgument("refine: first round " + std::to_string(first_round) + " is not one of the schedule's " +
                          std::to_string(schedule.rounds.size()) + " rounds");
  Schedule out = schedule;
  out.rounds.erase(out.rounds.begin(), out.rounds.begin() + first_round);
  return out;
}

RefinedFrame RefineFrame(engine::Engine& engine, const body::BodyModel& model, const Schedule& schedule,
                         const body::Pose& start, const body::Pose& previous, const TrackOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  RefinedFrame out;
  TrackOptions search = options;
  search.sensitivity.reset();  // once, below, at the estimate kept
  out.result = TrackFrame(engine, model, schedule, start, search);
  // The previous estimate's frame score, as TrackFrame scores its result.
  EngineObjective objective(engine, model, options.score);
  const std::uint64_t all_segments = schedule.RenderedSegments(schedule.rounds.size(), 0);
  const body::Pose kept[] = {body::ClampToLimits(model, previous)};
  out.previous_score = objective.Evaluate(kept, all_segments, 0, &kept[0])[0];
  out.improved = out.result.score < out.previous_score;
  FrameResult& r = out.result;
  if (!out.improved) {
    r.pose = kept[0];
    r.score = out.previous_score;
  }
  if (options.sensitivity)
    r.sensitivity = DofSensitivity(objective, r.pose, r.score, all_segments, 0, schedule.FreeDofs(), *options.sensitivity);
  out.result.evaluations += objective.evaluations();
  out.result.score_calls += objective.calls();
  out.result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ellitrack::track
