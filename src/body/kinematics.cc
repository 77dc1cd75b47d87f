#include "body/kinematics.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "body/rotation.h"
#include "core/error.h"

namespace ellitrack::body {

std::vector<int> TopologicalOrder(const BodyModel& model) {
  const std::vector<std::vector<int>> children = ChildrenOf(model);
  std::vector<int> order{0};
  for (std::size_t n = 0; n < order.size(); ++n) {
    for (int c : children[order[n]]) order.push_back(c);
  }
  return order;
}

namespace {

void CheckPose(const BodyModel& model, const Pose& pose) {
  if (static_cast<int>(pose.dof.size()) != model.DofCount()) {
    throw InvalidArgument("pose has " + std::to_string(pose.dof.size()) + " DoF, model '" + model.name +
                          "' has " + std::to_string(model.DofCount()));
  }
  for (std::size_t d = 0; d < pose.dof.size(); ++d) {
    if (!std::isfinite(pose.dof[d])) throw InvalidArgument("pose DoF " + std::to_string(d) + " is not finite");
  }
}

// world_from_parent_axes times the joint's three rotations in its sequence
// order (angles pose.dof[first_dof + a], degrees); axes[a], when given, gets
// each angle's world axis before its rotation is applied.
glm::dmat3 JointRotation(const Joint& joint, const glm::dmat3& world_from_parent_axes, const Pose& pose,
                         int first_dof, glm::dvec3* axes) {
  glm::dmat3 r = world_from_parent_axes;
  for (int k = 0; k < 3; ++k) {
    const int a = joint.order[k];
    const glm::dvec3 axis = joint.axis[a].Vector();
    if (axes) axes[a] = r * axis;
    r = r * AxisRotation(axis, Radians(pose.dof[first_dof + a]));
  }
  return r;
}

// Calls place(s) for every segment but the root, parents before children:
// in index order when every parent has a smaller index (the usual file
// order; no allocation), else in the topological order.
template <typename Place>
void PlaceSegments(const BodyModel& model, Place&& place) {
  bool index_order = true;
  for (int s = 1; s < model.SegmentCount() && index_order; ++s) index_order = model.segments[s].parent < s;
  if (index_order) {
    for (int s = 1; s < model.SegmentCount(); ++s) place(s);
  } else {
    for (int s : TopologicalOrder(model))
      if (s != 0) place(s);
  }
}

}  // namespace

KinematicState ComputeKinematics(const BodyModel& model, const Pose& pose) {
  CheckPose(model, pose);
  KinematicState st;
  st.world_from_segment.resize(model.segments.size());
  st.dof_axis.resize(pose.dof.size());
  st.dof_centre.resize(pose.dof.size());

  // Root: translation, then Ry(somersault) Rx(tilt) Rz(twist).
  const glm::dvec3 root_pos(pose.dof[0], pose.dof[1], pose.dof[2]);
  for (int a = 0; a < 3; ++a) {
    st.dof_axis[a] = glm::dvec3(0.0);
    st.dof_axis[a][a] = 1.0;
    st.dof_centre[a] = root_pos;
  }
  // Each joint (the root's rotation included) walks its angle sequence,
  // recording each axis in the world before applying its rotation.
  auto apply_joint = [&](const Joint& joint, const glm::dmat3& world_from_parent_axes, int first_dof,
                         const glm::dvec3& centre) {
    for (int a = 0; a < 3; ++a) st.dof_centre[first_dof + a] = centre;
    return JointRotation(joint, world_from_parent_axes, pose, first_dof, &st.dof_axis[first_dof]);
  };
  st.world_from_segment[0] = Rigid3{apply_joint(RootRotationJoint(), glm::dmat3(1.0), 3, root_pos), root_pos};

  auto place = [&](int s) {
    const Segment& seg = model.segments[s];
    const Rigid3& parent = st.world_from_segment[seg.parent];
    const glm::dvec3 centre = parent * seg.joint.offset;
    st.world_from_segment[s] = Rigid3{apply_joint(seg.joint, parent.rotation, JointDofIndex(s), centre), centre};
  };
  PlaceSegments(model, place);
  return st;
}

std::vector<Rigid3> SegmentTransforms(const BodyModel& model, const Pose& pose) {
  return ComputeKinematics(model, pose).world_from_segment;
}

std::vector<Ellipsoid> PoseEllipsoids(const BodyModel& model, const KinematicState& state) {
  std::vector<Ellipsoid> out;
  out.reserve(static_cast<std::size_t>(model.SolidCount()));
  for (int s = 0; s < model.SegmentCount(); ++s) {
    const Rigid3& w = state.world_from_segment[s];
    for (const Solid& solid : model.segments[s].solids) {
      out.push_back(MakeEllipsoid(w * solid.centre, w.rotation * solid.segment_from_solid, solid.semi_axes,
                                  solid.colour, static_cast<std::uint32_t>(s)));
    }
  }
  return out;
}

std::vector<Ellipsoid> PoseEllipsoids(const BodyModel& model, const Pose& pose) {
  return PoseEllipsoids(model, ComputeKinematics(model, pose));
}

std::vector<Ellipsoid> PoseEllipsoidsNear(const BodyModel& model, const Pose& pose, const Pose& reference,
                                          const std::vector<Rigid3>& reference_transforms,
                                          const std::vector<Ellipsoid>& reference_ellipsoids) {
  CheckPose(model, pose);
  const int n = model.SegmentCount();
  if (reference.dof.size() != pose.dof.size() || static_cast<int>(reference_transforms.size()) != n ||
      static_cast<int>(reference_ellipsoids.size()) != model.SolidCount())
    throw InvalidArgument("PoseEllipsoidsNear: the reference does not match the model");
  std::vector<Rigid3> world_from_segment(static_cast<std::size_t>(n));
  std::vector<std::uint8_t> changed(static_cast<std::size_t>(n), 0);
  auto differs = [&](int first, int count) {
    for (int d = first; d < first + count; ++d)
      if (pose.dof[static_cast<std::size_t>(d)] != reference.dof[static_cast<std::size_t>(d)]) return true;
    return false;
  };
  // The same arithmetic as ComputeKinematics for the changed segments.
  changed[0] = differs(0, kRootDofCount);
  if (changed[0]) {
    const glm::dvec3 root_pos(pose.dof[0], pose.dof[1], pose.dof[2]);
    world_from_segment[0] = Rigid3{JointRotation(RootRotationJoint(), glm::dmat3(1.0), pose, 3, nullptr), root_pos};
  } else {
    world_from_segment[0] = reference_transforms[0];
  }
  auto place = [&](int s) {
    const Segment& seg = model.segments[static_cast<std::size_t>(s)];
    changed[static_cast<std::size_t>(s)] = changed[static_cast<std::size_t>(seg.parent)] || differs(JointDofIndex(s), kAnglesPerJoint);
    if (!changed[static_cast<std::size_t>(s)]) {
      world_from_segment[static_cast<std::size_t>(s)] = reference_transforms[static_cast<std::size_t>(s)];
      return;
    }
    const Rigid3& parent = world_from_segment[static_cast<std::size_t>(seg.parent)];
    const glm::dvec3 centre = parent * seg.joint.offset;
    world_from_segment[static_cast<std::size_t>(s)] =
        Rigid3{JointRotation(seg.joint, parent.rotation, pose, JointDofIndex(s), nullptr), centre};
  };
  PlaceSegments(model, place);
  std::vector<Ellipsoid> out;
  out.reserve(reference_ellipsoids.size());
  for (int s = 0; s < n; ++s) {
    const Rigid3& w = world_from_segment[static_cast<std::size_t>(s)];
    for (const Solid& solid : model.segments[static_cast<std::size_t>(s)].solids) {
      if (!changed[static_cast<std::size_t>(s)]) {
        out.push_back(reference_ellipsoids[out.size()]);
        continue;
      }
      out.push_back(MakeEllipsoid(w * solid.centre, w.rotation * solid.segment_from_solid, solid.semi_axes,
                                  solid.colour, static_cast<std::uint32_t>(s)));
    }
  }
  return out;
}

std::vector<glm::dvec3> JointCentres(const BodyModel& model, const KinematicState& state) {
  std::vector<glm::dvec3> out;
  for (const PointDef& p : PointDefs(model)) out.push_back(state.world_from_segment[p.segment] * p.local);
  return out;
}

std::vector<glm::dvec3> JointCentres(const BodyModel& model, const Pose& pose) {
  return JointCentres(model, ComputeKinematics(model, pose));
}

std::array<double, 2> VerticalExtent(const std::vector<Ellipsoid>& ellipsoids) {
  // x = world_from_unit(u) = L^-1 (u - offset); over |u| = 1 the z range is
  // centre_z +- |row z of L^-1|.
  std::array<double, 2> ext{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Ellipsoid& e : ellipsoids) {
    const glm::dmat3 inv = glm::inverse(e.linear);
    const double cz = (inv * (-e.offset)).z;
    const double half = glm::length(glm::dvec3(inv[0][2], inv[1][2], inv[2][2]));
    ext[0] = std::min(ext[0], cz - half);
    ext[1] = std::max(ext[1], cz + half);
  }
  return ext;
}

}  // namespace ellitrack::body
