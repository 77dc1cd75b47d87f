#include "track/frame_tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include <catch2/catch.hpp>

#include "body/customise.h"

#include "core/error.h"
#include "engine/gpu_engine.h"
#include "synthetic_sequence.h"

namespace ellitrack::track {
namespace {

using testing::AdultModel;
using testing::MakeSequence;
using testing::MovedDofs;

// The paper's synthetic experiment: only the moved variables are free.
Schedule PaperSchedule(const body::BodyModel& model) {
  std::string text = "fixed = [";
  for (const std::string& n : body::DofNames(model))
    if (std::find(MovedDofs().begin(), MovedDofs().end(), n) == MovedDofs().end()) text += "\"" + n + "\",";
  return ParseScheduleText(text + "]\n", model, "test");
}

// Largest error over frames of each moved DoF (m or deg); prints per-frame
// figures and per-stage times (quoted in docs/track.md).
std::vector<double> MaxErrors(const body::BodyModel& model, const std::vector<FrameResult>& results,
                              const testing::SyntheticSequence& seq) {
  std::vector<double> worst(MovedDofs().size(), 0.0);
  for (std::size_t f = 0; f < results.size(); ++f) {
    for (std::size_t i = 0; i < MovedDofs().size(); ++i) {
      const std::size_t d = static_cast<std::size_t>(body::FindDof(model, MovedDofs()[i]));
      worst[i] = std::max(worst[i], std::abs(results[f].pose.dof[d] - seq.truth[f].dof[d]));
    }
    std::printf("frame %zu: %.3f s, %ld evaluations, %ld Score calls, score %.1f\n", f, results[f].wall_s,
                results[f].evaluations, results[f].score_calls, results[f].score);
  }
  for (std::size_t i = 0; i < worst.size(); ++i)
    std::printf("  max |error| %-22s %.4f %s\n", MovedDofs()[i].c_str(), worst[i], i < 3 ? "m" : "deg");
  return worst;
}

// Bounds on the moved variables: root position within `pos_m`, angles within `deg`.
void RequireWithin(const std::vector<double>& worst, double pos_m, double deg) {
  for (std::size_t i = 0; i < worst.size(); ++i) {
    INFO(MovedDofs()[i] << " error " << worst[i]);
    CHECK(worst[i] <= (i < 3 ? pos_m : deg));
  }
}

// Bounds of the accuracy tests (192x144, 3 views, ~14 mm per pixel at the
// subject, targets rendered from a body 3 % larger in every solid, noise
// sigma 2/255): root position within 8 mm (about half a pixel; measured max
// 5 mm) and angles within 2 degrees (measured max 1.2; the paper's synthetic
// result: max 0.7-2.9 degrees).
constexpr double kPosBound = 0.008, kDegBound = 2.0;

TEST_CASE("a synthetic sequence is tracked from a perturbed start (CPU twin, backgrounds)") {
  const body::BodyModel& model = AdultModel();
  const testing::SyntheticSequence seq = MakeSequence(3, 192, 144);
  engine::CpuEngine cpu;
  cpu.SetScene(seq.views, seq.lighting);
  SequenceOptions options;
  options.num_frames = 3;
  options.track.score.weights.background = true;
  const Schedule schedule = PaperSchedule(model);
  std::vector<int> seen;
  const auto results = TrackSequence(
      cpu, model, schedule, testing::PerturbedStart(model), options, [&](int f) { return seq.Images(f); },
      [&](int f, const FrameResult& r) {
        seen.push_back(f);
        CHECK(r.evaluations > 0);
      });
  CHECK(seen == std::vector<int>{0, 1, 2});
  REQUIRE(results.size() == 3);
  RequireWithin(MaxErrors(model, results, seq), kPosBound, kDegBound);
  for (const FrameResult& r : results) {
    CHECK(body::LimitViolations(model, r.pose).empty());
    // Stages without free DoF are skipped: root, arms, legs, body per round.
    CHECK(r.stages.size() == 4 * schedule.rounds.size());
    // The frame's score (level 0, all segments) of the start and after each round.
    long evals = 1 + static_cast<long>(schedule.rounds.size());
    for (const StageTiming& t : r.stages) evals += t.evaluations;
    CHECK(evals == r.evaluations);
  }

  SECTION("a round's stage list runs only those stages, in the schedule's order") {
    Schedule some = schedule;
    some.rounds[1].stages = {"body", "root"};
    some.rounds[2].stages = {"legs"};
    SequenceOptions one = options;
    one.num_frames = 1;
    const auto r = TrackSequence(cpu, model, some, testing::PerturbedStart(model), one,
                                 [&](int f) { return seq.Images(f); });
    REQUIRE(r.size() == 1);
    std::vector<std::string> ran;
    for (const StageTiming& t : r[0].stages) ran.push_back(std::to_string(t.round) + "." + t.stage);
    CHECK(ran == std::vector<std::string>{"0.root", "0.arms", "0.legs", "0.body", "1.root", "1.body", "2.legs"});
  }
  SECTION("resuming from frame 1 with the first result as history gives the same poses") {
    SequenceOptions resume = options;
    resume.first_frame = 1;
    resume.num_frames = 2;
    resume.history = {results[0].pose};
    const auto resumed = TrackSequence(cpu, model, schedule, body::ZeroPose(model), resume,
                                       [&](int f) { return seq.Images(f); });
    REQUIRE(resumed.size() == 2);
    CHECK(resumed[0].pose.dof == results[1].pose.dof);
    CHECK(resumed[1].pose.dof == results[2].pose.dof);
  }
}

TEST_CASE("without backgrounds the uncovered-pixel cost keeps the comparison fair") {
  const body::BodyModel& model = AdultModel();
  const testing::SyntheticSequence seq = MakeSequence(2, 192, 144, /*with_backgrounds=*/false);
  engine::CpuEngine cpu;
  cpu.SetScene(seq.views, seq.lighting);
  SequenceOptions options;
  options.num_frames = 2;
  const auto results = TrackSequence(cpu, model, PaperSchedule(model), testing::PerturbedStart(model), options,
                                     [&](int f) { return seq.Images(f); });
  RequireWithin(MaxErrors(model, results, seq), kPosBound, kDegBound);

  SECTION("asking for the background term without backgrounds is an error") {
    options.track.score.weights.background = true;
    CHECK_THROWS_WITH(TrackSequence(cpu, model, PaperSchedule(model), testing::PerturbedStart(model), options,
                                    [&](int f) { return seq.Images(f); }),
                      Catch::Contains("background images"));
  }
}

TEST_CASE("the GPU engine tracks a frame (validation layer clean)") {
  const body::BodyModel& model = AdultModel();
  const testing::SyntheticSequence seq = MakeSequence(1, 192, 144);
  engine::GpuEngine gpu(testing::TestContext());
  gpu.SetScene(seq.views, seq.lighting);
  gpu.SetImages(seq.Images(0));
  TrackOptions options;
  options.score.weights.background = true;
  const FrameResult r = TrackFrame(gpu, model, PaperSchedule(model), testing::PerturbedStart(model), options);
  RequireWithin(MaxErrors(model, {r}, seq), kPosBound, kDegBound);
  testing::RequireNoValidationMessages();
}

TEST_CASE("with all 57 DoF free the joint centres and the root are recovered") {
  // Limb rotations about their long axes and clavicle vs shoulder angles are
  // barely observable, so the angles of the arms are not asserted here; the
  // points are. Bounds: every joint centre and tip within 3 cm (about 2
  // pixels at 192x144; measured max 2.4 cm), root within 15 mm and 3 deg
  // (measured 10 mm, 2.2 deg).
  const body::BodyModel& model = AdultModel();
  const testing::SyntheticSequence seq = MakeSequence(2, 192, 144);
  engine::CpuEngine cpu;
  cpu.SetScene(seq.views, seq.lighting);
  SequenceOptions options;
  options.num_frames = 2;
  options.track.score.weights.background = true;
  const auto results = TrackSequence(cpu, model, DefaultSchedule(model), testing::PerturbedStart(model), options,
                                     [&](int f) { return seq.Images(f); });
  const std::vector<double> worst = MaxErrors(model, results, seq);
  for (std::size_t i = 0; i < 6; ++i) {
    INFO(MovedDofs()[i] << " error " << worst[i]);
    CHECK(worst[i] <= (i < 3 ? 0.015 : 3.0));
  }
  const std::vector<std::string> names = body::PointNames(model);
  for (std::size_t f = 0; f < results.size(); ++f) {
    const auto got = body::JointCentres(model, results[f].pose), want = body::JointCentres(model, seq.truth[f]);
    for (std::size_t i = 0; i < got.size(); ++i) {
      INFO("frame " << f << " point " << names[i] << " error " << glm::length(got[i] - want[i]) << " m");
      CHECK(glm::length(got[i] - want[i]) <= 0.03);
    }
  }
}

// Counts what reaches the engine, delegating to the CPU twin.
class CountingEngine final : public engine::Engine {
 public:
  std::vector<engine::ViewScore> Score(const engine::Batch& batch, engine::BatchStats* stats) override {
    ++calls;
    candidates += batch.num_candidates;
    return inner_.Score(batch, stats);
  }
  std::vector<engine::Render> RenderViews(std::span<const Ellipsoid> e, std::uint64_t active, int level) override {
    return inner_.RenderViews(e, active, level);
  }
  std::string name() const override { return "counting"; }
  long calls = 0, candidates = 0;

