#include "track/frame_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "body/customise.h"
#include "body/kinematics.h"
#include "core/error.h"
#include "engine/batch_prep.h"
#include "track/moves.h"

namespace ellitrack::track {

namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The stage's search, over its DoF that the schedule leaves free.
SearchProblem MakeProblem(const Stage& stage, const Round& round, const std::vector<bool>& free,
                          std::uint64_t segments, long max_evaluations) {
  SearchProblem p;
  for (int d : stage.dofs) {
    if (static_cast<std::size_t>(d) < free.size() && !free[static_cast<std::size_t>(d)]) continue;
    p.dofs.push_back(d);
    p.steps.push_back((d < 3 ? stage.step_m : stage.step_deg) * round.step_scale);
  }
  p.segments = segments;
  p.level = round.level;
  p.max_evaluations = max_evaluations;
  return p;
}

// DoF groups of a stage that the alternatives switch as a unit: the root's
// translation, the root's rotation, and each joint's angles.
std::vector<std::vector<int>> JointGroups(const std::vector<int>& dofs) {
  std::vector<std::vector<int>> groups;
  int last_key = -1;
  for (int d : dofs) {
    const int key = d < 3 ? 0 : (d < body::kRootDofCount ? 1 : 2 + (d - body::kRootDofCount) / body::kAnglesPerJoint);
    if (groups.empty() || key != last_key) groups.emplace_back();
    groups.back().push_back(d);
    last_key = key;
  }
  return groups;
}

// TrackOptions::alternatives for one stage: returns the improved start.
body::Pose HedgeStart(Objective& objective, const body::BodyModel& model, const SearchProblem& problem,
                      const body::Pose& start, const std::vector<body::Pose>& alternatives, long& evaluations,
                      long& calls) {
  const std::vector<std::vector<int>> groups = JointGroups(problem.dofs);
  std::vector<body::Pose> cands = {start};
  std::vector<std::size_t> group_of = {groups.size()};
  for (const body::Pose& alt : alternatives)
    for (double f : {1.0, 0.5})
      for (std::size_t g = 0; g < groups.size(); ++g) {
        body::Pose p = start;
        for (int d : groups[g]) p.dof[static_cast<std::size_t>(d)] += f * (alt.dof[static_cast<std::size_t>(d)] - start.dof[static_cast<std::size_t>(d)]);
        p = body::ClampToLimits(model, p);
        if (p.dof == start.dof) continue;
        cands.push_back(std::move(p));
        group_of.push_back(g);
      }
  if (cands.size() == 1) return start;
  std::vector<double> scores = objective.Evaluate(cands, problem.segments, problem.level, &start);
  evaluations += static_cast<long>(cands.size());
  ++calls;
  // Best option per group, and the best single change.
  std::vector<std::size_t> best(groups.size(), 0);
  std::size_t best_single = 0;
  for (std::size_t c = 1; c < cands.size(); ++c) {
    const std::size_t g = group_of[c];
    if (scores[c] < scores[best[g]]) best[g] = c;
    if (scores[c] < scores[best_single]) best_single = c;
  }
  if (best_single == 0) return start;
  body::Pose combined = start;
  int changed = 0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (best[g] == 0) continue;
    for (int d : groups[g]) combined.dof[static_cast<std::size_t>(d)] = cands[best[g]].dof[static_cast<std::size_t>(d)];
    ++changed;
  }
  if (changed < 2) return cands[best_single];
  const body::Pose both[] = {combined};
  const double combined_score = objective.Evaluate(both, problem.segments, problem.level, &start)[0];
  evaluations += 1;
  ++calls;
  return combined_score < scores[best_single] ? combined : cands[best_single];
}

// Stage::scan for one segment: JointGrid in one batch (the start included),
// when the joint's flexion and abduction are both among the problem's DoF.
// Then, with Stage::scan_rotation and the joint's three angles free, the
// best point's RotationScan in a second batch.
body::Pose ScanJoint(Objective& objective, const body::BodyModel& model, const SearchProblem& problem,
                     const body::Pose& start, int segment, const Stage& stage, long& evaluations, long& calls) {
  const int first = body::JointDofIndex(segment);
  auto is_free = [&](int d) { return std::find(problem.dofs.begin(), problem.dofs.end(), d) != problem.dofs.end(); };
  if (!is_free(first) || !is_free(first + 1)) return start;
  // One batch: the start (the reference) and `moves`; the best of them.
  auto best_of = [&](const body::Pose& centre, std::vector<body::Pose> moves) {
    std::vector<body::Pose> cands = {centre};
    for (body::Pose& p : moves)
      if (p.dof != centre.dof) cands.push_back(std::move(p));
    if (cands.size() == 1) return centre;
    const std::vector<double> scores = objective.Evaluate(cands, problem.segments, problem.level, &centre);
    evaluations += static_cast<long>(cands.size());
    ++calls;
    return cands[static_cast<std::size_t>(std::min_element(scores.begin(), scores.end()) - scores.begin())];
  };
  const body::Pose best =
      best_of(start, JointGrid(model, start, segment, stage.scan_step_deg, stage.scan_range_deg));
  if (!stage.scan_rotation || !is_free(first + 2)) return best;
  return best_of(best, RotationScan(model, best, segment, stage.scan_step_deg));
}

