#include "track/refine.h"

#include <chrono>
#include <string>

#include "core/error.h"
#include "track/prediction.h"
#include "track/sensitivity.h"

namespace ellitrack::track {
namespace {

void CheckPoses(const body::BodyModel& model, const std::vector<body::Pose>& poses) {
  for (const body::Pose& p : poses)
    if (static_cast<int>(p.dof.size()) != model.DofCount())
      throw InvalidArgument("refine: a pose has " + std::to_string(p.dof.size()) + " DoF; the model has " +
                            std::to_string(model.DofCount()));
}

void CheckRows(const std::vector<int>& frames, const std::vector<body::Pose>& poses) {
  if (frames.size() != poses.size())
    throw InvalidArgument("refine: " + std::to_string(frames.size()) + " frames but " + std::to_string(poses.size()) +
                          " poses");
}

}  // namespace

std::vector<body::Pose> RefineStarts(const body::BodyModel& model, const std::vector<body::Pose>& poses,
                                     PredictionSpace space) {
  CheckPoses(model, poses);
  std::vector<body::Pose> starts = poses;
  for (std::size_t i = 1; i + 1 < poses.size(); ++i) starts[i] = MidwayPose(model, poses[i - 1], poses[i + 1], space);
  return starts;
}

std::vector<std::optional<body::Pose>> EndStarts(const body::BodyModel& model, const std::vector<int>& frames,
                                                 const std::vector<body::Pose>& poses,
                                                 const PredictionOptions& prediction) {
  CheckRows(frames, poses);
  std::vector<std::optional<body::Pose>> out(poses.size());
  PredictionOptions options;
  options.space = prediction.space;
  options.hold = prediction.hold;
  for (const auto& [begin, end] : ConsecutiveRuns(frames)) {
    if (end - begin < 3) continue;
    const std::vector<body::Pose> towards_first = {poses[begin + 2], poses[begin + 1]};
    const std::vector<body::Pose> towards_last = {poses[end - 3], poses[end - 2]};
    out[begin] = PredictPose(model, towards_first, poses[begin], options);
    out[end - 1] = PredictPose(model, towards_last, poses[end - 1], options);
  }
  return out;
}

std::vector<std::optional<body::Pose>> CubicStarts(const body::BodyModel& model, const std::vector<int>& frames,
                                                   const std::vector<body::Pose>& poses) {
  CheckRows(frames, poses);
  CheckPoses(model, poses);
  std::vector<std::optional<body::Pose>> out(poses.size());
  for (const auto& [begin, end] : ConsecutiveRuns(frames))
    for (std::size_t k = begin + 2; k + 2 < end; ++k) {
      body::Pose start = poses[k];
      for (std::size_t d = 0; d < start.dof.size(); ++d)
        start.dof[d] = (-poses[k - 2].dof[d] + 4.0 * poses[k - 1].dof[d] + 4.0 * poses[k + 1].dof[d] -
                        poses[k + 2].dof[d]) /
                       6.0;
      out[k] = body::ClampToLimits(model, start);
    }
  return out;
}

std::vector<std::pair<std::size_t, std::size_t>> ConsecutiveRuns(const std::vector<int>& frames) {
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= frames.size(); ++i) {
    if (i < frames.size() && frames[i] == frames[i - 1] + 1) continue;
    runs.emplace_back(begin, i);
    begin = i;
  }
  return runs;
}

Schedule RefineSchedule(const Schedule& schedule, int first_round) {
  if (first_round < 0 || static_cast<std::size_t>(first_round) >= schedule.rounds.size())
    throw InvalidArgument("refine: first round " + std::to_string(first_round) + " is not one of the schedule's " +
                          std::to_string(schedule.rounds.size()) + " rounds");
  Schedule out = schedule;
  out.rounds.erase(out.rounds.begin(), out.rounds.begin() + first_round);
  return out;
}

PosePrior SmoothnessPrior(const body::BodyModel& model, const body::Pose& centre, double smoothness) {
  if (static_cast<int>(centre.dof.size()) != model.DofCount())
    throw InvalidArgument("refine: a pose has " + std::to_string(centre.dof.size()) + " DoF; the model has " +
                          std::to_string(model.DofCount()));
  PosePrior prior{centre.dof, std::vector<double>(centre.dof.size(), smoothness)};
  for (int d = 0; d < 3; ++d) prior.weight[static_cast<std::size_t>(d)] = smoothness * 1e4;  // root_x/y/z, m
  return prior;
}

RefinedFrame RefineFrame(engine::Engine& engine, const body::BodyModel& model, const Schedule& schedule,
                         const body::Pose& start, const body::Pose& previous, const TrackOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  RefinedFrame out;
  TrackOptions search = options;
  search.sensitivity.reset();  // once, below, at the estimate kept
  out.result = TrackFrame(engine, model, schedule, start, search);
  // The previous estimate's frame score, as TrackFrame scores its result
  // (with the prior, when there is one: the two are compared on it).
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
  // Reported scores and the sensitivity are the images' alone.
  ScoreOptions images_only = options.score;
  images_only.prior.reset();
  EngineObjective image_objective(engine, model, images_only);
  if (options.score.prior) {
    const body::Pose now[] = {r.pose};
    out.previous_score = image_objective.Evaluate(kept, all_segments, 0, &kept[0])[0];
    r.score = out.improved ? image_objective.Evaluate(now, all_segments, 0, &now[0])[0] : out.previous_score;
  }
  if (options.sensitivity)
    r.sensitivity =
        DofSensitivity(image_objective, r.pose, r.score, all_segments, 0, schedule.FreeDofs(), *options.sensitivity);
  out.result.evaluations += objective.evaluations() + image_objective.evaluations();
  out.result.score_calls += objective.calls() + image_objective.calls();
  out.result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ellitrack::track
