#include "track/moves.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <glm/glm.hpp>

#include "body/kinematics.h"
#include "body/rotation.h"

namespace ellitrack::track {

namespace {

// Segment whose frame DoF `dof` rotates (0 for the root angles), or -1 for
// root_x/y/z.
int SegmentOfDof(int dof) {
  if (dof < 3) return -1;
  if (dof < body::kRootDofCount) return 0;
  return 1 + (dof - body::kRootDofCount) / body::kAnglesPerJoint;
}

// `value` (degrees) plus the multiple of 360 that brings it nearest `near`.
double Unwrap(double value, double near) { return value - 360.0 * std::round((value - near) / 360.0); }

// Joint angles (degrees) of `joint` reproducing `r`, the solution nearest
// `current` (of the two Tait-Bryan solutions, each angle unwrapped).
std::array<double, 3> NearestAngles(const body::Joint& joint, const glm::dmat3& r, const std::array<double, 3>& current) {
  const std::array<double, 3> q = body::DecomposeJointRotation(joint, r);
  // In sequence order the other solution is (a + pi, pi - b, g + pi).
  std::array<double, 3> alt{};
  for (int n = 0; n < 3; ++n) {
    const int angle = joint.order[n];
    const double s = joint.axis[angle].sign;
    const double seq = q[angle] * s;
    const double other = n == 1 ? std::numbers::pi - seq : seq + std::numbers::pi;
    alt[angle] = other * s;
  }
  std::array<double, 3> best{}, second{};
  double dq = 0, da = 0;
  for (int a = 0; a < 3; ++a) {
    best[a] = Unwrap(body::Degrees(q[a]), current[a]);
    second[a] = Unwrap(body::Degrees(alt[a]), current[a]);
    dq += std::abs(best[a] - current[a]);
    da += std::abs(second[a] - current[a]);
  }
  return da < dq ? second : best;
}

// `pose` with DoF `dof` changed by `delta`; nullopt when that leaves its limits.
std::optional<body::Pose> WithDofMoved(const body::Pose& pose, int dof, double delta,
                                       const std::vector<body::Limits>& limits) {
  const std::size_t d = static_cast<std::size_t>(dof);
  body::Pose out = pose;
  out.dof[d] += delta;
  if (!limits[d].Contains(out.dof[d])) return std::nullopt;
  return out;
}

// Whether every joint DoF of `segments` is allowed (per DoF, true = may change).
bool JointsAllowed(const std::vector<int>& segments, const std::vector<bool>& allowed) {
  for (int c : segments)
    for (int a = 0; a < body::kAnglesPerJoint; ++a) {
      const std::size_t d = static_cast<std::size_t>(body::JointDofIndex(c) + a);
      if (d >= allowed.size() || !allowed[d]) return false;
    }
  return true;
}

// The smallest rotation turning direction `from` into direction `to`
// (neither need be unit; identity when either is zero or they are parallel).
glm::dmat3 SwingBetween(const glm::dvec3& from, const glm::dvec3& to) {
  const double lf = glm::length(from), lt = glm::length(to);
  if (!(lf > 0) || !(lt > 0)) return glm::dmat3(1.0);
  const glm::dvec3 a = from / lf, b = to / lt;
  const glm::dvec3 k = glm::cross(a, b);
  const double c = glm::dot(a, b), s2 = glm::dot(k, k);
  if (s2 < 1e-24 || c < -0.999999) return glm::dmat3(1.0);  // parallel (antiparallel: no unique swing; never near)
  // Rodrigues: R = I + [k]x + [k]x^2 (1 - c) / |k|^2 (glm: column-major).
  const glm::dmat3 kx(0.0, k.z, -k.y, -k.z, 0.0, k.x, k.y, -k.x, 0.0);
  return glm::dmat3(1.0) + kx + kx * kx * ((1.0 - c) / s2);
}

}  // namespace

IsolatedMoves::IsolatedMoves(const body::BodyModel& model)
    : model_(model), children_(body::ChildrenOf(model)), limits_(body::DofLimits(model)) {}

bool IsolatedMoves::Applicable(int dof, const std::vector<bool>& allowed) const {
  const int s = SegmentOfDof(dof);
  if (s < 0 || s >= model_.SegmentCount() || children_[static_cast<std::size_t>(s)].empty()) return false;
  return JointsAllowed(children_[static_cast<std::size_t>(s)], allowed);
}

std::optional<body::Pose> IsolatedMoves::Move(const body::Pose& pose, int dof, double delta) const {
  const int s = SegmentOfDof(dof);
  if (s < 0 || s >= model_.SegmentCount() || children_[static_cast<std::size_t>(s)].empty()) return std::nullopt;
  std::optional<body::Pose> moved = WithDofMoved(pose, dof, delta, limits_);
  if (!moved) return std::nullopt;
  body::Pose& out = *moved;
  const std::vector<Rigid3> before = body::SegmentTransforms(model_, pose);
  const std::vector<Rigid3> after = body::SegmentTransforms(model_, out);
  const glm::dmat3 seg_from_world = glm::transpose(after[static_cast<std::size_t>(s)].rotation);
  for (int c : children_[static_cast<std::size_t>(s)]) {
    const body::Joint& joint = model_.segments[static_cast<std::size_t>(c)].joint;
    const std::size_t first = static_cast<std::size_t>(body::JointDofIndex(c));
    const std::array<double, 3> current = {pose.dof[first], pose.dof[first + 1], pose.dof[first + 2]};
    // parent_from_child' = parent_from_world' * world_from_child (unchanged).
    const std::array<double, 3> q =
        NearestAngles(joint, seg_from_world * before[static_cast<std::size_t>(c)].rotation, current);
    for (std::size_t a = 0; a < 3; ++a) {
      if (!limits_[first + a].Contains(q[a])) return std::nullopt;
      out.dof[first + a] = q[a];
    }
  }
  return moved;
}

AimedMoves::AimedMoves(const body::BodyModel& model)
    : model_(model),
      children_(body::ChildrenOf(model)),
      descendants_(static_cast<std::size_t>(model.SegmentCount())),
      limits_(body::DofLimits(model)) {
  // A segment's descendants in topological order: walk the order once per
  // ancestor of each segment.
  for (int c : body::TopologicalOrder(model))
    for (int a = model.segments[static_cast<std::size_t>(c)].parent; a >= 0;
         a = model.segments[static_cast<std::size_t>(a)].parent)
      descendants_[static_cast<std::size_t>(a)].push_back(c);
}

bool AimedMoves::Applicable(int dof, const std::vector<bool>& allowed) const {
  const int s = dof < body::kRootDofCount ? 0 : SegmentOfDof(dof);
  if (dof < 0 || s >= model_.SegmentCount() || descendants_[static_cast<std::size_t>(s)].empty()) return false;
  return JointsAllowed(descendants_[static_cast<std::size_t>(s)], allowed);
}

std::optional<body::Pose> AimedMoves::Move(const body::Pose& pose, int dof, double delta) const {
  const int s = dof < body::kRootDofCount ? 0 : SegmentOfDof(dof);
  if (dof < 0 || s >= model_.SegmentCount() || descendants_[static_cast<std::size_t>(s)].empty()) return std::nullopt;
  std::optional<body::Pose> moved = WithDofMoved(pose, dof, delta, limits_);
  if (!moved) return std::nullopt;
  body::Pose& out = *moved;
  const std::vector<Rigid3> before = body::SegmentTransforms(model_, pose);
  // world_from_segment after the move: the moved segment's from the changed
  // DoF alone, the descendants' as chosen below (parents first).
  std::vector<Rigid3> after = before;
  after[static_cast<std::size_t>(s)] = body::SegmentTransforms(model_, out)[static_cast<std::size_t>(s)];
  for (int c : descendants_[static_cast<std::size_t>(s)]) {
    const body::Segment& seg = model_.segments[static_cast<std::size_t>(c)];
    const Rigid3& parent = after[static_cast<std::size_t>(seg.parent)];
    const Rigid3& old = before[static_cast<std::size_t>(c)];
    Rigid3& now = after[static_cast<std::size_t>(c)];
    now.translation = parent * seg.joint.offset;  // the joint centre follows the parent
    now.rotation = old.rotation;
    const std::vector<int>& kids = children_[static_cast<std::size_t>(c)];
    std::optional<glm::dvec3> distal;  // old world position of the distal point
    if (kids.size() == 1) distal = before[static_cast<std::size_t>(kids[0])].translation;
    else if (kids.empty() && seg.tip) distal = old * *seg.tip;
    if (distal) now.rotation = SwingBetween(*distal - old.translation, *distal - now.translation) * old.rotation;
    // The triple nearest the current one inside the limits (past a limit, the
    // nearest rotation there: the segment then points near its distal point).
    const std::size_t first = static_cast<std::size_t>(body::JointDofIndex(c));
    const std::array<double, 3> current = {body::Radians(pose.dof[first]), body::Radians(pose.dof[first + 1]),
                                           body::Radians(pose.dof[first + 2])};
    const std::array<double, 3> q = body::NearestJointAngles(
        seg.joint, glm::transpose(parent.rotation) * now.rotation, current, seg.joint.limits);
    for (std::size_t a = 0; a < 3; ++a) out.dof[first + a] = limits_[first + a].Clamp(body::Degrees(q[a]));
    now.rotation = parent.rotation * body::JointRotation(seg.joint, q);
  }
  return moved;
}

std::vector<body::Pose> JointGrid(const body::BodyModel& model, const body::Pose& pose, int segment, double step_deg,
                                  double half_range_deg) {
  std::vector<body::Pose> out;
  if (segment <= 0 || segment >= model.SegmentCount() || !(step_deg > 0) || !(half_range_deg >= 0)) return out;
  const std::size_t first = static_cast<std::size_t>(body::JointDofIndex(segment));
  const std::vector<body::Limits> limits = body::DofLimits(model);
  // Grid values of one angle: current + k step, |k step| <= half range,
  // within the limits.
  auto values = [&](std::size_t d) {
    std::vector<double> v;
    const int k_max = static_cast<int>(std::floor(half_range_deg / step_deg + 1e-9));
    for (int k = -k_max; k <= k_max; ++k) {
      const double x = pose.dof[d] + k * step_deg;
      if (limits[d].Contains(x)) v.push_back(x);
    }
    return v;
  };
  for (double x : values(first))
    for (double y : values(first + 1)) {
      body::Pose p = pose;
      p.dof[first] = x;
      p.dof[first + 1] = y;
      out.push_back(std::move(p));
    }
  return out;
}

std::vector<body::Pose> RotationScan(const body::BodyModel& model, const body::Pose& pose, int segment,
                                     double step_deg) {
  std::vector<body::Pose> out;
  if (segment <= 0 || segment >= model.SegmentCount() || !(step_deg > 0)) return out;
  const body::Joint& joint = model.segments[static_cast<std::size_t>(segment)].joint;
  const std::size_t first = static_cast<std::size_t>(body::JointDofIndex(segment));
  const std::size_t a0 = first + static_cast<std::size_t>(joint.order[0]);
  const std::size_t a1 = first + static_cast<std::size_t>(joint.order[1]);
  const std::size_t a2 = first + static_cast<std::size_t>(joint.order[2]);
  const std::vector<body::Limits> limits = body::DofLimits(model);
  // The other representation's first angle: +-180, or further whole turns, inside the limits.
  std::optional<double> other_first;
  for (double x : {pose.dof[a0] + 180.0, pose.dof[a0] - 180.0, pose.dof[a0] + 540.0, pose.dof[a0] - 540.0})
    if (!other_first && limits[a0].Contains(x)) other_first = x;
  const double other_middle = 180.0 - pose.dof[a1];
  if (!other_first || !limits[a1].Contains(other_middle)) return out;
  const body::Limits& lr = limits[a2];
  const int k_lo = static_cast<int>(std::ceil((lr.min - pose.dof[a2]) / step_deg - 1e-9));
  const int k_hi = static_cast<int>(std::floor((lr.max - pose.dof[a2]) / step_deg + 1e-9));
  for (int k = k_lo; k <= k_hi; ++k) {
    body::Pose p = pose;
    p.dof[a0] = *other_first;
    p.dof[a1] = other_middle;
    p.dof[a2] = lr.Clamp(pose.dof[a2] + k * step_deg);  // the 1e-9 slack above
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace ellitrack::track
