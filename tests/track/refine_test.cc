#include "track/refine.h"

#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "engine/cpu_engine.h"
#include "synthetic_sequence.h"
#include "track/sensitivity.h"

namespace ellitrack::track {
namespace {

using testing::AdultModel;

std::size_t At(const char* name) { return static_cast<std::size_t>(body::FindDof(AdultModel(), name)); }

TEST_CASE("refine starts: the neighbours' mean inside a run, the ends as they are") {
  const body::BodyModel& model = AdultModel();
  std::vector<body::Pose> poses(4, body::ZeroPose(model));
  for (int i = 0; i < 4; ++i) {
    poses[static_cast<std::size_t>(i)].dof[At("root_x")] = 0.1 * i * i;
    poses[static_cast<std::size_t>(i)].dof[At("l_shoulder_abduction")] = 30.0 * i;
  }
  // The knee at its lower limit in frame 0: the mean with frame 2 stays inside the limits.
  const double knee_min = body::DofLimits(model)[At("l_knee_flexion")].min;
  poses[0].dof[At("l_knee_flexion")] = knee_min;
  poses[2].dof[At("l_knee_flexion")] = knee_min + 10.0;
  const std::vector<body::Pose> s = RefineStarts(model, poses);
  REQUIRE(s.size() == 4);
  CHECK(s[0].dof == poses[0].dof);
  CHECK(s[3].dof == poses[3].dof);
  CHECK(s[1].dof[At("root_x")] == Approx(0.5 * (0.0 + 0.4)));  // not 0.1: an interpolation of the neighbours
  CHECK(s[2].dof[At("root_x")] == Approx(0.5 * (0.1 + 0.9)));
  CHECK(s[1].dof[At("l_shoulder_abduction")] == Approx(30.0));
  CHECK(s[1].dof[At("l_knee_flexion")] == Approx(knee_min + 5.0));
  CHECK(body::LimitViolations(model, s[1]).empty());
  CHECK(RefineStarts(model, {}).empty());
  CHECK(RefineStarts(model, {poses[0]})[0].dof == poses[0].dof);
  CHECK_THROWS_AS(RefineStarts(model, {body::Pose{{1.0}}}), InvalidArgument);
}

TEST_CASE("refine end starts: each run's first and last frame extrapolated from its two inner neighbours") {
  const body::BodyModel& model = AdultModel();
  // Frames 0-3 and 7-9 (a gap), then 12-13 (too short to extrapolate).
  const std::vector<int> frames = {0, 1, 2, 3, 7, 8, 9, 12, 13};
  std::vector<body::Pose> poses(frames.size(), body::ZeroPose(model));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    poses[i].dof[At("root_x")] = 0.1 * frames[i];
    poses[i].dof[At("l_shoulder_abduction")] = 10.0 * (i % 4);  // not linear: the own value differs
  }
  const std::vector<std::optional<body::Pose>> e = EndStarts(model, frames, poses);
  REQUIRE(e.size() == frames.size());
  for (std::size_t i : {1u, 2u, 5u, 7u, 8u}) CHECK_FALSE(e[i].has_value());
  for (std::size_t i : {0u, 3u, 4u, 6u}) REQUIRE(e[i].has_value());
  // 2 p[1] - p[2] and 2 p[n-2] - p[n-3] within each run.
  CHECK(e[0]->dof[At("root_x")] == Approx(0.0).margin(1e-12));
  CHECK(e[0]->dof[At("l_shoulder_abduction")] == Approx(2 * 10.0 - 20.0).margin(1e-12));
  CHECK(e[3]->dof[At("l_shoulder_abduction")] == Approx(2 * 20.0 - 10.0));
  CHECK(e[3]->dof[At("root_x")] == Approx(0.3));
  CHECK(e[4]->dof[At("l_shoulder_abduction")] == Approx(2 * 10.0 - 20.0).margin(1e-12));
  CHECK(e[6]->dof[At("l_shoulder_abduction")] == Approx(2 * 10.0 - 0.0));
  CHECK(e[6]->dof[At("root_x")] == Approx(0.9));
  CHECK(EndStarts(model, {}, {}).empty());
  CHECK_THROWS_AS(EndStarts(model, {0, 1}, {poses[0]}), InvalidArgument);
}

TEST_CASE("refine cubic starts: frames with two neighbours on each side, the four-point cubic of them") {
  const body::BodyModel& model = AdultModel();
  // Frames 0-5 and 9-13 (a gap), then 20-22 (too short: no frame has two on each side).
  const std::vector<int> frames = {0, 1, 2, 3, 4, 5, 9, 10, 11, 12, 13, 20, 21, 22};
  std::vector<body::Pose> poses(frames.size(), body::ZeroPose(model));
  const double knee_min = body::DofLimits(model)[At("l_knee_flexion")].min;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double t = frames[i];
    poses[i].dof[At("root_x")] = 0.01 * t * t * t - 0.2 * t * t + t;  // a cubic: interpolated exactly
    poses[i].dof[At("l_shoulder_abduction")] = 10.0 * (i % 3);       // not a cubic
    poses[i].dof[At("l_knee_flexion")] = knee_min + (i % 2 == 0 ? 0.0 : 2.0);
  }
  const std::vector<std::optional<body::Pose>> c = CubicStarts(model, frames, poses);
  REQUIRE(c.size() == frames.size());
  for (std::size_t i : {0u, 1u, 4u, 5u, 6u, 7u, 9u, 10u, 11u, 12u, 13u}) CHECK_FALSE(c[i].has_value());
  for (std::size_t i : {2u, 3u, 8u}) {
    INFO("row " << i);
    REQUIRE(c[i].has_value());
    const double t = frames[i];
    CHECK(c[i]->dof[At("root_x")] == Approx(0.01 * t * t * t - 0.2 * t * t + t).margin(1e-12));
    const auto a = [&](std::size_t j) { return poses[j].dof[At("l_shoulder_abduction")]; };
    CHECK(c[i]->dof[At("l_shoulder_abduction")] ==
          Approx((-a(i - 2) + 4.0 * a(i - 1) + 4.0 * a(i + 1) - a(i + 2)) / 6.0).margin(1e-12));
    CHECK(body::LimitViolations(model, *c[i]).empty());
  }
  CHECK(c[2]->dof[At("l_knee_flexion")] == Approx(knee_min + 2.0 * 8.0 / 6.0));
  CHECK(c[3]->dof[At("l_knee_flexion")] == Approx(knee_min));  // (-2 - 2) / 6 below the limit: clamped
  CHECK(CubicStarts(model, {}, {}).empty());
  CHECK_THROWS_AS(CubicStarts(model, {0, 1}, {poses[0]}), InvalidArgument);
  CHECK_THROWS_AS(CubicStarts(model, {0}, {body::Pose{{1.0}}}), InvalidArgument);
}

