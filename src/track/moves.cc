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

}  // namespace

IsolatedMoves::IsolatedMoves(const body::BodyModel& model)
    : model_(model), children_(body::ChildrenOf(model)), limits_(body::DofLimits(model)) {}

bool IsolatedMoves::Applicable(int dof, const std::vector<bool>& allowed) const {
  const int s = SegmentOfDof(dof);
  if (s < 0 || s >= model_.SegmentCount() || children_[static_cast<std::size_t>(s)].empty()) return false;
  for (int c : children_[static_cast<std::size_t>(s)])
    for (int a = 0; a < body::kAnglesPerJoint; ++a) {
      const std::size_t d = static_cast<std::size_t>(body::JointDofIndex(c) + a);
      if (d >= allowed.size() || !allowed[d]) return false;
    }
  return true;
}

std::optional<body::Pose> IsolatedMoves::Move(const body::Pose& pose, int dof, double delta) const {
  const int s = SegmentOfDof(dof);
  if (s < 0 || s >= model_.SegmentCount() || children_[static_cast<std::size_t>(s)].empty()) return std::nullopt;
  const std::size_t d = static_cast<std::size_t>(dof);
  body::Pose out = pose;
  out.dof[d] += delta;
  if (!limits_[d].Contains(out.dof[d])) return std::nullopt;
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
  return out;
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
