#include "body/rotation.h"

#include <random>

#include <catch2/catch.hpp>

using namespace ellitrack::body;

namespace {

double MaxAbsDiff(const glm::dmat3& a, const glm::dmat3& b) {
  double m = 0.0;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) m = std::max(m, std::abs(a[c][r] - b[c][r]));
  }
  return m;
}

// Flexion about -y, abduction about +x, rotation about -z, in that order
// (the template's left shoulder and hip): abduction is the middle angle.
Joint ShoulderLikeJoint() {
  Joint j;
  j.axis = {SignedAxis{1, -1}, SignedAxis{0, 1}, SignedAxis{2, -1}};
  j.order = {0, 1, 2};
  return j;
}

}  // namespace

TEST_CASE("AxisRotation is right-handed", "[body][rotation]") {
  const glm::dvec3 y = AxisRotation({0, 0, 1}, Radians(90)) * glm::dvec3(1, 0, 0);
  CHECK(y.x == Approx(0.0).margin(1e-12));
  CHECK(y.y == Approx(1.0));
  // Root: a positive somersault tips the head (+z) towards +x.
  const glm::dvec3 head = RootRotation(Radians(30), 0, 0) * glm::dvec3(0, 0, 1);
  CHECK(head.x == Approx(0.5));
  CHECK(head.z == Approx(std::sqrt(3.0) / 2.0));
}

TEST_CASE("RootRotation is Ry(somersault) Rx(tilt) Rz(twist)", "[body][rotation]") {
  const double s = 0.3, t = -0.4, w = 1.1;
  const glm::dmat3 expected = AxisRotation({0, 1, 0}, s) * AxisRotation({1, 0, 0}, t) * AxisRotation({0, 0, 1}, w);
  CHECK(MaxAbsDiff(RootRotation(s, t, w), expected) < 1e-15);
}

TEST_CASE("DecomposeJointRotation inverts JointRotation for every axis set", "[body][rotation]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  std::uniform_real_distribution<double> middle(-1.5, 1.5);
  const std::array<std::array<int, 3>, 6> perms = {{{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}}};
  for (const auto& perm : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      for (const auto& order : perms) {
        Joint j;
        for (int a = 0; a < 3; ++a) j.axis[a] = SignedAxis{perm[a], (signs >> a) & 1 ? -1 : 1};
        j.order = order;
        for (int trial = 0; trial < 4; ++trial) {
          std::array<double, 3> q{angle(rng), angle(rng), angle(rng)};
          q[order[1]] = trial == 3 ? 0.5 * std::numbers::pi : middle(rng);  // trial 3: gimbal lock
          const glm::dmat3 r = JointRotation(j, q);
          const std::array<double, 3> back = DecomposeJointRotation(j, r);
          INFO("perm " << perm[0] << perm[1] << perm[2] << " signs " << signs << " trial " << trial);
          CHECK(MaxAbsDiff(JointRotation(j, back), r) < 1e-9);
          if (trial < 3) {
            for (int a = 0; a < 3; ++a) CHECK(back[a] == Approx(q[a]).margin(1e-9));
          }
        }
      }
    }
  }
}

TEST_CASE("BestFitRotation recovers a rotation from noisy-free pairs", "[body][rotation]") {
  const glm::dmat3 r = RootRotation(0.7, -0.2, 2.5);
  const std::vector<glm::dvec3> a = {{0.1, 0, 0}, {0, 0.2, 0}, {0, 0, 0.3}, {0.1, -0.1, 0.05}};
  std::vector<glm::dvec3> b;
  for (const auto& p : a) b.push_back(r * p);
  CHECK(MaxAbsDiff(*BestFitRotation(a, b, {1, 1, 1, 1}), r) < 1e-12);
  // Two non-collinear directions determine a rotation; one does not.
  CHECK(MaxAbsDiff(*BestFitRotation({a[0], a[1]}, {b[0], b[1]}, {1, 1}), r) < 1e-12);
  CHECK_FALSE(BestFitRotation({a[0]}, {b[0]}, {1}).has_value());
  CHECK_FALSE(BestFitRotation({a[0], 2.0 * a[0]}, {b[0], 2.0 * b[0]}, {1, 1}).has_value());
}

TEST_CASE("RotationDistance is the angle of the relative rotation", "[body][rotation]") {
  const glm::dmat3 a = RootRotation(0.4, 0.1, -0.3);
  CHECK(RotationDistance(a, a) == Approx(0.0).margin(1e-12));
  for (double t : {1e-6, 0.3, 2.0, 3.14}) {
    const glm::dmat3 b = a * AxisRotation(glm::normalize(glm::dvec3(1, -2, 0.5)), t);
    CHECK(RotationDistance(a, b) == Approx(t).epsilon(1e-9));
    CHECK(RotationDistance(b, a) == Approx(t).epsilon(1e-9));
  }
}

