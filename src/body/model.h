// The articulated body model: segments in a tree, a 3-angle joint per
// non-root segment, ellipsoid solids rigidly attached to each segment.
//
// Frames and units (see docs/body.md for the full convention):
//   - World frame: metres, z up. The body in the zero pose stands upright
//     facing +x, its left side towards +y (x anterior, y left, z up).
//   - Segment frame: origin at the segment's proximal joint centre (for the
//     root, the pelvis, the midpoint of the hip joint centres); axes parallel
//     to the world axes in the zero pose.
//   - Angles: degrees in files, Pose and the public API; radians internally.
//
// DoF layout (57 for the standard model, see standard_model.h):
//   index 0..5:   root_x, root_y, root_z (m), root_somersault, root_tilt,
//                 root_twist (deg)
//   index 6+3k+a: joint of segment k+1 (segments in file order), angle a in
//                 {0: flexion, 1: abduction, 2: rotation}, named
//                 "<joint>_flexion", "<joint>_abduction", "<joint>_rotation".
//
// Root orientation (Yeadon 1990): world_from_pelvis rotation is
//   R = Ry(somersault) * Rx(tilt) * Rz(twist)
// i.e. somersault about the world lateral axis, then tilt about the once
// rotated anterior axis, then twist about the body's longitudinal axis.
//
// Joint rotation: parent_from_child = T(offset) * R(axis[order[0]], q[order[0]])
//   * R(axis[order[1]], q[order[1]]) * R(axis[order[2]], q[order[2]])
// with q = (flexion, abduction, rotation) and R(a, q) the right-handed
// rotation by q about the unit axis a of the parent-aligned joint frame.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace ellitrack::body {

inline constexpr int kRootDofCount = 6;
inline constexpr int kAnglesPerJoint = 3;
inline constexpr std::array<const char*, 3> kAngleNames = {"flexion", "abduction", "rotation"};
inline constexpr std::array<const char*, 6> kRootDofNames = {
    "root_x", "root_y", "root_z", "root_somersault", "root_tilt", "root_twist"};

// Closed interval [min, max]; metres for root_x/y/z, degrees otherwise.
struct Limits {
  double min = 0.0;
  double max = 0.0;
  double Clamp(double v) const { return v < min ? min : (v > max ? max : v); }
  bool Contains(double v) const { return v >= min && v <= max; }
};

// The root's limits unless a model file narrows them: the pelvis anywhere
// within 10 km of the world origin along each axis (a calibration's origin
// need not be near the subject), somersault and twist up to ten turns either
// way (angles are never wrapped: a double somersault is tracked on to 720
// deg and beyond, compare takes errors modulo 360), tilt +-90 (the sequence's
// middle angle).
inline constexpr std::array<Limits, kRootDofCount> kDefaultRootLimits = {
    Limits{-1e4, 1e4}, Limits{-1e4, 1e4}, Limits{-1e4, 1e4}, Limits{-3600, 3600}, Limits{-90, 90}, Limits{-3600, 3600}};

// A signed coordinate axis of a joint frame: +x, -x, +y, -y, +z or -z.
struct SignedAxis {
  int index = 0;  // 0 = x, 1 = y, 2 = z
  int sign = 1;   // +1 or -1
  glm::dvec3 Vector() const {
    glm::dvec3 v(0.0);
    v[index] = sign;
    return v;
  }
};

struct Joint {
  std::string name;            // e.g. "l_hip"; DoF names derive from it
  glm::dvec3 offset{0.0};      // joint centre in the parent segment frame (m)
  // axis[a]: axis of angle a (flexion, abduction, rotation); the three must be
  // distinct coordinate axes.
  std::array<SignedAxis, 3> axis{};
  // order[k]: the angle applied k-th (0 flexion, 1 abduction, 2 rotation).
  std::array<int, 3> order{0, 1, 2};
  std::array<Limits, 3> limits{};  // degrees, per angle (flexion, abduction, rotation)
};

