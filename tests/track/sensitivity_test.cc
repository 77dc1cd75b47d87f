#include "track/sensitivity.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "analytic_objective.h"
#include "core/error.h"
#include "synthetic_sequence.h"

namespace ellitrack::track {
namespace {

using testing::AdultModel;
using testing::Quadratic;

int Dof(const char* name) { return body::FindDof(AdultModel(), name); }

std::size_t At(int dof) { return static_cast<std::size_t>(dof); }

TEST_CASE("sensitivity: w step^2 on a quadratic, one batch, NaN for DoF not asked") {
  const body::BodyModel& model = AdultModel();
  const int x = Dof("root_x"), twist = Dof("root_twist"), abd = Dof("l_shoulder_abduction"), hip = Dof("r_hip_flexion");
  body::Pose pose = body::ZeroPose(model);
  pose.dof[At(abd)] = 40.0;
  pose.dof[At(twist)] = 3.0;
  // Minimum in root_x and the abduction; the twist 2 degrees from its minimum.
  Quadratic q(model, {x, twist, abd}, {pose.dof[At(x)], 1.0, 40.0}, {3.0, 2.0, 0.5});
  const body::Pose one[] = {pose};
  const double score = q.Evaluate(one, ~0ull, 0)[0];
  q.batch_sizes.clear();
  const std::vector<int> asked = {x, twist, abd, hip};
  const std::vector<double> s = DofSensitivity(q, pose, score, ~0ull, 0, asked);
  REQUIRE(s.size() == static_cast<std::size_t>(model.DofCount()));
  CHECK(s[At(x)] == Approx(3.0 * 0.01 * 0.01));
  CHECK(s[At(twist)] == Approx(2.0));  // the mean of both sides: w step^2 anywhere on a quadratic
  CHECK(s[At(abd)] == Approx(0.5));
  CHECK(s[At(hip)] == 0.0);  // asked, but the objective ignores it
  for (int d = 0; d < model.DofCount(); ++d)
    if (std::find(asked.begin(), asked.end(), d) == asked.end()) CHECK(std::isnan(s[At(d)]));
  REQUIRE(q.batch_sizes.size() == 1);
  CHECK(q.batch_sizes[0] == 8);
  CHECK_FALSE(q.out_of_limits);
}

TEST_CASE("sensitivity at a limit uses the side inside it, NaN when neither side fits") {
  const body::BodyModel& model = AdultModel();
  const int knee = Dof("l_knee_flexion");
  const body::Limits limits = body::DofLimits(model)[At(knee)];
  body::Pose pose = body::ZeroPose(model);
  pose.dof[At(knee)] = limits.min;
  // The minimum 5 degrees inside the range: the one move (+1) scores better.
  Quadratic q(model, {knee}, {limits.min + 5.0}, {1.0});
  const std::vector<double> s = DofSensitivity(q, pose, 25.0, ~0ull, 0, std::vector<int>{knee});
  CHECK(s[At(knee)] == Approx(16.0 - 25.0));  // negative: not a minimum along this DoF
  CHECK_FALSE(q.out_of_limits);
  REQUIRE(q.batch_sizes.size() == 1);
  CHECK(q.batch_sizes[0] == 1);

  // A step wider than the joint's whole range: no move fits, nothing is scored.
  q.batch_sizes.clear();
  SensitivityOptions wide;
  wide.step_deg = (limits.max - limits.min) + 1.0;
  const std::vector<double> none = DofSensitivity(q, pose, 25.0, ~0ull, 0, std::vector<int>{knee}, wide);
  CHECK(std::isnan(none[At(knee)]));
  CHECK(q.batch_sizes.empty());
}

TEST_CASE("sensitivity errors") {
  const body::BodyModel& model = AdultModel();
  Quadratic q(model, {0}, {0.0}, {1.0});
  const body::Pose pose = body::ZeroPose(model);
  CHECK_THROWS_AS(DofSensitivity(q, body::Pose{{1.0, 2.0}}, 0.0, ~0ull, 0, std::vector<int>{0}), InvalidArgument);
  CHECK_THROWS_AS(DofSensitivity(q, pose, 0.0, ~0ull, 0, std::vector<int>{model.DofCount()}), InvalidArgument);
  CHECK_THROWS_AS(DofSensitivity(q, pose, 0.0, ~0ull, 0, std::vector<int>{0}, SensitivityOptions{0.0, 1.0}),
                  InvalidArgument);
  CHECK_THROWS_AS(DofSensitivity(q, pose, 0.0, ~0ull, 0, std::vector<int>{0}, SensitivityOptions{0.01, -1.0}),
                  InvalidArgument);
}

}  // namespace
}  // namespace ellitrack::track