TEST_CASE("NearestJointAngles picks the branch nearest the reference, inside the limits", "[body][rotation]") {
  const Joint j = ShoulderLikeJoint();
  const std::array<Limits, 3> wide = {Limits{-360, 360}, Limits{-360, 360}, Limits{-360, 360}};
  const std::array<double, 3> q = {Radians(20), Radians(130), Radians(10)};
  const glm::dmat3 r = JointRotation(j, q);
  // The other branch: (f + 180, 180 - a, r + 180), the same rotation.
  const std::array<double, 3> other = {Radians(200), Radians(50), Radians(190)};
  REQUIRE(MaxAbsDiff(JointRotation(j, other), r) < 1e-12);

  const std::array<double, 3> near_q = NearestJointAngles(j, r, {Radians(15), Radians(120), Radians(0)}, wide);
  for (int a = 0; a < 3; ++a) CHECK(near_q[a] == Approx(q[a]).margin(1e-9));
  const std::array<double, 3> near_other = NearestJointAngles(j, r, {Radians(190), Radians(60), Radians(170)}, wide);
  for (int a = 0; a < 3; ++a) CHECK(near_other[a] == Approx(other[a]).margin(1e-9));
  // Whole turns follow the reference: never wrapped away from it.
  const std::array<Limits, 3> wider = {Limits{-720, 720}, Limits{-720, 720}, Limits{-720, 720}};
  const std::array<double, 3> turned = NearestJointAngles(j, r, {Radians(380), Radians(120), Radians(-350)}, wider);
  CHECK(turned[0] == Approx(Radians(380)).margin(1e-9));
  CHECK(turned[2] == Approx(Radians(-350)).margin(1e-9));

  // The branch nearer the reference lies outside the limits (rotation 190
  // > 90): the one inside is returned, however far from the reference.
  const std::array<Limits, 3> shoulder = {Limits{-60, 180}, Limits{-30, 180}, Limits{-90, 90}};
  const std::array<double, 3> inside = NearestJointAngles(j, r, {Radians(190), Radians(60), Radians(170)}, shoulder);
  for (int a = 0; a < 3; ++a) CHECK(inside[a] == Approx(q[a]).margin(1e-9));
  CHECK(MaxAbsDiff(JointRotation(j, inside), r) < 1e-9);

  // Neither branch inside: the triple inside the limits whose rotation is
  // nearest r, nearer than the clamped branch and a local best (no single
  // angle's change inside the limits brings it nearer).
  const std::array<Limits, 3> tight = {Limits{-10, 10}, Limits{-10, 120}, Limits{-5, 5}};
  const std::array<double, 3> fit = NearestJointAngles(j, r, {0, 0, 0}, tight);
  const double fit_error = RotationDistance(JointRotation(j, fit), r);
  const std::array<double, 3> clamped = {Radians(10), Radians(120), Radians(5)};
  CHECK(fit_error <= RotationDistance(JointRotation(j, clamped), r) + 1e-12);
  for (int a = 0; a < 3; ++a) {
    CHECK(fit[a] >= Radians(tight[a].min) - 1e-12);
    CHECK(fit[a] <= Radians(tight[a].max) + 1e-12);
    for (double d : {-0.01, 0.01}) {
      std::array<double, 3> t = fit;
      t[a] = std::clamp(t[a] + Radians(d), Radians(tight[a].min), Radians(tight[a].max));
      CHECK(RotationDistance(JointRotation(j, t), r) >= fit_error - 1e-12);
    }
  }
  // Near the lock (abduction 88 degrees) flexion and rotation turn the arm
  // about nearly the same axis: with flexion cut off at a limit, rotation
  // takes up the rest, far nearer r than clamping alone.
  const glm::dmat3 locked = JointRotation(j, {Radians(-75), Radians(88), Radians(-20)});
  const std::array<double, 3> taken_up = NearestJointAngles(j, locked, {0, Radians(88), 0}, shoulder);
  CHECK(Degrees(taken_up[0]) == Approx(-60.0));
  CHECK(Degrees(RotationDistance(JointRotation(j, taken_up), locked)) < 1.0);
  CHECK(Degrees(RotationDistance(JointRotation(j, {Radians(-60), Radians(88), Radians(-20)}), locked)) > 10.0);
}

TEST_CASE("NearestJointAngles at an exact gimbal lock keeps the reference's own triple", "[body][rotation]") {
  // A hip-like joint at its 90-degree abduction limit: flexion and rotation
  // then turn about the same axis, and (20, 90, 30) is one of a family.
  const Joint j = ShoulderLikeJoint();
  const std::array<Limits, 3> hip = {Limits{-30, 140}, Limits{-30, 90}, Limits{-45, 45}};
  const std::array<double, 3> q = {Radians(20), Radians(90), Radians(30)};
  const std::array<double, 3> back = NearestJointAngles(j, JointRotation(j, q), q, hip);
  for (int a = 0; a < 3; ++a) CHECK(Degrees(back[a]) == Approx(Degrees(q[a])).margin(1e-6));
}

TEST_CASE("NearestJointAngles tries the next whole turn when the nearest lies outside the limits", "[body][rotation]") {
  // Shoulder limits span more than 180 degrees: the turn nearest the
  // reference can fall outside while the one after lies inside.
  const Joint j = ShoulderLikeJoint();
  const std::array<Limits, 3> shoulder = {Limits{-60, 180}, Limits{-30, 180}, Limits{-90, 90}};
  const std::array<double, 3> t = {Radians(-59.2), Radians(97.4), Radians(-43.7)};
  const glm::dmat3 r = JointRotation(j, t);
  const std::array<double, 3> got = NearestJointAngles(j, r, {Radians(165.4), Radians(26.7), Radians(-14.6)}, shoulder);
  CHECK(RotationDistance(JointRotation(j, got), r) < 1e-9);
  for (int a = 0; a < 3; ++a) {
    CHECK(Degrees(got[a]) >= shoulder[a].min - 1e-9);
    CHECK(Degrees(got[a]) <= shoulder[a].max + 1e-9);
  }
}