// An ellipsoid rigidly attached to a segment.
struct Solid {
  std::string name;
  glm::dvec3 centre{0.0};            // in the segment frame (m)
  glm::dmat3 segment_from_solid{1.0};  // columns: the solid's principal axes, orthonormal
  glm::dvec3 semi_axes{0.1};         // along the solid's x, y, z (m, > 0)
  glm::vec3 colour{0.5f};            // albedo, linear RGB in [0, 1]
  double density = 1000.0;           // kg/m^3
};

struct Segment {
  std::string name;
  int parent = -1;   // index into BodyModel::segments; -1 for the root only
  Joint joint;       // unused for the root
  std::vector<Solid> solids;
  // Distal end point (e.g. top of head, fingertips, toes) in the segment frame
  // (m); exported as the point "<segment>_tip".
  std::optional<glm::dvec3> tip;
};

struct BodyModel {
  std::string name;
  std::vector<Segment> segments;  // segments[0] is the root; id = index
  // m, m, m, deg, deg, deg; a model file's [root.limits] replaces them.
  std::array<Limits, kRootDofCount> root_limits = kDefaultRootLimits;
  // Densities' source etc.; free text carried through the model file.
  std::string notes;

  int SegmentCount() const { return static_cast<int>(segments.size()); }
  int DofCount() const { return kRootDofCount + kAnglesPerJoint * (SegmentCount() - 1); }
  int SolidCount() const;
  // Index of the segment named `name`, or -1.
  int FindSegment(const std::string& name) const;
};

// 57 doubles for the standard model: see the DoF layout above. Metres and degrees.
struct Pose {
  std::vector<double> dof;
};

// Zero pose for `model`: all DoF 0 (standing, arms by the sides, palms
// forward, facing +x, hip joint centres' midpoint at the world origin).
Pose ZeroPose(const BodyModel& model);

std::vector<std::string> DofNames(const BodyModel& model);
std::vector<Limits> DofLimits(const BodyModel& model);
// Index of the DoF named `name`, or -1.
int FindDof(const BodyModel& model, const std::string& name);
// Index of the first DoF of the joint of segment `segment` (>= 1).
inline int JointDofIndex(int segment) { return kRootDofCount + kAnglesPerJoint * (segment - 1); }

// Clamps every DoF into its limits. Throws InvalidArgument on a size mismatch.
Pose ClampToLimits(const BodyModel& model, const Pose& pose);
// Names of the DoF outside their limits (empty when the pose is valid).
std::vector<std::string> LimitViolations(const BodyModel& model, const Pose& pose);

// Named 3-D points the kinematics exports and IK fits, in this order:
//   "root" (pelvis origin), then the joint centre of each non-root segment in
//   segment order (named by the joint), then "<segment>_tip" for each segment
//   with a tip, in segment order.
struct PointDef {
  std::string name;
  int segment = 0;            // the segment the point is fixed to
  glm::dvec3 local{0.0};      // position in that segment's frame (m)
};
std::vector<PointDef> PointDefs(const BodyModel& model);
std::vector<std::string> PointNames(const BodyModel& model);

// Solids in the flattened order FK emits them (segment order, then solid
// order within a segment): index of the first solid of each segment, plus a
// final entry equal to SolidCount().
std::vector<int> SolidOffsets(const BodyModel& model);
// Flattened solid indices of the given segments (for stage-wise rendering).
std::vector<int> SolidsOfSegments(const BodyModel& model, const std::vector<int>& segments);

// Volume (m^3) of one ellipsoid solid; mass (kg) = density * volume.
double SolidVolume(const Solid& solid);
double SegmentVolume(const Segment& segment);
double SegmentMass(const Segment& segment);
double TotalMass(const BodyModel& model);

// Children of each segment, in segment order.
std::vector<std::vector<int>> ChildrenOf(const BodyModel& model);

// Checks structural invariants: a single root at index 0, parents that exist,
// no cycles in the parent links, unique segment, joint and solid names, positive semi-axes, orthonormal solid
// frames, distinct joint axes, limits with min <= max. Throws InputError with
// `file` naming the source ("<memory>" for in-memory models).
void ValidateModel(const BodyModel& model, const std::string& file);

}  // namespace ellitrack::body
