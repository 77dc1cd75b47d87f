// Forward kinematics: pose -> segment frames, world-frame ellipsoids and the
// named 3-D points (joint centres and tips).
//
// Inputs are a BodyModel (model.h) and a Pose (metres, degrees, DoF layout in
// model.h). Outputs are in the world frame (metres, z up).
#pragma once

#include <array>
#include <vector>

#include <glm/glm.hpp>

#include "body/model.h"
#include "core/ellipsoid.h"
#include "core/rigid3.h"

namespace ellitrack::body {

// Segment indices ordered so that every parent precedes its children.
// Assumes a model that passed ValidateModel.
std::vector<int> TopologicalOrder(const BodyModel& model);

struct KinematicState {
  // world_from_segment[s]: pose of segment s's frame in the world.
  std::vector<Rigid3> world_from_segment;
  // dof_axis[d]: for a rotational DoF d, the world direction of its rotation
  // axis (unit); for root_x/y/z the translation direction. Used for the
  // Jacobian d(point)/d(dof) = axis x (point - dof_centre[d]) (radians).
  std::vector<glm::dvec3> dof_axis;
  // dof_centre[d]: a world point on the rotation axis of DoF d (the joint
  // centre; the pelvis origin for the root angles).
  std::vector<glm::dvec3> dof_centre;
};

// Throws InvalidArgument when the pose size does not match or a DoF is not finite.
KinematicState ComputeKinematics(const BodyModel& model, const Pose& pose);

// world_from_segment for every segment.
std::vector<Rigid3> SegmentTransforms(const BodyModel& model, const Pose& pose);

// The ellipsoids of `pose` for a search that tries many poses close to a
// reference: segments whose own and ancestors' DoF equal the reference's
// take the reference's transform and ellipsoids (the same values the full
// computation gives: the same arithmetic on the same inputs); the others
// are computed. `reference_transforms` / `reference_ellipsoids` are
// SegmentTransforms / PoseEllipsoids of `reference`. Throws like
// ComputeKinematics.
std::vector<Ellipsoid> PoseEllipsoidsNear(const BodyModel& model, const Pose& pose, const Pose& reference,
                                          const std::vector<Rigid3>& reference_transforms,
                                          const std::vector<Ellipsoid>& reference_ellipsoids);

// The engine's ellipsoid list: one per solid, in SolidOffsets() order, with
// Ellipsoid::segment = segment index.
std::vector<Ellipsoid> PoseEllipsoids(const BodyModel& model, const Pose& pose);
std::vector<Ellipsoid> PoseEllipsoids(const BodyModel& model, const KinematicState& state);

// World positions (m) of the named points, in PointDefs() order.
std::vector<glm::dvec3> JointCentres(const BodyModel& model, const Pose& pose);
std::vector<glm::dvec3> JointCentres(const BodyModel& model, const KinematicState& state);

// Lowest and highest world z (m) over all ellipsoid surfaces.
std::array<double, 2> VerticalExtent(const std::vector<Ellipsoid>& ellipsoids);

}  // namespace ellitrack::body