TEST_CASE("refine schedule: the rounds from first_round on") {
  const Schedule full = DefaultSchedule(AdultModel());
  const Schedule s = RefineSchedule(full, 1);
  REQUIRE(s.rounds.size() == full.rounds.size() - 1);
  CHECK(s.rounds[0].level == full.rounds[1].level);
  CHECK(s.stages.size() == full.stages.size());
  CHECK(RefineSchedule(full, 0).rounds.size() == full.rounds.size());
  CHECK_THROWS_AS(RefineSchedule(full, -1), InvalidArgument);
  CHECK_THROWS_AS(RefineSchedule(full, static_cast<int>(full.rounds.size())), InvalidArgument);
}

// One frame of MakeSequence(1, 96, 72), the default schedule from round 1 on.
struct RefineScene : testing::OneFrame {
  Schedule schedule = RefineSchedule(DefaultSchedule(AdultModel()), 1);
  RefineScene() : OneFrame(96, 72) {}
};

TEST_CASE("refine frame: a better start replaces the estimate, a worse search keeps it") {
  const body::BodyModel& model = AdultModel();
  RefineScene t;
  const body::Pose truth = t.seq.truth[0], off = testing::PerturbedStart(model);

  SECTION("started at the truth, a perturbed estimate is replaced") {
    const RefinedFrame r = RefineFrame(t.cpu, model, t.schedule, truth, off, t.options);
    CHECK(r.improved);
    CHECK(r.result.score < r.previous_score);
    CHECK(std::abs(r.result.pose.dof[At("root_x")] - truth.dof[At("root_x")]) < 0.01);
    CHECK(r.result.evaluations > 0);
  }
  SECTION("a search that ends worse keeps the estimate, with its own score and sensitivity") {
    Schedule short_budget = t.schedule;
    short_budget.max_evaluations = 1;  // one batch per stage: far from the truth's score
    t.options.sensitivity = SensitivityOptions{};
    const RefinedFrame r = RefineFrame(t.cpu, model, short_budget, off, truth, t.options);
    CHECK_FALSE(r.improved);
    CHECK(r.result.pose.dof == truth.dof);
    CHECK(r.result.score == r.previous_score);
    // The sensitivity is the kept pose's, not the discarded search's.
    EngineObjective objective(t.cpu, model, t.options.score);
    const std::uint64_t all = short_budget.RenderedSegments(short_budget.rounds.size(), 0);
    const std::vector<double> expected =
        DofSensitivity(objective, truth, r.previous_score, all, 0, short_budget.FreeDofs(), SensitivityOptions{});
    REQUIRE(r.result.sensitivity.size() == expected.size());
    for (std::size_t d = 0; d < expected.size(); ++d) CHECK(r.result.sensitivity[d] == expected[d]);
  }
}