 private:
  void OnSceneChanged() override { inner_.SetScene(views_, lighting_); }
  void OnImagesChanged() override { inner_.SetImages(images_); }
  engine::CpuEngine inner_;
};

TEST_CASE("one engine call per pattern: evaluations and calls are counted as the engine sees them") {
  const body::BodyModel& model = AdultModel();
  const testing::SyntheticSequence seq = MakeSequence(1, 96, 72);
  CountingEngine engine;
  engine.SetScene(seq.views, seq.lighting);
  engine.SetImages(seq.Images(0));
  Schedule schedule = DefaultSchedule(model);
  schedule.stages.resize(1);  // root only, 6 DoF with pairs: 12 + 60 candidates per pattern
  schedule.rounds.resize(1);
  TrackOptions options;
  options.score.incremental = false;  // the engine then sees exactly the poses the searches score
  const FrameResult r = TrackFrame(engine, model, schedule, testing::PerturbedStart(model), options);
  CHECK(engine.calls == r.score_calls);
  CHECK(engine.candidates == r.evaluations);
  // Incremental scoring adds the reference pose to each batch, not evaluations,
  // and changes no score: the search takes exactly the same path.
  CountingEngine incremental_engine;
  incremental_engine.SetScene(seq.views, seq.lighting);
  incremental_engine.SetImages(seq.Images(0));
  options.score.incremental = true;
  const FrameResult ri = TrackFrame(incremental_engine, model, schedule, testing::PerturbedStart(model), options);
  CHECK(ri.pose.dof == r.pose.dof);
  CHECK(ri.score == r.score);
  CHECK(ri.evaluations == r.evaluations);
  CHECK(incremental_engine.candidates > ri.evaluations);
  REQUIRE(r.stages.size() == 1);
  // Every pattern batch holds at least the 72 moves (plus the centre first,
  // plus up to 2 acceleration candidates), so calls << candidates.
  CHECK(r.stages[0].evaluations >= 72 * r.stages[0].score_calls);
  CHECK(r.stages[0].evaluations <= 75 * r.stages[0].score_calls);
  CHECK(r.score_calls == r.stages[0].score_calls + 2);  // + the frame score before and after the round

  SECTION("with pattern moves the engine still sees exactly what is counted") {
    // The moves after each move are batches of one or two poses, so there
    // are fewer than 72 candidates per call on average.
    schedule.rounds[0].pattern_moves = true;
    options.score.incremental = false;
    CountingEngine moves_engine;
    moves_engine.SetScene(seq.views, seq.lighting);
    moves_engine.SetImages(seq.Images(0));
    const FrameResult rm = TrackFrame(moves_engine, model, schedule, testing::PerturbedStart(model), options);
    CHECK(moves_engine.calls == rm.score_calls);
    CHECK(moves_engine.candidates == rm.evaluations);
    REQUIRE(rm.stages.size() == 1);
    CHECK(rm.stages[0].evaluations < 72 * rm.stages[0].score_calls);
  }
}

TEST_CASE("frame tracker error paths") {
  const body::BodyModel& model = AdultModel();
  const testing::SyntheticSequence seq = MakeSequence(1, 64, 48);
  engine::CpuEngine cpu;
  cpu.SetScene(seq.views, seq.lighting);
  const Schedule schedule = PaperSchedule(model);
  SECTION("a start pose of the wrong size") {
    cpu.SetImages(seq.Images(0));
    CHECK_THROWS_AS(TrackFrame(cpu, model, schedule, body::Pose{{0.0, 1.0}}), InvalidArgument);
  }
  SECTION("a pyramid level the images lack") {
    cpu.SetImages(std::make_shared<engine::FrameImages>(seq.views, seq.targets[0], seq.backgrounds, 1));
    Schedule as_written = schedule;
    as_written.min_body_px = 0;  // at 64 x 48 the rule would not ask for level 2 at all
    CHECK_THROWS_WITH(TrackFrame(cpu, model, as_written, testing::PerturbedStart(model)),
                      Catch::Contains("pyramid level 2"));
  }
  SECTION("no images for a frame") {
    SequenceOptions options;
    CHECK_THROWS_WITH(TrackSequence(cpu, model, schedule, testing::PerturbedStart(model), options,
                                    [](int) { return std::shared_ptr<const engine::FrameImages>(); }),
                      Catch::Contains("no images for frame 0"));
  }
}

// Timing of the benchmark: 3 views at 768x576, all 57 DoF free
// (run by hand: test_track_frame_tracker "[.bench]").
TEST_CASE("benchmark: 768x576, 3 views, all DoF free", "[.bench]") {
  const body::BodyModel& model = AdultModel();
  const testing::SyntheticSequence seq = MakeSequence(2, 768, 576);
  engine::CpuEngine cpu;
  engine::GpuEngine gpu(testing::TestContext());
  for (engine::Engine* e : {static_cast<engine::Engine*>(&cpu), static_cast<engine::Engine*>(&gpu)}) {
    e->SetScene(seq.views, seq.lighting);
    SequenceOptions options;
    options.num_frames = 2;
    options.track.score.weights.background = true;
    const auto results = TrackSequence(*e, model, DefaultSchedule(model), testing::PerturbedStart(model), options,
                                       [&](int f) { return seq.Images(f); });
    std::printf("%s\n", e->name().c_str());
    MaxErrors(model, results, seq);
    for (const StageTiming& t : results.back().stages)
      std::printf("  round %d level %d %-6s %6ld evals %4ld calls %.3f s\n", t.round, t.level, t.stage.c_str(),
                  t.evaluations, t.score_calls, t.wall_s);
  }
}

}  // namespace
}  // namespace ellitrack::track

