#include "track/moves.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "body/kinematics.h"
#include "body/model_io.h"
#include "body/rotation.h"

namespace ellitrack::track {
namespace {

const body::BodyModel& Adult() {
  static const body::BodyModel model =
      body::LoadModel(std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml");
  return model;
}

double AngleBetween(const glm::dmat3& a, const glm::dmat3& b) {
  const glm::dmat3 r = glm::transpose(a) * b;
  return std::acos(std::clamp((r[0][0] + r[1][1] + r[2][2] - 1.0) / 2.0, -1.0, 1.0));
}

// A pose well inside the limits, a few tens of degrees from zero everywhere.
body::Pose RandomPose(const body::BodyModel& model, std::mt19937& rng) {
  body::Pose p = body::ZeroPose(model);
  const std::vector<body::Limits> limits = body::DofLimits(model);
  for (std::size_t d = 3; d < p.dof.size(); ++d) {
    const double mid = 0.5 * (limits[d].min + limits[d].max), half = 0.3 * (limits[d].max - limits[d].min);
    p.dof[d] = std::uniform_real_distribution<double>(mid - half, mid + half)(rng);
  }
  p.dof[2] = 1.0;
  return p;
}

TEST_CASE("an isolated move turns one segment: its children keep their world orientation") {
  const body::BodyModel& model = Adult();
  const IsolatedMoves moves(model);
  const std::vector<bool> all(static_cast<std::size_t>(model.DofCount()), true);
  const std::vector<std::vector<int>> children = body::ChildrenOf(model);
  std::mt19937 rng(3);
  int tried = 0;
  for (int trial = 0; trial < 5; ++trial) {
    const body::Pose pose = RandomPose(model, rng);
    const std::vector<Rigid3> before = body::SegmentTransforms(model, pose);
    for (int dof = 3; dof < model.DofCount(); ++dof) {
      INFO("trial " << trial << " DoF " << body::DofNames(model)[static_cast<std::size_t>(dof)]);
      const int seg = dof < body::kRootDofCount ? 0 : 1 + (dof - body::kRootDofCount) / body::kAnglesPerJoint;
      CHECK(moves.Applicable(dof, all) == !children[static_cast<std::size_t>(seg)].empty());
      const std::optional<body::Pose> moved = moves.Move(pose, dof, 2.0);
      if (!moves.Applicable(dof, all)) {
        CHECK_FALSE(moved);
        continue;
      }
      if (!moved) continue;  // a re-solved child would leave its limits
      ++tried;
      CHECK(moved->dof[static_cast<std::size_t>(dof)] == Approx(pose.dof[static_cast<std::size_t>(dof)] + 2.0));
      const std::vector<Rigid3> after = body::SegmentTransforms(model, *moved);
      // The segment itself turned by 2 degrees ...
      CHECK(AngleBetween(before[static_cast<std::size_t>(seg)].rotation, after[static_cast<std::size_t>(seg)].rotation) ==
            Approx(body::Radians(2.0)).margin(1e-9));
      // ... its children did not turn, and nothing outside its subtree moved.
      for (int c : children[static_cast<std::size_t>(seg)])
        CHECK(AngleBetween(before[static_cast<std::size_t>(c)].rotation, after[static_cast<std::size_t>(c)].rotation) <
              1e-6);  // acos near 1: ~1e-8 of rounding
      for (std::size_t d = 0; d < pose.dof.size(); ++d) {
        const int owner = d < 6 ? 0 : 1 + static_cast<int>(d - 6) / 3;
        const bool child = std::find(children[static_cast<std::size_t>(seg)].begin(),
                                     children[static_cast<std::size_t>(seg)].end(),
                                     owner) != children[static_cast<std::size_t>(seg)].end();
        if (static_cast<int>(d) != dof && !child) CHECK(moved->dof[d] == pose.dof[d]);
      }
    }
  }
  CHECK(tried > 40);
}

TEST_CASE("isolated moves: not for translations, leaves or children the search may not change") {
  const body::BodyModel& model = Adult();
  const IsolatedMoves moves(model);
  std::vector<bool> allowed(static_cast<std::size_t>(model.DofCount()), true);
  const body::Pose zero = body::ZeroPose(model);
  CHECK_FALSE(moves.Applicable(0, allowed));  // root_x
  CHECK_FALSE(moves.Move(zero, 0, 0.01));
  const int wrist = body::FindDof(model, "l_wrist_flexion");  // the hand has no children
  CHECK_FALSE(moves.Applicable(wrist, allowed));
  const int elbow = body::FindDof(model, "l_elbow_flexion");
  CHECK(moves.Applicable(elbow, allowed));
  allowed[static_cast<std::size_t>(wrist + 2)] = false;  // the hand's joint is not the search's
  CHECK_FALSE(moves.Applicable(elbow, allowed));
  // Leaving the moved DoF's limits: no move.
  body::Pose at_limit = zero;
  at_limit.dof[static_cast<std::size_t>(elbow)] = body::DofLimits(model)[static_cast<std::size_t>(elbow)].max;
  CHECK_FALSE(moves.Move(at_limit, elbow, 1.0));
}

// A segment's distal point for the aimed moves (moves.h): its only child's
// joint centre, else its tip; none for several children.
std::optional<glm::dvec3> Distal(const body::BodyModel& model, const std::vector<std::vector<int>>& children,
                                 const std::vector<Rigid3>& world_from_segment, int s) {
  const std::vector<int>& kids = children[static_cast<std::size_t>(s)];
  if (kids.size() == 1) return world_from_segment[static_cast<std::size_t>(kids[0])].translation;
  const auto& tip = model.segments[static_cast<std::size_t>(s)].tip;
  if (kids.empty() && tip) return world_from_segment[static_cast<std::size_t>(s)] * *tip;
  return std::nullopt;
}

bool Below(const body::BodyModel& model, int segment, int ancestor) {
  for (int a = model.segments[static_cast<std::size_t>(segment)].parent; a >= 0;
       a = model.segments[static_cast<std::size_t>(a)].parent)
    if (a == ancestor) return true;
  return false;
}

TEST_CASE("an aimed move: every segment below points from its moved joint centre at its distal point's old place") {
  const body::BodyModel& model = Adult();
  const AimedMoves moves(model);
  const std::vector<bool> all(static_cast<std::size_t>(model.DofCount()), true);
  const std::vector<std::vector<int>> children = body::ChildrenOf(model);
  std::mt19937 rng(5);
  int tried = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const body::Pose pose = RandomPose(model, rng);
    const std::vector<Rigid3> before = body::SegmentTransforms(model, pose);
    for (int dof = 0; dof < model.DofCount(); ++dof) {
      INFO("trial " << trial << " DoF " << body::DofNames(model)[static_cast<std::size_t>(dof)]);
      const int seg = dof < body::kRootDofCount ? 0 : 1 + (dof - body::kRootDofCount) / body::kAnglesPerJoint;
      bool has_below = false;
      for (int c = 0; c < model.SegmentCount(); ++c) has_below = has_below || Below(model, c, seg);
      CHECK(moves.Applicable(dof, all) == has_below);
      const double delta = dof < 3 ? 0.02 : 3.0;  // metres, degrees
      const std::optional<body::Pose> moved = moves.Move(pose, dof, delta);
      if (!has_below) {
        CHECK_FALSE(moved);
        continue;
      }
      if (!moved) continue;  // a re-solved joint would leave its limits
      ++tried;
      CHECK(moved->dof[static_cast<std::size_t>(dof)] == Approx(pose.dof[static_cast<std::size_t>(dof)] + delta));
      const std::vector<Rigid3> after = body::SegmentTransforms(model, *moved);
      for (int c = 0; c < model.SegmentCount(); ++c) {
        INFO("segment " << model.segments[static_cast<std::size_t>(c)].name);
        if (!Below(model, c, seg)) {
          if (c != seg) CHECK(glm::length(after[static_cast<std::size_t>(c)].translation -
                                          before[static_cast<std::size_t>(c)].translation) < 1e-12);
          continue;
        }
        const std::optional<glm::dvec3> old_distal = Distal(model, children, before, c);
        const glm::dmat3& r0 = before[static_cast<std::size_t>(c)].rotation;
        const glm::dmat3& r1 = after[static_cast<std::size_t>(c)].rotation;
        if (!old_distal) {  // several children or no end point: the world orientation is kept
          CHECK(AngleBetween(r0, r1) < 1e-6);
          continue;
        }
        // Aimed: the new distal direction points at the old distal point ...
        const glm::dvec3 p1 = after[static_cast<std::size_t>(c)].translation;
        const glm::dvec3 new_distal = *Distal(model, children, after, c);
        const glm::dvec3 want = glm::normalize(*old_distal - p1), got = glm::normalize(new_distal - p1);
        CHECK(glm::length(glm::cross(want, got)) < 1e-6);
        CHECK(glm::dot(want, got) > 0);
        // ... by a swing: the segment's axis across that direction turned
        // only as much as the direction did (no roll about it).
        const glm::dvec3 d0 = glm::normalize(*old_distal - before[static_cast<std::size_t>(c)].translation);
        CHECK(AngleBetween(r0, r1) == Approx(std::acos(std::clamp(glm::dot(d0, got), -1.0, 1.0))).margin(1e-6));
      }
      // Nothing above the moved segment changed.
      for (std::size_t d = 0; d < pose.dof.size(); ++d) {
        const int owner = d < 6 ? 0 : 1 + static_cast<int>(d - 6) / 3;
        if (static_cast<int>(d) != dof && !Below(model, owner, seg)) CHECK(moved->dof[d] == pose.dof[d]);
      }
    }
  }
  CHECK(tried > 40);
}

TEST_CASE("an aimed root twist turns the pelvis and keeps the knees, ankles and toes in place") {
  const body::BodyModel& model = Adult();
  const AimedMoves moves(model);
  body::Pose pose = body::ZeroPose(model);
  pose.dof[2] = 1.0;
  for (const char* knee : {"l_knee_flexion", "r_knee_flexion"})  // off their limit: free to re-aim either way
    pose.dof[static_cast<std::size_t>(body::FindDof(model, knee))] = 20.0;
  const int twist = body::FindDof(model, "root_twist");
  const std::optional<body::Pose> moved = moves.Move(pose, twist, 4.0);
  REQUIRE(moved);
  const std::vector<Rigid3> before = body::SegmentTransforms(model, pose), after = body::SegmentTransforms(model, *moved);
  for (const char* name : {"l_thigh", "r_thigh", "l_shank", "r_shank", "l_foot", "r_foot"}) {
    INFO(name);
    const std::size_t s = static_cast<std::size_t>(model.FindSegment(name));
    const double moved_by = glm::length(after[s].translation - before[s].translation);
    if (std::string(name).find("thigh") != std::string::npos) CHECK(moved_by > 0.002);  // the hip centres move ...
    else CHECK(moved_by < 0.0005);  // ... the knees and ankles hardly (second order)
  }
  // A plain twist would have turned every segment by 4 degrees; the thorax keeps its orientation.
  const std::size_t thorax = static_cast<std::size_t>(model.FindSegment("thorax"));
  CHECK(AngleBetween(before[thorax].rotation, after[thorax].rotation) < body::Radians(0.5));
}

TEST_CASE("aimed moves: not for leaves or subtrees the search may not change, nor out of the limits") {
  const body::BodyModel& model = Adult();
  const AimedMoves moves(model);
  std::vector<bool> allowed(static_cast<std::size_t>(model.DofCount()), true);
  const body::Pose zero = body::ZeroPose(model);
  CHECK(moves.Applicable(0, allowed));  // root_x: the pelvis shifts, the limbs re-aimed
  const int wrist = body::FindDof(model, "l_wrist_flexion");  // the hand has nothing below
  CHECK_FALSE(moves.Applicable(wrist, allowed));
  CHECK_FALSE(moves.Move(zero, wrist, 1.0));
  const int shoulder = body::FindDof(model, "l_shoulder_flexion");
  CHECK(moves.Applicable(shoulder, allowed));
  allowed[static_cast<std::size_t>(wrist + 1)] = false;  // a joint below it is not the search's
  CHECK_FALSE(moves.Applicable(shoulder, allowed));
  CHECK_FALSE(moves.Applicable(0, allowed));
  body::Pose at_limit = zero;
  at_limit.dof[static_cast<std::size_t>(shoulder)] = body::DofLimits(model)[static_cast<std::size_t>(shoulder)].max;
  CHECK_FALSE(moves.Move(at_limit, shoulder, 1.0));
}

TEST_CASE("JointGrid: flexion x abduction around the pose, within the limits, the rest unchanged") {
  const body::BodyModel& model = Adult();
  body::Pose pose = body::ZeroPose(model);
  const int seg = model.FindSegment("l_upper_arm");
  const std::size_t first = static_cast<std::size_t>(body::JointDofIndex(seg));
  pose.dof[first] = 10.0;
  pose.dof[first + 1] = 20.0;
  pose.dof[first + 2] = 5.0;
  const std::vector<body::Limits> limits = body::DofLimits(model);
  const std::vector<body::Pose> grid = JointGrid(model, pose, seg, 10.0, 30.0);
  CHECK(grid.size() == 7 * 7);
  bool has_centre = false;
  for (const body::Pose& p : grid) {
    for (std::size_t d = 0; d < p.dof.size(); ++d)
      if (d != first && d != first + 1) CHECK(p.dof[d] == pose.dof[d]);
    CHECK(std::abs(p.dof[first] - 10.0) <= 30.0);
    CHECK(std::abs(p.dof[first + 1] - 20.0) <= 30.0);
    CHECK(std::fmod(p.dof[first] - 10.0 + 100.0, 10.0) == Approx(0.0).margin(1e-9));
    has_centre = has_centre || (p.dof[first] == 10.0 && p.dof[first + 1] == 20.0);
  }
  CHECK(has_centre);
  // The whole range: clipped by the limits (abduction -30..180, flexion -60..180).
  const std::vector<body::Pose> all = JointGrid(model, pose, seg, 10.0, 180.0);
  for (const body::Pose& p : all) {
    CHECK(limits[first].Contains(p.dof[first]));
    CHECK(limits[first + 1].Contains(p.dof[first + 1]));
  }
  CHECK(all.size() == 25 * 22);  // flexion -60..180 from 10: 25 values; abduction -30..180 from 20: 22
  CHECK(JointGrid(model, pose, 0, 10.0, 30.0).empty());   // the root has no joint
  CHECK(JointGrid(model, pose, seg, 0.0, 30.0).empty());  // no step
}

TEST_CASE("RotationScan: the other representation of the long-axis direction, its rotation across the limits") {
  const body::BodyModel& model = Adult();
  const int seg = model.FindSegment("r_upper_arm");
  const std::size_t first = static_cast<std::size_t>(body::JointDofIndex(seg));
  body::Pose pose = body::ZeroPose(model);
  // The half-twisting somersault's right arm as tracked (frame 8): flexion
  // 177, abduction 52.5, rotation 71.5; the truth is 0 / 130 / 0.
  pose.dof[first] = 177.0;
  pose.dof[first + 1] = 52.5;
  pose.dof[first + 2] = 71.5;
  const std::vector<std::string> names = body::PointNames(model);
  const std::size_t at = static_cast<std::size_t>(std::find(names.begin(), names.end(), "r_elbow") - names.begin());
  REQUIRE(at < names.size());
  const auto elbow = [&](const body::Pose& p) { return body::JointCentres(model, p)[at]; };
  const std::vector<body::Pose> scan = RotationScan(model, pose, seg, 10.0);
  REQUIRE(scan.size() == 18);  // rotation -88.5 .. 81.5 (from 71.5, 10 apart)
  bool near_truth = false;
  for (const body::Pose& p : scan) {
    for (std::size_t d = 0; d < p.dof.size(); ++d)
      if (d < first || d > first + 2) CHECK(p.dof[d] == pose.dof[d]);
    CHECK(p.dof[first] == Approx(-3.0));
    CHECK(p.dof[first + 1] == Approx(127.5));
    CHECK(body::LimitViolations(model, p).empty());
    // The same upper-arm direction: the elbow stays where it was.
    CHECK(glm::length(elbow(p) - elbow(pose)) < 1e-9);
    near_truth = near_truth || std::abs(p.dof[first + 2] - 1.5) < 1e-9;
  }
  CHECK(near_truth);
  // The other representation outside the limits: nothing to scan.
  pose.dof[first] = 30.0;  // flexion - 180 = -150 < -60 and + 180 = 210 > 180
  CHECK(RotationScan(model, pose, seg, 10.0).empty());
  const int knee = model.FindSegment("l_shank");
  CHECK(RotationScan(model, body::ZeroPose(model), knee, 10.0).empty());
  CHECK(RotationScan(model, pose, 0, 10.0).empty());
  CHECK(RotationScan(model, pose, seg, 0.0).empty());
}

}  // namespace
}  // namespace ellitrack::track
