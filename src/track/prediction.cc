#include "track/prediction.h"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "body/rotation.h"
#include "core/error.h"

namespace ellitrack::track {

namespace {

void CheckSize(const body::BodyModel& model, const body::Pose& p, const char* where, const char* what) {
  if (p.dof.size() != static_cast<std::size_t>(model.DofCount()))
    throw InvalidArgument(std::string(where) + ": " + what + " has " + std::to_string(p.dof.size()) +
                          " DoF; the model has " + std::to_string(model.DofCount()));
}

// One joint's 3-angle rotation in the pose.
struct RotationSlot {
  const body::Joint* joint;
  std::size_t first_dof;
  std::array<body::Limits, 3> limits;  // degrees
};

// The joints' rotations. The root's three angles are extrapolated one by
// one, as the paper: Yeadon's somersault, tilt and twist are the angles a
// flight phase is smooth in, and their lock (tilt 90) lies outside sport
// movements.
std::vector<RotationSlot> RotationSlots(const body::BodyModel& model) {
  std::vector<RotationSlot> slots;
  for (int s = 1; s < model.SegmentCount(); ++s) {
    const body::Joint& j = model.segments[static_cast<std::size_t>(s)].joint;
    slots.push_back({&j, static_cast<std::size_t>(body::JointDofIndex(s)), j.limits});
  }
  return slots;
}

std::array<double, 3> RadiansOf(const body::Pose& p, std::size_t first) {
  return {body::Radians(p.dof[first]), body::Radians(p.dof[first + 1]), body::Radians(p.dof[first + 2])};
}

glm::dmat3 RotationOf(const RotationSlot& slot, const body::Pose& p) {
  return body::JointRotation(*slot.joint, RadiansOf(p, slot.first_dof));
}

// Writes rotation r into `out` as the triple nearest `near_deg`'s.
void StoreRotation(const RotationSlot& slot, const glm::dmat3& r, const std::array<double, 3>& near_deg,
                   body::Pose& out) {
  const std::array<double, 3> near = {body::Radians(near_deg[0]), body::Radians(near_deg[1]),
                                      body::Radians(near_deg[2])};
  const std::array<double, 3> q = body::NearestJointAngles(*slot.joint, r, near, slot.limits);
  for (std::size_t a = 0; a < 3; ++a) out.dof[slot.first_dof + a] = body::Degrees(q[a]);
}

glm::dmat3 Slerp(const glm::dmat3& a, const glm::dmat3& b, double t) {
  return glm::mat3_cast(glm::slerp(glm::quat_cast(a), glm::quat_cast(b), t));
}

}  // namespace

body::Pose PredictPose(const body::BodyModel& model, std::span<const body::Pose> history, const body::Pose& initial,
                       const PredictionOptions& options) {
  const std::size_t n = static_cast<std::size_t>(model.DofCount());
  CheckSize(model, initial, "PredictPose", "the initial pose");
  for (const body::Pose& p : history) CheckSize(model, p, "PredictPose", "a previous result");
  if (history.empty()) return body::ClampToLimits(model, initial);
  const body::Pose& last = history.back();
  if (history.size() == 1) return body::ClampToLimits(model, last);
  const body::Pose& before = history[history.size() - 2];
  body::Pose out = last;
  for (std::size_t d = 0; d < n; ++d) {
    double change = last.dof[d] - before.dof[d];
    const double cap = d < 3 ? options.max_change_m : options.max_change_deg;
    if (cap > 0) change = std::clamp(change, -cap, cap);
    out.dof[d] = last.dof[d] + change;
  }
  if (options.space == PredictionSpace::kRotations) {
    const double cap = body::Radians(options.max_change_deg);
    for (const RotationSlot& slot : RotationSlots(model)) {
      const glm::dmat3 r_last = RotationOf(slot, last);
      glm::dmat3 change = glm::transpose(RotationOf(slot, before)) * r_last;  // about the segment's own axes
      const double angle = body::RotationDistance(glm::dmat3(1.0), change);
      if (cap > 0 && angle > cap) change = Slerp(glm::dmat3(1.0), change, cap / angle);
      const std::size_t f = slot.first_dof;
      StoreRotation(slot, r_last * change, {last.dof[f], last.dof[f + 1], last.dof[f + 2]}, out);
    }
  }
  for (int d : options.hold) {
    if (d < 0 || static_cast<std::size_t>(d) >= n) throw InvalidArgument("PredictPose: held DoF index out of range");
    out.dof[static_cast<std::size_t>(d)] = last.dof[static_cast<std::size_t>(d)];
  }
  return body::ClampToLimits(model, out);
}

std::vector<int> LimbTurnDofs(const body::BodyModel& model) {
  std::vector<int> out;
  for (const char* side : {"l_", "r_"})
    for (const char* seg : {"upper_arm", "forearm", "thigh", "shank"}) {
      const int s = model.FindSegment(std::string(side) + seg);
      if (s <= 0) return {};
      out.push_back(body::JointDofIndex(s) + 2);  // the joint's third angle: rotation
    }
  return out;
}

body::Pose MidwayPose(const body::BodyModel& model, const body::Pose& a, const body::Pose& b, PredictionSpace space) {
  CheckSize(model, a, "MidwayPose", "a pose");
  CheckSize(model, b, "MidwayPose", "a pose");
  body::Pose out = a;
  for (std::size_t d = 0; d < a.dof.size(); ++d) out.dof[d] = 0.5 * (a.dof[d] + b.dof[d]);
  if (space == PredictionSpace::kRotations) {
    for (const RotationSlot& slot : RotationSlots(model)) {
      const std::size_t f = slot.first_dof;
      StoreRotation(slot, Slerp(RotationOf(slot, a), RotationOf(slot, b), 0.5),
                    {out.dof[f], out.dof[f + 1], out.dof[f + 2]}, out);
    }
  }
  return body::ClampToLimits(model, out);
}

}  // namespace ellitrack::track
