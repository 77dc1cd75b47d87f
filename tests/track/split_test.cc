#include "track/split.h"

#include <cmath>
#include <set>
#include <string>

#include <catch2/catch.hpp>

#include "body/kinematics.h"
#include "analytic_objective.h"
#include "synthetic_sequence.h"

namespace ellitrack::track {
namespace {

const body::BodyModel& Adult() { return testing::AdultModel(); }

int Dof(const std::string& name) { return body::FindDof(Adult(), name); }

using testing::WorldPose;

const std::set<std::string> kRoundLimbs = {"l_upper_arm", "r_upper_arm", "l_forearm", "r_forearm",
                                           "l_thigh",     "r_thigh",     "l_shank",   "r_shank"};

// A pose whose elbows and knees are bent hinges (abduction 0), with wrists
// and ankles not rotated: the split's zero DoF all 0, the turns not.
body::Pose HingedPose() {
  body::Pose p = body::ZeroPose(Adult());
  p.dof[2] = 1.0;
  for (const char* side : {"l_", "r_"}) {
    const std::string s = side;
    p.dof[Dof(s + "shoulder_abduction")] = 60;
    p.dof[Dof(s + "shoulder_rotation")] = 20;
    p.dof[Dof(s + "elbow_flexion")] = 15;  // a turn of 30 moves 7.5 into the abduction (limits +-10)
    p.dof[Dof(s + "elbow_rotation")] = 30;
    p.dof[Dof(s + "hip_flexion")] = 30;
    p.dof[Dof(s + "hip_rotation")] = -15;
    p.dof[Dof(s + "knee_flexion")] = 15;
  }
  return body::ClampToLimits(Adult(), p);
}

// The same world pose with every turn moved (the angles split differently,
// the re-solved ones inside their limits: wrist rotation +-10, knee +-30).
body::Pose Scrambled(const body::Pose& pose, const LongAxisSplit& split) {
  const AimedMoves aimed(Adult());
  const double turns[] = {25, -8, 20, 8, -22, 7, -18, -6};  // in split.turns order: shoulder, elbow, hip, knee
  REQUIRE(split.turns.size() == std::size(turns));
  body::Pose p = pose;
  for (std::size_t i = 0; i < split.turns.size(); ++i) {
    const std::optional<body::Pose> moved = aimed.Move(p, split.turns[i], turns[i]);
    REQUIRE(moved);
    p = *moved;
  }
  return p;
}

TEST_CASE("split: the same world pose, the hinges' angles brought back to 0") {
  const LongAxisSplit split = DefaultSplit(Adult());
  const body::Pose truth = HingedPose();
  const body::Pose scrambled = Scrambled(truth, split);
  WorldPose objective(Adult(), truth, kRoundLimbs);
  const body::Pose both[] = {truth, scrambled};
  const std::vector<double> f = objective.Evaluate(both, 0, 0);
  REQUIRE(f[1] < 1e-6);  // the turns are invisible to this objective
  REQUIRE(SplitCost(split, scrambled) > 100.0);
  CHECK(SplitCost(split, truth) == 0.0);

  const std::vector<bool> free(static_cast<std::size_t>(Adult().DofCount()), true);
  const SplitResult r = SplitLongAxis(objective, Adult(), split, free, scrambled, f[1], 0);
  CHECK(r.score <= f[1] + split.tolerance);
  CHECK(r.turns_kept >= 8);
  CHECK(SplitCost(split, r.pose) < 0.01);
  for (int d : split.turns) CHECK(r.pose.dof[d] == Approx(truth.dof[d]).margin(0.5));
  for (const char* name : {"l_elbow_flexion", "r_elbow_flexion", "l_elbow_abduction", "l_knee_flexion", "r_knee_abduction"})
    CHECK(r.pose.dof[Dof(name)] == Approx(truth.dof[Dof(name)]).margin(0.2));
  CHECK(body::LimitViolations(Adult(), r.pose).empty());
}

TEST_CASE("split: no turn the images see, no turn of a held DoF or over a held joint") {
  const LongAxisSplit split = DefaultSplit(Adult());
  const body::Pose truth = HingedPose();
  const body::Pose scrambled = Scrambled(truth, split);
  const std::vector<bool> all_free(static_cast<std::size_t>(Adult().DofCount()), true);

  // The left upper arm is seen (not round): its turn would cost far more than the tolerance.
  std::set<std::string> round = kRoundLimbs;
  round.erase("l_upper_arm");
  WorldPose seen(Adult(), scrambled, round);  // the scrambled pose is the images' truth here
  const SplitResult r = SplitLongAxis(seen, Adult(), split, all_free, scrambled, 0.0, 0);
  CHECK(r.pose.dof[Dof("l_shoulder_rotation")] == scrambled.dof[Dof("l_shoulder_rotation")]);
  CHECK(r.pose.dof[Dof("r_shoulder_rotation")] == Approx(truth.dof[Dof("r_shoulder_rotation")]).margin(0.5));
  CHECK(r.score <= 4 * 2 * split.tolerance);

  // Held DoF: the turn itself, or the elbow its move would re-solve.
  std::vector<bool> free = all_free;
  free[static_cast<std::size_t>(Dof("r_shoulder_rotation"))] = false;
  free[static_cast<std::size_t>(Dof("l_elbow_flexion"))] = false;
  WorldPose blind(Adult(), truth, kRoundLimbs);
  const SplitResult h = SplitLongAxis(blind, Adult(), split, free, scrambled, 0.0, 0);
  CHECK(h.pose.dof[Dof("r_shoulder_rotation")] == scrambled.dof[Dof("r_shoulder_rotation")]);
  CHECK(h.pose.dof[Dof("l_shoulder_rotation")] == scrambled.dof[Dof("l_shoulder_rotation")]);
  CHECK(h.pose.dof[Dof("l_hip_rotation")] == Approx(truth.dof[Dof("l_hip_rotation")]).margin(0.5));
}

TEST_CASE("split: BestSplitTurn finds the turn on the kinematics alone, none when nothing lowers the cost") {
  const LongAxisSplit split = DefaultSplit(Adult());
  const AimedMoves aimed(Adult());
  const body::Pose truth = HingedPose();
  const int shoulder = Dof("l_shoulder_rotation");
  const std::optional<body::Pose> turned = aimed.Move(truth, shoulder, 33.0);
  REQUIRE(turned);
  CHECK(std::fabs(turned->dof[Dof("l_elbow_abduction")]) > 5.0);
  const std::optional<double> back = BestSplitTurn(aimed, split, *turned, shoulder);
  REQUIRE(back);
  CHECK(*back == Approx(-33.0).margin(0.05));
  CHECK_FALSE(BestSplitTurn(aimed, split, truth, shoulder));  // already at the least cost
  LongAxisSplit narrow = split;
  narrow.range_deg = 10.0;  // the way back is 33 degrees: only part of it
  const std::optional<double> part = BestSplitTurn(aimed, narrow, *turned, shoulder);
  REQUIRE(part);
  CHECK(*part == Approx(-10.0).margin(0.05));
  CHECK_FALSE(BestSplitTurn(aimed, split, truth, Dof("root_twist")));  // not a long-axis turn of the split, but no gain either
}

TEST_CASE("split: no default without the standard segments, and SplitCost weighs squares") {
  body::BodyModel tiny = Adult();
  tiny.segments.resize(3);  // pelvis and two more: no limbs
  CHECK(DefaultSplit(tiny).turns.empty());
  LongAxisSplit split;
  split.zero = {{Dof("l_knee_rotation"), 0.5}, {Dof("l_elbow_abduction"), 2.0}};
  body::Pose p = body::ZeroPose(Adult());
  p.dof[Dof("l_knee_rotation")] = 4.0;
  p.dof[Dof("l_elbow_abduction")] = -3.0;
  CHECK(SplitCost(split, p) == Approx(0.5 * 16 + 2.0 * 9));
}

}  // namespace
}  // namespace ellitrack::track