// Schedule::branch_check: returns the pose kept and lowers `score` (the
// frame score of `pose`) when a limb's other side wins.
body::Pose BranchCheck(Objective& objective, const body::BodyModel& model, const Schedule& schedule,
                       const body::Pose& pose, double& score, std::uint64_t all_segments) {
  const std::vector<std::vector<int>> children = body::ChildrenOf(model);
  const double step_scale = schedule.rounds.empty() ? 1.0 : schedule.rounds.back().step_scale;
  // The start step of DoF d: that of the first stage optimising it (none: not searched).
  auto stage_step = [&](int d) -> std::optional<double> {
    for (const Stage& st : schedule.stages)
      if (std::find(st.dofs.begin(), st.dofs.end(), d) != st.dofs.end()) return st.step_deg * step_scale;
    return std::nullopt;
  };
  body::Pose kept = pose;
  for (int seg = 1; seg < model.SegmentCount(); ++seg) {
    const int first = body::JointDofIndex(seg);
    bool searched = true;  // the joint's three angles free and optimised by some stage
    for (int d = first; d < first + 3; ++d)
      searched = searched && schedule.free[static_cast<std::size_t>(d)] && stage_step(d).has_value();
    if (!searched) continue;
    std::vector<body::Pose> cands = RotationScan(model, kept, seg, 10.0);
    if (cands.empty()) continue;
    const std::vector<double> scores = objective.Evaluate(cands, all_segments, 0, &kept);
    const body::Pose other =
        cands[static_cast<std::size_t>(std::min_element(scores.begin(), scores.end()) - scores.begin())];
    // The limb: this joint and every descendant's, free and searched by some stage.
    SearchProblem limb;
    limb.segments = all_segments;
    limb.level = 0;
    limb.max_evaluations = schedule.max_evaluations;
    std::vector<int> todo = {seg};
    while (!todo.empty()) {
      const int s = todo.back();
      todo.pop_back();
      for (int d = body::JointDofIndex(s); d < body::JointDofIndex(s) + 3; ++d) {
        const std::optional<double> step = stage_step(d);
        if (!schedule.free[static_cast<std::size_t>(d)] || !step) continue;
        limb.dofs.push_back(d);
        limb.steps.push_back(*step);
      }
      for (int c : children[static_cast<std::size_t>(s)]) todo.push_back(c);
    }
    const SearchResult sr = SingleVariableSearch(objective, limb, other, SingleOptions{});
    if (sr.score < score) {
      kept = sr.pose;
      score = sr.score;
    }
  }
  return kept;
}

}  // namespace

double BodyHeightPx(const engine::Engine& engine, const body::BodyModel& model, const body::Pose& pose) {
  const glm::dvec3 root = body::JointCentres(model, pose).at(0);
  const double stature = body::Stature(model);
  std::vector<double> px;
  for (int v = 0; v < engine.num_views(); ++v) {
    const engine::View& view = engine.view(v);
    const double depth = (view.cam_from_world * root).z;
    if (depth > engine::kNearPlane) px.push_back(stature * std::sqrt(view.fx * view.fy) / depth);
  }
  if (px.empty()) return 0.0;
  std::sort(px.begin(), px.end());
  const std::size_t n = px.size();
  return n % 2 ? px[n / 2] : 0.5 * (px[n / 2 - 1] + px[n / 2]);
}

Schedule LevelsForBody(const Schedule& schedule, double body_px) {
  Schedule out = schedule;
  if (!(schedule.min_body_px > 0)) return out;
  for (Round& r : out.rounds)
    while (r.level > 0 && body_px / std::ldexp(1.0, r.level) < schedule.min_body_px) --r.level;
  return out;
}

