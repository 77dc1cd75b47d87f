#include "track/root_search.h"

#include <string>

#include <catch2/catch.hpp>

#include "body/kinematics.h"
#include "core/error.h"
#include "track/moves.h"
#include "analytic_objective.h"
#include "synthetic_sequence.h"

namespace ellitrack::track {
namespace {

const body::BodyModel& Adult() { return testing::AdultModel(); }

int Dof(const std::string& name) { return body::FindDof(Adult(), name); }

using testing::WorldPose;

body::Pose Flight() {
  body::Pose p = body::ZeroPose(Adult());
  p.dof[2] = 1.2;
  p.dof[Dof("root_somersault")] = 40;
  p.dof[Dof("l_shoulder_abduction")] = 80;
  p.dof[Dof("r_shoulder_abduction")] = 60;
  p.dof[Dof("l_hip_flexion")] = 30;
  p.dof[Dof("r_hip_flexion")] = 25;
  p.dof[Dof("l_knee_flexion")] = 20;
  return body::ClampToLimits(Adult(), p);
}

// The pelvis moved as the refinements leave it: root_x, root_z and the
// somersault at once, the limbs re-aimed at their distal points.
body::Pose PelvisOff(const body::Pose& truth) {
  const AimedMoves aimed(Adult());
  body::Pose p = truth;
  for (const auto& [name, delta] : {std::pair<const char*, double>{"root_x", 0.006}, {"root_z", -0.004},
                                    {"root_somersault", 2.0}, {"root_tilt", -0.8}}) {
    const std::optional<body::Pose> q = aimed.Move(p, Dof(name), delta);
    REQUIRE(q);
    p = *q;
  }
  return p;
}

TEST_CASE("root search: the pelvis brought back along the composed aimed moves") {
  const body::Pose truth = Flight();
  const body::Pose start = PelvisOff(truth);
  WorldPose objective(Adult(), truth);
  const body::Pose one[] = {start};
  const double f0 = objective.Evaluate(one, 0, 0)[0];
  REQUIRE(f0 > 10.0);
  const std::vector<bool> free(static_cast<std::size_t>(Adult().DofCount()), true);
  objective.batches = 0;
  const RootSearchOptions options;
  const RootSearchResult r = SearchRoot(objective, Adult(), free, start, f0, 0, options);
  CHECK(objective.batches == options.generations);  // one batch per generation
  CHECK(r.evaluations == static_cast<long>(options.generations) * options.population);
  // (Not to 0: an aimed move swings the limbs without turning them about
  // their new direction, so the moves back leave their twist.)
  CHECK(r.score < 0.2 * f0);
  for (const char* name : {"root_x", "root_y", "root_z"})
    CHECK(r.pose.dof[Dof(name)] == Approx(truth.dof[Dof(name)]).margin(3e-4));
  for (const char* name : {"root_somersault", "root_tilt", "root_twist", "l_hip_flexion", "r_hip_flexion"})
    CHECK(r.pose.dof[Dof(name)] == Approx(truth.dof[Dof(name)]).margin(0.15));
  CHECK(body::LimitViolations(Adult(), r.pose).empty());

  // Deterministic: the same inputs, the same pose.
  const RootSearchResult again = SearchRoot(objective, Adult(), free, start, f0, 0, options);
  CHECK(again.pose.dof == r.pose.dof);
  CHECK(again.score == r.score);
}

TEST_CASE("root search: nothing lower, nothing free or no generations leave the pose") {
  const body::Pose truth = Flight();
  WorldPose objective(Adult(), truth);
  const std::vector<bool> free(static_cast<std::size_t>(Adult().DofCount()), true);
  // At the minimum: every candidate scores higher, the pose stays.
  const RootSearchResult at_min = SearchRoot(objective, Adult(), free, truth, 0.0, 0, RootSearchOptions{});
  CHECK(at_min.pose.dof == truth.dof);
  CHECK(at_min.score == 0.0);

  const body::Pose start = PelvisOff(truth);
  const body::Pose one[] = {start};
  const double f0 = objective.Evaluate(one, 0, 0)[0];
  RootSearchOptions none;
  none.generations = 0;
  objective.batches = 0;
  CHECK(SearchRoot(objective, Adult(), free, start, f0, 0, none).pose.dof == start.dof);
  CHECK(objective.batches == 0);

  // The root held: no move applies.
  std::vector<bool> held = free;
  for (int d = 0; d < body::kRootDofCount; ++d) held[static_cast<std::size_t>(d)] = false;
  const RootSearchResult r = SearchRoot(objective, Adult(), held, start, f0, 0, RootSearchOptions{});
  CHECK(r.pose.dof == start.dof);
  CHECK(r.evaluations == 0);

  RootSearchOptions tiny;
  tiny.population = 3;
  CHECK_THROWS_AS(SearchRoot(objective, Adult(), free, start, f0, 0, tiny), InvalidArgument);
}

}  // namespace
}  // namespace ellitrack::track