TEST_CASE("refine frame: the same start ends at the same pose (what lets a pass skip an unchanged start)") {
  const body::BodyModel& model = AdultModel();
  RefineScene t;
  REQUIRE(t.options.alternatives.empty());  // refinement has no hedge: the start alone decides the search
  const body::Pose start = testing::PerturbedStart(model);
  const RefinedFrame a = RefineFrame(t.cpu, model, t.schedule, start, start, t.options);
  // Again, the engine's caches now warm from the first search.
  const RefinedFrame b = RefineFrame(t.cpu, model, t.schedule, start, start, t.options);
  CHECK(a.improved);
  CHECK(b.improved);
  CHECK(a.result.pose.dof == b.result.pose.dof);
  CHECK(a.result.score == b.result.score);
  CHECK(a.result.evaluations == b.result.evaluations);
}

TEST_CASE("refine frame with a smoothness prior: held near its centre, scores reported without it") {
  const body::BodyModel& model = AdultModel();
  RefineScene t;
  const body::Pose truth = t.seq.truth[0], off = testing::PerturbedStart(model);
  const PosePrior weak = SmoothnessPrior(model, off, 1.0);
  CHECK(weak.weight[At("root_x")] == 1e4);  // per m^2: 1 per cm^2
  CHECK(weak.weight[At("root_twist")] == 1.0);
  CHECK(weak.weight[At("l_knee_flexion")] == 1.0);
  CHECK(weak.centre == off.dof);
  CHECK_THROWS_AS(SmoothnessPrior(model, body::Pose{{1.0}}, 1.0), InvalidArgument);

  // Started at the perturbed pose, which is also the prior's centre, and a
  // prior far stronger than the images: the search stays there; without
  // it, it leaves (the other test case's search reaches the truth).
  TrackOptions pulled = t.options;
  pulled.score.prior = SmoothnessPrior(model, off, 1e6);
  const RefinedFrame held = RefineFrame(t.cpu, model, t.schedule, off, truth, pulled);
  const RefinedFrame free = RefineFrame(t.cpu, model, t.schedule, off, truth, t.options);
  double moved_held = 0, moved_free = 0;
  for (std::size_t d = 0; d < off.dof.size(); ++d) {
    moved_held = std::max(moved_held, std::abs(held.result.pose.dof[d] - off.dof[d]));
    moved_free = std::max(moved_free, std::abs(free.result.pose.dof[d] - off.dof[d]));
  }
  // With the prior, the truth (the previous estimate) costs more than the
  // search's end near the centre, so the search's end is kept.
  CHECK(held.improved);
  CHECK(moved_held < 0.01);
  CHECK(moved_free > 1.0);
  // The scores reported are the images' alone: the kept pose's and the previous estimate's.
  EngineObjective images(t.cpu, model, t.options.score);
  const std::uint64_t all = t.schedule.RenderedSegments(t.schedule.rounds.size(), 0);
  const body::Pose kept[] = {held.result.pose}, previous[] = {truth};
  CHECK(held.result.score == images.Evaluate(kept, all, 0)[0]);
  CHECK(held.previous_score == images.Evaluate(previous, all, 0)[0]);
  CHECK(held.previous_score < held.result.score);  // the images alone prefer the truth
  // The sensitivity too is the images' (the prior's curvature would dwarf it).
  TrackOptions with_sensitivity = pulled;
  with_sensitivity.sensitivity = SensitivityOptions{};
  const RefinedFrame sensed = RefineFrame(t.cpu, model, t.schedule, off, truth, with_sensitivity);
  const std::vector<double> expected = DofSensitivity(images, sensed.result.pose, sensed.result.score, all, 0,
                                                      t.schedule.FreeDofs(), SensitivityOptions{});
  CHECK(sensed.result.sensitivity == expected);
}

}  // namespace
}  // namespace ellitrack::track
