#include "body/kinematics.h"

#include <random>

#include <catch2/catch.hpp>

#include "body/model_io.h"
#include "body/rotation.h"
#include "core/error.h"
#include "test_util.h"

using namespace ellitrack::body;

namespace {

struct Fixture {
  BodyModel model = LoadModel(test::TemplatePath());
  std::vector<std::string> names = PointNames(model);
  glm::dvec3 At(const std::vector<glm::dvec3>& p, const std::string& n) const {
    const auto it = std::find(names.begin(), names.end(), n);
    REQUIRE(it != names.end());
    return p[it - names.begin()];
  }
  std::vector<glm::dvec3> Points(std::initializer_list<std::pair<const char*, double>> dofs) const {
    Pose pose = ZeroPose(model);
    for (const auto& [name, v] : dofs) pose.dof[FindDof(model, name)] = v;
    return JointCentres(model, pose);
  }
};

}  // namespace

TEST_CASE("Zero pose: frames aligned with the world, offsets accumulate", "[body][kinematics]") {
  Fixture f;
  const Pose zero = ZeroPose(f.model);
  const std::vector<ellitrack::Rigid3> t = SegmentTransforms(f.model, zero);
  for (const auto& w : t) {
    for (int c = 0; c < 3; ++c) CHECK(glm::length(w.rotation[c] - glm::dmat3(1.0)[c]) < 1e-15);
  }
  const std::vector<glm::dvec3> p = JointCentres(f.model, zero);
  const auto& seg = f.model.segments;
  const int thigh = f.model.FindSegment("l_thigh"), shank = f.model.FindSegment("l_shank");
  CHECK(glm::length(f.At(p, "l_knee") - (seg[thigh].joint.offset + seg[shank].joint.offset)) < 1e-15);
  CHECK(glm::length(f.At(p, "root")) == 0.0);
  const std::vector<ellitrack::Ellipsoid> e = PoseEllipsoids(f.model, zero);
  REQUIRE(e.size() == 33);
  const std::vector<int> offsets = SolidOffsets(f.model);
  for (int s = 0; s < f.model.SegmentCount(); ++s) {
    for (int i = offsets[s]; i < offsets[s + 1]; ++i) CHECK(e[i].segment == static_cast<std::uint32_t>(s));
  }
  // The solid centre maps to the unit sphere's centre; a point one semi-axis
  // along the solid's first axis maps onto its surface.
  const Solid& solid = seg[thigh].solids[0];
  const glm::dvec3 c = t[thigh] * solid.centre;
  const auto& el = e[offsets[thigh]];
  CHECK(glm::length(el.linear * c + el.offset) < 1e-12);
  const glm::dvec3 surface = c + t[thigh].rotation * solid.segment_from_solid[0] * solid.semi_axes.x;
  CHECK(glm::length(el.linear * surface + el.offset) == Approx(1.0));
}

