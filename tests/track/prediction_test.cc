#include "track/prediction.h"

#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "body/rotation.h"
#include "core/error.h"
#include "synthetic_sequence.h"

namespace ellitrack::track {
namespace {

using testing::AdultModel;

body::Pose With(const std::vector<std::pair<const char*, double>>& values) {
  body::Pose p = body::ZeroPose(AdultModel());
  for (const auto& [name, v] : values) testing::Set(AdultModel(), p, name, v);
  return p;
}

double Get(const body::Pose& p, const char* name) {
  return p.dof[static_cast<std::size_t>(body::FindDof(AdultModel(), name))];
}

TEST_CASE("prediction: initial pose, then the last result, then linear extrapolation") {
  const body::BodyModel& model = AdultModel();
  const body::Pose initial = With({{"root_z", 0.9}, {"l_hip_flexion", 10.0}});
  const body::Pose a = With({{"root_x", 0.10}, {"root_z", 0.90}, {"l_hip_flexion", 20.0}, {"root_twist", 5.0}});
  const body::Pose b = With({{"root_x", 0.15}, {"root_z", 0.88}, {"l_hip_flexion", 26.0}, {"root_twist", -3.0}});

  CHECK(PredictPose(model, {}, initial).dof == initial.dof);
  const std::vector<body::Pose> one = {a};
  CHECK(PredictPose(model, one, initial).dof == a.dof);
  const std::vector<body::Pose> three = {initial, a, b};  // only the last two count
  const body::Pose p = PredictPose(model, three, initial);
  CHECK(Get(p, "root_x") == Approx(0.20));
  CHECK(Get(p, "root_z") == Approx(0.86));
  CHECK(Get(p, "l_hip_flexion") == Approx(32.0));
  CHECK(Get(p, "root_twist") == Approx(-11.0));
}

TEST_CASE("prediction is clamped at the limits, never wrapped") {
  const body::BodyModel& model = AdultModel();
  // l_elbow_flexion limits [0, 150]; root_somersault [-3600, 3600] (ten turns).
  const std::vector<body::Pose> h = {With({{"l_elbow_flexion", 140.0}, {"root_somersault", 3540.0}}),
                                     With({{"l_elbow_flexion", 148.0}, {"root_somersault", 3590.0}})};
  const body::Pose p = PredictPose(model, h, body::ZeroPose(model));
  CHECK(Get(p, "l_elbow_flexion") == 150.0);
  CHECK(Get(p, "root_somersault") == 3600.0);
  CHECK(body::LimitViolations(model, p).empty());
  PredictionOptions rotations;
  rotations.space = PredictionSpace::kRotations;
  const body::Pose r = PredictPose(model, h, body::ZeroPose(model), rotations);
  CHECK(Get(r, "l_elbow_flexion") == Approx(150.0));
  CHECK(Get(r, "root_somersault") == 3600.0);
  CHECK(body::LimitViolations(model, r).empty());
  // A double somersault goes on past one turn, unwrapped.
  const std::vector<body::Pose> second_turn = {With({{"root_somersault", 330.0}}), With({{"root_somersault", 370.0}})};
  CHECK(Get(PredictPose(model, second_turn, body::ZeroPose(model)), "root_somersault") == Approx(410.0));
  CHECK(Get(PredictPose(model, second_turn, body::ZeroPose(model), rotations), "root_somersault") == Approx(410.0));
  const body::Pose outside = With({{"l_elbow_flexion", -10.0}});
  CHECK(Get(PredictPose(model, {}, outside), "l_elbow_flexion") == 0.0);
}

TEST_CASE("prediction: held DoF start at the last result, the others extrapolated") {
  const body::BodyModel& model = AdultModel();
  const std::vector<body::Pose> h = {With({{"l_hip_flexion", 10.0}, {"l_hip_rotation", 10.0}, {"r_knee_rotation", -5.0}}),
                                     With({{"l_hip_flexion", 20.0}, {"l_hip_rotation", 25.0}, {"r_knee_rotation", 5.0}})};
  PredictionOptions options;
  options.hold = LimbTurnDofs(model);
  for (PredictionSpace space : {PredictionSpace::kAngles, PredictionSpace::kRotations}) {
    options.space = space;
    const body::Pose p = PredictPose(model, h, body::ZeroPose(model), options);
    if (space == PredictionSpace::kAngles) CHECK(Get(p, "l_hip_flexion") == Approx(30.0));
    CHECK(Get(p, "l_hip_flexion") > 25.0);  // the hip's turn goes on (as a rotation: not exactly 30)
    CHECK(Get(p, "l_hip_rotation") == 25.0);
    CHECK(Get(p, "r_knee_rotation") == 5.0);
  }
  CHECK(Get(PredictPose(model, h, body::ZeroPose(model)), "l_hip_rotation") == Approx(40.0));  // not held
  options.hold = {model.DofCount()};
  CHECK_THROWS_AS(PredictPose(model, h, body::ZeroPose(model), options), InvalidArgument);
}

TEST_CASE("LimbTurnDofs: the shoulder, elbow, hip and knee rotations, left then right") {
  const body::BodyModel& model = AdultModel();
  std::vector<int> want;
  for (const char* side : {"l_", "r_"})
    for (const char* joint : {"shoulder", "elbow", "hip", "knee"})
      want.push_back(body::FindDof(model, std::string(side) + joint + "_rotation"));
  CHECK(LimbTurnDofs(model) == want);
  body::BodyModel armless = model;
  armless.segments.resize(static_cast<std::size_t>(model.FindSegment("l_upper_arm")));
  CHECK(LimbTurnDofs(armless).empty());
}

TEST_CASE("prediction: optional cap on the change from the last result") {
  const body::BodyModel& model = AdultModel();
  const std::vector<body::Pose> h = {With({{"root_x", 0.0}, {"l_hip_flexion", 0.0}}),
                                     With({{"root_x", 0.3}, {"l_hip_flexion", 20.0}})};
  PredictionOptions options;
  options.max_change_m = 0.05;
  options.max_change_deg = 8.0;
  const body::Pose p = PredictPose(model, h, body::ZeroPose(model), options);
  CHECK(Get(p, "root_x") == Approx(0.35));
  CHECK(Get(p, "l_hip_flexion") == Approx(28.0));
  // As rotations the cap bounds each joint's rotation change (one angle moving: the same).
  options.space = PredictionSpace::kRotations;
  const body::Pose r = PredictPose(model, h, body::ZeroPose(model), options);
  CHECK(Get(r, "root_x") == Approx(0.35));
  CHECK(Get(r, "l_hip_flexion") == Approx(28.0));
  CHECK(Get(r, "l_hip_abduction") == Approx(0.0).margin(1e-9));
}

// The left shoulder's rotation in pose p.
glm::dmat3 Shoulder(const body::Pose& p) {
  const int seg = AdultModel().FindSegment("l_upper_arm");
  const std::size_t f = static_cast<std::size_t>(body::JointDofIndex(seg));
  return body::JointRotation(AdultModel().segments[static_cast<std::size_t>(seg)].joint,
                             {body::Radians(p.dof[f]), body::Radians(p.dof[f + 1]), body::Radians(p.dof[f + 2])});
}

// Pose with the left shoulder at rotation r (the triple nearest `near`).
body::Pose WithShoulder(const glm::dmat3& r, const body::Pose& near) {
  const int seg = AdultModel().FindSegment("l_upper_arm");
  const body::Joint& j = AdultModel().segments[static_cast<std::size_t>(seg)].joint;
  const std::size_t f = static_cast<std::size_t>(body::JointDofIndex(seg));
  const std::array<double, 3> q = body::NearestJointAngles(
      j, r, {body::Radians(near.dof[f]), body::Radians(near.dof[f + 1]), body::Radians(near.dof[f + 2])}, j.limits);
  body::Pose p = near;
  for (std::size_t a = 0; a < 3; ++a) p.dof[f + a] = body::Degrees(q[a]);
  return p;
}

TEST_CASE("prediction: rotations turn on at their rate, also through the shoulder's gimbal lock") {
  const body::BodyModel& model = AdultModel();
  // The arm turns at a constant rate about a fixed axis of its own, 45
  // degrees per frame of abduction and 30 of external rotation: frame 1
  // (flexion -59, abduction 77, rotation -86) lies near the sequence's
  // lock at 90 degrees of abduction.
  const body::Pose f0 = With({{"l_shoulder_abduction", 40.0}});
  const glm::dvec3 rate(45.0, 0.0, 30.0);  // degrees per frame about the arm's x and z axes
  const glm::dmat3 step = body::AxisRotation(glm::normalize(rate), body::Radians(glm::length(rate)));
  const glm::dmat3 r0 = Shoulder(f0);
  const body::Pose f1 = WithShoulder(r0 * step, f0);
  const glm::dmat3 truth2 = r0 * step * step;
  INFO("f1 " << Get(f1, "l_shoulder_flexion") << " " << Get(f1, "l_shoulder_abduction") << " "
             << Get(f1, "l_shoulder_rotation"));
  REQUIRE(body::RotationDistance(Shoulder(f1), r0 * step) < 1e-9);
  REQUIRE(body::RotationDistance(Shoulder(WithShoulder(truth2, f1)), truth2) < 1e-9);  // inside the limits
  const std::vector<body::Pose> h = {f0, f1};
  PredictionOptions rotations;
  rotations.space = PredictionSpace::kRotations;
  const body::Pose p = PredictPose(model, h, f0, rotations);
  CHECK(body::RotationDistance(Shoulder(p), truth2) < 1e-9);
  CHECK(body::LimitViolations(model, p).empty());
  // Angle by angle, the same history points the arm elsewhere.
  const double angle_error = body::Degrees(body::RotationDistance(Shoulder(PredictPose(model, h, f0)), truth2));
  INFO("f1 " << Get(f1, "l_shoulder_flexion") << " " << Get(f1, "l_shoulder_abduction") << " "
             << Get(f1, "l_shoulder_rotation") << "; angle-wise error " << angle_error << " deg");
  CHECK(angle_error > 20.0);
}

TEST_CASE("midway pose: rotations halfway along their arc, positions averaged") {
  const body::BodyModel& model = AdultModel();
  const body::Pose a = With({{"root_x", 0.1}, {"l_shoulder_abduction", 30.0}, {"l_shoulder_flexion", 30.0}});
  const body::Pose b = With({{"root_x", 0.3}, {"l_shoulder_abduction", 70.0}, {"l_shoulder_rotation", 40.0}});
  const body::Pose m = MidwayPose(model, a, b, PredictionSpace::kRotations);
  CHECK(Get(m, "root_x") == Approx(0.2));
  const double half = body::RotationDistance(Shoulder(a), Shoulder(b)) / 2;
  CHECK(body::RotationDistance(Shoulder(a), Shoulder(m)) == Approx(half).epsilon(1e-9));
  CHECK(body::RotationDistance(Shoulder(m), Shoulder(b)) == Approx(half).epsilon(1e-9));
  // One angle moving alone: the same as its mean.
  const body::Pose c = With({{"l_hip_flexion", 10.0}, {"root_somersault", 300.0}});
  const body::Pose d = With({{"l_hip_flexion", 50.0}, {"root_somersault", 350.0}});
  const body::Pose cd = MidwayPose(model, c, d, PredictionSpace::kRotations);
  CHECK(Get(cd, "l_hip_flexion") == Approx(30.0));
  CHECK(Get(cd, "root_somersault") == Approx(325.0));
  const body::Pose mean = MidwayPose(model, a, b);
  CHECK(Get(mean, "l_shoulder_flexion") == Approx(15.0));
  CHECK_THROWS_AS(MidwayPose(model, a, body::Pose{{1.0}}), InvalidArgument);
}

TEST_CASE("prediction rejects poses of the wrong size") {
  const body::BodyModel& model = AdultModel();
  const std::vector<body::Pose> bad = {body::Pose{{1.0, 2.0}}};
  CHECK_THROWS_AS(PredictPose(model, bad, body::ZeroPose(model)), InvalidArgument);
  CHECK_THROWS_AS(PredictPose(model, {}, body::Pose{{1.0}}), InvalidArgument);
}

}  // namespace
}  // namespace ellitrack::track