namespace ellitrack::track {
namespace {

// One frame of MakeSequence(1, 96, 72) on the CPU twin, images set, and the
// default schedule cut to one round at full resolution (judged at the level
// it searches: a round that worsens level 0 is undone).
struct TinyFrame : testing::OneFrame {
  Schedule schedule = DefaultSchedule(AdultModel());
  TinyFrame() : OneFrame(96, 72) {
    schedule.rounds.resize(1);
    schedule.rounds[0].level = 0;
  }
};

TEST_CASE("DoF the schedule holds fixed stay at the start pose") {
  const body::BodyModel& model = AdultModel();
  TinyFrame t;
  engine::CpuEngine& cpu = t.cpu;
  Schedule& schedule = t.schedule;
  const int twist = body::FindDof(model, "root_twist"), knee = body::FindDof(model, "l_knee_flexion");
  schedule.free[static_cast<std::size_t>(twist)] = false;
  schedule.free[static_cast<std::size_t>(knee)] = false;
  const body::Pose start = testing::PerturbedStart(model);
  const FrameResult r = TrackFrame(cpu, model, schedule, start, {});
  CHECK(r.pose.dof[static_cast<std::size_t>(twist)] == start.dof[static_cast<std::size_t>(twist)]);
  CHECK(r.pose.dof[static_cast<std::size_t>(knee)] == start.dof[static_cast<std::size_t>(knee)]);
  CHECK(r.pose.dof != start.dof);  // the other DoF did move
}

}  // namespace
}  // namespace ellitrack::track