TEST_CASE("Positive angles move segments as documented", "[body][kinematics]") {
  Fixture f;
  const std::vector<glm::dvec3> zero = f.Points({});
  auto dir = [&](const std::vector<glm::dvec3>& p, const char* from, const char* to) {
    return glm::normalize(f.At(p, to) - f.At(p, from));
  };
  // Root: somersault forwards tips the head to +x; twist turns the left hip to -x.
  CHECK(dir(f.Points({{"root_somersault", 90}}), "root", "neck").x == Approx(1.0));
  CHECK(f.At(f.Points({{"root_twist", 90}}), "l_hip").x < -0.05);
  CHECK(dir(f.Points({{"root_tilt", 90}}), "root", "neck").y == Approx(-1.0));
  // Spine flexion bends forwards; positive lateral bending (abduction) to the left.
  CHECK(f.At(f.Points({{"lumbar_flexion", 30}}), "neck").x > 0.1);
  CHECK(f.At(f.Points({{"thoracic_abduction", 20}}), "neck").y > 0.05);
  // Limbs: flexion forwards, abduction away from the midline on both sides.
  CHECK(dir(f.Points({{"l_shoulder_abduction", 90}}), "l_shoulder", "l_elbow").y == Approx(1.0));
  CHECK(dir(f.Points({{"r_shoulder_abduction", 90}}), "r_shoulder", "r_elbow").y == Approx(-1.0));
  CHECK(dir(f.Points({{"l_shoulder_flexion", 90}}), "l_shoulder", "l_elbow").x == Approx(1.0));
  CHECK(dir(f.Points({{"r_hip_flexion", 90}}), "r_hip", "r_knee").x == Approx(1.0));
  CHECK(dir(f.Points({{"r_hip_abduction", 30}}), "r_hip", "r_knee").y == Approx(-0.5));
  CHECK(dir(f.Points({{"l_elbow_flexion", 90}}), "l_elbow", "l_wrist").x == Approx(1.0));
  CHECK(dir(f.Points({{"l_knee_flexion", 90}}), "l_knee", "l_ankle").x == Approx(-1.0));
  // Ankle flexion is dorsiflexion: the toes rise.
  CHECK(f.At(f.Points({{"l_ankle_flexion", 30}}), "l_foot_tip").z > f.At(zero, "l_foot_tip").z + 0.05);
  // Internal rotation turns a flexed forearm towards the midline on both sides.
  CHECK(f.At(f.Points({{"l_elbow_flexion", 90}, {"l_shoulder_rotation", 45}}), "l_wrist").y <
        f.At(f.Points({{"l_elbow_flexion", 90}}), "l_wrist").y - 0.05);
  CHECK(f.At(f.Points({{"r_elbow_flexion", 90}, {"r_shoulder_rotation", 45}}), "r_wrist").y >
        f.At(f.Points({{"r_elbow_flexion", 90}}), "r_wrist").y + 0.05);
  // Sternoclavicular: flexion = protraction (forwards), abduction = elevation.
  CHECK(f.At(f.Points({{"l_sternoclavicular_flexion", 20}}), "l_shoulder").x > 0.02);
  CHECK(f.At(f.Points({{"r_sternoclavicular_abduction", 20}}), "r_shoulder").z > f.At(zero, "r_shoulder").z + 0.02);
}

TEST_CASE("DoF axes give the Jacobian of every point", "[body][kinematics]") {
  Fixture f;
  std::mt19937 rng(3);
  const Pose pose = test::RandomPose(f.model, rng);
  const KinematicState st = ComputeKinematics(f.model, pose);
  const std::vector<PointDef> defs = PointDefs(f.model);
  const std::vector<glm::dvec3> p0 = JointCentres(f.model, st);
  for (int d = 0; d < f.model.DofCount(); ++d) {
    Pose moved = pose;
    const double h = 1e-6;
    moved.dof[d] += d < 3 ? h : Degrees(h);
    const std::vector<glm::dvec3> p1 = JointCentres(f.model, moved);
    for (std::size_t k = 0; k < p0.size(); ++k) {
      const glm::dvec3 numeric = (p1[k] - p0[k]) / h;
      const glm::dvec3 analytic = d < 3 ? st.dof_axis[d] : glm::cross(st.dof_axis[d], p0[k] - st.dof_centre[d]);
      // Points not below the DoF's joint do not move.
      const bool moves = glm::length(numeric) > 1e-9;
      if (moves) CHECK(glm::length(numeric - analytic) < 1e-5);
    }
  }
}

TEST_CASE("Kinematics rejects bad poses", "[body][kinematics]") {
  Fixture f;
  CHECK_THROWS_AS(PoseEllipsoids(f.model, Pose{{1.0, 2.0}}), ellitrack::InvalidArgument);
  Pose nan = ZeroPose(f.model);
  nan.dof[7] = std::nan("");
  CHECK_THROWS_AS(JointCentres(f.model, nan), ellitrack::InvalidArgument);
}