FrameResult TrackFrame(engine::Engine& engine, const body::BodyModel& model, const Schedule& given,
                       const body::Pose& start, const TrackOptions& options) {
  if (static_cast<int>(start.dof.size()) != model.DofCount())
    throw InvalidArgument("TrackFrame: start pose has " + std::to_string(start.dof.size()) + " DoF; the model has " +
                          std::to_string(model.DofCount()));
  const Schedule schedule = LevelsForBody(given, BodyHeightPx(engine, model, start));
  const auto t0 = std::chrono::steady_clock::now();
  EngineObjective objective(engine, model, options.score);
  FrameResult result;
  result.pose = body::ClampToLimits(model, start);
  // The frame's objective: level 0, every scheduled segment. A round is kept
  // only when it improves it (a coarse round can drift: started at the truth,
  // the ¼-resolution round moved away from it and the full-resolution round
  // did not come back).
  const std::uint64_t all_segments = schedule.RenderedSegments(schedule.rounds.size(), 0);
  auto frame_score = [&](const body::Pose& p) {
    const body::Pose one[] = {p};
    // The pose is its own reference: when the engine still holds its sums
    // (the final round's last move), nothing is ray-cast again.
    return objective.Evaluate(one, all_segments, 0, &p)[0];
  };
  double best_score = frame_score(result.pose);
  for (std::size_t r = 0; r < schedule.rounds.size(); ++r) {
    const Round& round = schedule.rounds[r];
    const body::Pose round_start = result.pose;
    for (std::size_t k = 0; k < schedule.stages.size(); ++k) {
      const Stage& stage = schedule.stages[k];
      if (!round.Runs(stage.name)) continue;
      const SearchProblem problem =
          MakeProblem(stage, round, schedule.free, schedule.RenderedSegments(r, k), schedule.max_evaluations);
      if (problem.dofs.empty()) continue;
      const auto ts = std::chrono::steady_clock::now();
      long extra_evaluations = 0, extra_calls = 0;
      if (r == 0 && !options.alternatives.empty())
        result.pose = HedgeStart(objective, model, problem, result.pose, options.alternatives, extra_evaluations,
                                 extra_calls);
      if (r == 0)
        for (int seg : stage.scan)
          result.pose = ScanJoint(objective, model, problem, result.pose, seg, stage, extra_evaluations, extra_calls);
      const SearchResult sr =
          round.method == Method::kPattern
              ? PatternSearch(objective, problem, result.pose, PatternOptions{stage.pairs, round.min_step_scale, round.shrink, round.pattern_moves})
              : SingleVariableSearch(objective, problem, result.pose, SingleOptions{stage.isolated, stage.aimed});
      result.pose = sr.pose;
      result.stages.push_back(StageTiming{stage.name, static_cast<int>(r), round.level,
                                          sr.evaluations + extra_evaluations, sr.calls + extra_calls, sr.score,
                                          Seconds(ts)});
    }
    const double score = frame_score(result.pose);
    if (score < best_score) best_score = score;
    else result.pose = round_start;
  }
  if (schedule.branch_check) {
    const auto ts = std::chrono::steady_clock::now();
    const long evaluations = objective.evaluations(), calls = objective.calls();
    result.pose = BranchCheck(objective, model, schedule, result.pose, best_score, all_segments);
    if (objective.evaluations() > evaluations)  // a joint had another side to try
      result.stages.push_back(StageTiming{"branch_check", static_cast<int>(schedule.rounds.size()), 0,
                                          objective.evaluations() - evaluations, objective.calls() - calls,
                                          best_score, Seconds(ts)});
  }
  result.score = best_score;
  if (options.sensitivity) {
    const auto ts = std::chrono::steady_clock::now();
    const long evaluations = objective.evaluations(), calls = objective.calls();
    result.sensitivity =
        DofSensitivity(objective, result.pose, best_score, all_segments, 0, schedule.FreeDofs(), *options.sensitivity);
    result.stages.push_back(StageTiming{"sensitivity", static_cast<int>(schedule.rounds.size()), 0,
                                        objective.evaluations() - evaluations, objective.calls() - calls, best_score,
                                        Seconds(ts)});
  }
  result.evaluations = objective.evaluations();
  result.score_calls = objective.calls();
  result.wall_s = Seconds(t0);
  return result;
}

FrameStart SequenceStart(const body::BodyModel& model, std::span<const body::Pose> history, const body::Pose& initial,
                         const PredictionOptions& prediction, const TrackOptions& track) {
  FrameStart start{PredictPose(model, history, initial, prediction), track};
  if (history.size() >= 2) start.track.alternatives.push_back(history.back());
  return start;
}

std::vector<FrameResult> TrackSequence(engine::Engine& engine, const body::BodyModel& model,
                                       const Schedule& schedule, const body::Pose& initial,
                                       const SequenceOptions& options, const FrameImagesFn& images,
                                       const FrameResultFn& on_result) {
  if (!images) throw InvalidArgument("TrackSequence: no images callback");
  std::vector<body::Pose> history = options.history;
  std::vector<FrameResult> results;
  for (int i = 0; i < options.num_frames; ++i) {
    const int frame = options.first_frame + i;
    std::shared_ptr<const engine::FrameImages> frame_images = images(frame);
    if (!frame_images) throw InvalidArgument("TrackSequence: no images for frame " + std::to_string(frame));
    if (options.track.score.weights.background && !frame_images->has_background())
      throw InvalidArgument("frame " + std::to_string(frame) +
                            ": the score's background term needs background images (or set weights.background = false)");
    engine.SetImages(std::move(frame_images));
    const FrameStart start = SequenceStart(model, history, initial, options.prediction, options.track);
    FrameResult r = TrackFrame(engine, model, schedule, start.pose, start.track);
    history.push_back(r.pose);
    if (history.size() > 2) history.erase(history.begin());
    if (on_result) on_result(frame, r);
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace ellitrack::track