namespace ellitrack::track {
namespace {

using testing::OneFrame;

TEST_CASE("a frame started at the truth ends with a frame score no worse than the truth's") {
  const body::BodyModel& model = AdultModel();
  OneFrame one;
  const testing::SyntheticSequence& seq = one.seq;
  engine::CpuEngine& cpu = one.cpu;
  const TrackOptions& options = one.options;
  const Schedule schedule = DefaultSchedule(model);
  const FrameResult r = TrackFrame(cpu, model, schedule, seq.truth[0], options);
  EngineObjective objective(cpu, model, options.score);
  const std::uint64_t all = schedule.RenderedSegments(schedule.rounds.size(), 0);
  const body::Pose truth[] = {seq.truth[0]};
  CHECK(r.score <= objective.Evaluate(truth, all, 0)[0]);
  const body::Pose final_pose[] = {r.pose};  // r.score is the final pose's frame score
  CHECK(objective.Evaluate(final_pose, all, 0)[0] == r.score);
}

// The arms stage alone for the left shoulder's flexion and abduction, the
// start's abduction 70 degrees off (the torso is rendered by the root stage,
// which has nothing to fit). Returns the abduction error (deg).
double ArmError(bool scan) {
  const body::BodyModel& model = AdultModel();
  OneFrame one;
  const testing::SyntheticSequence& seq = one.seq;
  engine::CpuEngine& cpu = one.cpu;
  const TrackOptions& options = one.options;
  const int abduction = body::FindDof(model, "l_shoulder_abduction");
  body::Pose start = seq.truth[0];
  start.dof[static_cast<std::size_t>(abduction)] += 70.0;
  Schedule schedule = DefaultSchedule(model);
  schedule.stages.resize(3);
  schedule.rounds.resize(1);
  schedule.min_body_px = 0;  // the scan at 1/4 resolution, where it is needed (the rule would use full resolution here)
  for (Stage& st : schedule.stages) st.dofs.clear(), st.scan.clear();
  schedule.stages[2].dofs = {abduction - 1, abduction};
  if (scan) schedule.stages[2].scan = {model.FindSegment("l_upper_arm")};
  const FrameResult r = TrackFrame(cpu, model, schedule, start, options);
  return r.pose.dof[static_cast<std::size_t>(abduction)] - seq.truth[0].dof[static_cast<std::size_t>(abduction)];
}

// The right arm started on the other side of its angle sequence: the
// truth's (0, 35, 0), its elbow bent 60 degrees (so that the arm's turn
// about its own axis shows), is also (180, 145, 180); the start (180, 145,
// 90) points the upper arm the same way, turned 90 degrees about its own
// axis, and the rotation's +-90 limits keep a local search from the exact
// twin. One full-resolution single-variable round of the arms stage alone
// (the shoulder and elbow), no hedge; `setup` switches the remedy on.
// Returns the abduction error (deg).
double OtherSideError(const std::function<void(Schedule&)>& setup) {
  const body::BodyModel& model = AdultModel();
  OneFrame one(160, 120, [&](body::Pose& p) { testing::Set(model, p, "r_elbow_flexion", 60.0); });
  const body::Pose truth = one.seq.truth[0];
  const int flexion = body::FindDof(model, "r_shoulder_flexion");
  body::Pose start = truth;
  start.dof[static_cast<std::size_t>(flexion)] = 180.0;
  start.dof[static_cast<std::size_t>(flexion + 1)] = 180.0 - truth.dof[static_cast<std::size_t>(flexion + 1)];
  start.dof[static_cast<std::size_t>(flexion + 2)] = 90.0;
  Schedule schedule = DefaultSchedule(model);
  schedule.stages.resize(3);
  schedule.rounds = {Round{0, 0.25, Method::kSingle, 0.25, 0.5, true, false}};
  for (Stage& st : schedule.stages) st.dofs.clear(), st.scan.clear();
  const int elbow = body::FindDof(model, "r_elbow_flexion");
  schedule.stages[2].dofs = {flexion, flexion + 1, flexion + 2, elbow, elbow + 1, elbow + 2};
  setup(schedule);
  const FrameResult r = TrackFrame(one.cpu, model, schedule, start, one.options);
  return r.pose.dof[static_cast<std::size_t>(flexion + 1)] - truth.dof[static_cast<std::size_t>(flexion + 1)];
}

TEST_CASE("the branch check brings an arm back from the other side of its angle sequence") {
  const double with_check = OtherSideError([](Schedule& s) { s.branch_check = true; });
  const double without = OtherSideError([](Schedule&) {});
  INFO("abduction error with the branch check " << with_check << " deg, without " << without << " deg");
  CHECK(std::abs(with_check) <= 4.0);
  CHECK(std::abs(without) > 60.0);  // still on the other side: 145 against 35
}

TEST_CASE("the scan's rotation batch finds the other side a narrow joint scan cannot reach") {
  const int arm = AdultModel().FindSegment("r_upper_arm");
  auto narrow = [&](bool rotation) {
    return [=](Schedule& s) {
      s.stages[2].scan = {arm};
      s.stages[2].scan_range_deg = 20.0;  // the grid stays on the start's side
      s.stages[2].scan_rotation = rotation;
    };
  };
  const double with_rotation = OtherSideError(narrow(true));
  const double without = OtherSideError(narrow(false));
  INFO("abduction error with the rotation batch " << with_rotation << " deg, without " << without << " deg");
  CHECK(std::abs(with_rotation) <= 4.0);
  CHECK(std::abs(without) > 60.0);
}

TEST_CASE("rounds run only as coarse as keeps the body min_body_px tall") {
  const body::BodyModel& model = AdultModel();
  const testing::SyntheticSequence seq = MakeSequence(1, 64, 48);
  engine::CpuEngine cpu;
  cpu.SetScene(seq.views, seq.lighting);
  // The stature over the root's depth, in each view's pixels; the median of the three.
  std::vector<double> px;
  const glm::dvec3 root = body::JointCentres(model, seq.truth[0])[0];
  for (const engine::View& v : seq.views)
    px.push_back(body::Stature(model) * std::sqrt(v.fx * v.fy) / (v.cam_from_world * root).z);
  std::sort(px.begin(), px.end());
  const double height = BodyHeightPx(cpu, model, seq.truth[0]);
  CHECK(height == Approx(px[1]));
  CHECK(height > 30);  // about 39 px: too small for 1/2 and 1/4 at the default 48
  CHECK(height < 96);

  const Schedule given = DefaultSchedule(model);  // levels 2, 1, 0
  REQUIRE(given.min_body_px == 48.0);
  auto levels = [](const Schedule& s) {
    std::vector<int> out;
    for (const Round& r : s.rounds) out.push_back(r.level);
    return out;
  };
  CHECK(levels(LevelsForBody(given, 200.0)) == std::vector<int>{2, 1, 0});  // 50 px at 1/4
  CHECK(levels(LevelsForBody(given, 120.0)) == std::vector<int>{1, 1, 0});  // 30 at 1/4, 60 at 1/2
  CHECK(levels(LevelsForBody(given, 90.0)) == std::vector<int>{0, 0, 0});   // 45 at 1/2
  Schedule off = given;
  off.min_body_px = 0;
  CHECK(levels(LevelsForBody(off, 10.0)) == std::vector<int>{2, 1, 0});

  // TrackFrame runs (and records) the lowered levels: images with the full
  // level alone are enough here.
  cpu.SetImages(std::make_shared<engine::FrameImages>(seq.views, seq.targets[0], seq.backgrounds, 1));
  TrackOptions options;
  options.score.weights.background = true;
  const FrameResult r = TrackFrame(cpu, model, PaperSchedule(model), testing::PerturbedStart(model), options);
  REQUIRE_FALSE(r.stages.empty());
  for (const StageTiming& t : r.stages) CHECK(t.level == 0);
  Schedule as_written = PaperSchedule(model);
  as_written.min_body_px = 0;
  CHECK_THROWS_WITH(TrackFrame(cpu, model, as_written, testing::PerturbedStart(model), options),
                    Catch::Contains("pyramid level 2"));
}

TEST_CASE("the first round's joint scan finds an arm the start put 70 degrees off") {
  const double with_scan = ArmError(true), without = ArmError(false);
  INFO("abduction error with the scan " << with_scan << " deg, without " << without << " deg");
  CHECK(std::abs(with_scan) <= 4.0);
  // Without the scan the downhill search stays stuck (measured 64 deg): the
  // case the scan is for.
  CHECK(std::abs(without) > 20.0);
  std::printf("arm 70 deg off: error with the scan %.2f deg, without %.2f deg\n", with_scan, without);
}

TEST_CASE("the sensitivity after the search changes neither the pose nor the score") {
  const body::BodyModel& model = AdultModel();
  TinyFrame t;
  engine::CpuEngine& cpu = t.cpu;
  Schedule& schedule = t.schedule;
  const int knee = body::FindDof(model, "l_knee_flexion");
  schedule.free[static_cast<std::size_t>(knee)] = false;
  const body::Pose start = testing::PerturbedStart(model);
  const FrameResult plain = TrackFrame(cpu, model, schedule, start, {});
  TrackOptions options;
  options.sensitivity = SensitivityOptions{};
  const FrameResult r = TrackFrame(cpu, model, schedule, start, options);
  CHECK(plain.sensitivity.empty());
  CHECK(r.pose.dof == plain.pose.dof);
  CHECK(r.score == plain.score);
  REQUIRE(r.sensitivity.size() == static_cast<std::size_t>(model.DofCount()));
  CHECK(std::isnan(r.sensitivity[static_cast<std::size_t>(knee)]));  // held: not probed
  // A whole-body move of 1 cm costs more than turning the head about its own axis.
  const double root_x = r.sensitivity[0], neck = r.sensitivity[static_cast<std::size_t>(body::FindDof(model, "neck_rotation"))];
  CHECK(root_x > 0);
  CHECK(root_x > neck);
  REQUIRE(!r.stages.empty());
  CHECK(r.stages.back().stage == "sensitivity");
  CHECK(r.stages.back().round == static_cast<int>(schedule.rounds.size()));
  CHECK(r.evaluations == plain.evaluations + r.stages.back().evaluations);
  CHECK(r.stages.back().evaluations > model.DofCount());  // both sides of most DoF, in one call
  CHECK(r.stages.back().score_calls == 1);
}

}  // namespace
}  // namespace ellitrack::track