TEST_CASE("VerticalExtent of a sphere and a tilted ellipsoid", "[body][kinematics]") {
  const auto sphere = ellitrack::MakeEllipsoid({0, 0, 1}, glm::dmat3(1.0), {0.5, 0.5, 0.5}, {}, 0);
  const auto ext = VerticalExtent({sphere});
  CHECK(ext[0] == Approx(0.5));
  CHECK(ext[1] == Approx(1.5));
  // Semi-axes (1, 1, 2) turned 90 deg about x: z extent is the y semi-axis.
  const auto lying = ellitrack::MakeEllipsoid({0, 0, 0}, RootRotation(0, Radians(90), 0), {1, 1, 2}, {}, 0);
  CHECK(VerticalExtent({lying})[1] == Approx(1.0));
}

TEST_CASE("Segment order in the file does not change the kinematics", "[body][kinematics]") {
  // Reverse segments 1..N-1, so children come before their parents.
  const Fixture f;
  const int n = f.model.SegmentCount();
  BodyModel reversed = f.model;
  auto moved = [n](int s) { return s == 0 ? 0 : n - s; };
  for (int s = 1; s < n; ++s) {
    reversed.segments[static_cast<std::size_t>(moved(s))] = f.model.segments[static_cast<std::size_t>(s)];
    reversed.segments[static_cast<std::size_t>(moved(s))].parent = moved(f.model.segments[static_cast<std::size_t>(s)].parent);
  }
  REQUIRE(reversed.segments[1].parent > 1);  // a child before its parent
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-40.0, 40.0);
  Pose pose = ZeroPose(f.model);
  for (std::size_t d = 3; d < pose.dof.size(); ++d) pose.dof[d] = angle(rng);
  pose.dof[0] = 0.3;
  Pose pose_r = pose;
  for (int s = 1; s < n; ++s)
    for (int a = 0; a < kAnglesPerJoint; ++a)
      pose_r.dof[static_cast<std::size_t>(JointDofIndex(moved(s)) + a)] = pose.dof[static_cast<std::size_t>(JointDofIndex(s) + a)];
  const std::vector<ellitrack::Rigid3> a = SegmentTransforms(f.model, pose);
  const std::vector<ellitrack::Rigid3> b = SegmentTransforms(reversed, pose_r);
  for (int s = 0; s < n; ++s) {
    INFO("segment " << f.model.segments[static_cast<std::size_t>(s)].name);
    const ellitrack::Rigid3& x = a[static_cast<std::size_t>(s)];
    const ellitrack::Rigid3& y = b[static_cast<std::size_t>(moved(s))];
    CHECK(x.translation == y.translation);
    CHECK(x.rotation == y.rotation);
  }
}

TEST_CASE("PoseEllipsoidsNear gives exactly PoseEllipsoids", "[body][kinematics]") {
  const Fixture f;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-30.0, 30.0);
  Pose reference = ZeroPose(f.model);
  for (std::size_t d = 3; d < reference.dof.size(); ++d) reference.dof[d] = angle(rng);
  const KinematicState state = ComputeKinematics(f.model, reference);
  const std::vector<ellitrack::Ellipsoid> ref_ellipsoids = PoseEllipsoids(f.model, state);
  std::uniform_int_distribution<std::size_t> pick(0, reference.dof.size() - 1);
  for (int trial = 0; trial < 40; ++trial) {
    Pose p = reference;
    for (int k = 0; k < 1 + trial % 3; ++k) p.dof[pick(rng)] += angle(rng) / 10.0;  // a few DoF, the root's too
    const std::vector<ellitrack::Ellipsoid> near = PoseEllipsoidsNear(f.model, p, reference, state.world_from_segment, ref_ellipsoids);
    const std::vector<ellitrack::Ellipsoid> full = PoseEllipsoids(f.model, p);
    REQUIRE(near.size() == full.size());
    for (std::size_t i = 0; i < full.size(); ++i) REQUIRE(near[i] == full[i]);
  }
  CHECK(PoseEllipsoidsNear(f.model, reference, reference, state.world_from_segment, ref_ellipsoids) == ref_ellipsoids);
  CHECK_THROWS_AS(PoseEllipsoidsNear(f.model, reference, reference, {}, ref_ellipsoids), ellitrack::InvalidArgument);
}
