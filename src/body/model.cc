#include "body/model.h"

#include <cmath>
#include <numbers>
#include <set>

#include "core/error.h"

namespace ellitrack::body {

int BodyModel::SolidCount() const {
  int n = 0;
  for (const Segment& s : segments) n += static_cast<int>(s.solids.size());
  return n;
}

int BodyModel::FindSegment(const std::string& segment_name) const {
  for (int i = 0; i < SegmentCount(); ++i) {
    if (segments[i].name == segment_name) return i;
  }
  return -1;
}

Pose ZeroPose(const BodyModel& model) { return Pose{std::vector<double>(model.DofCount(), 0.0)}; }

std::vector<std::string> DofNames(const BodyModel& model) {
  std::vector<std::string> names(kRootDofNames.begin(), kRootDofNames.end());
  for (int s = 1; s < model.SegmentCount(); ++s) {
    for (const char* angle : kAngleNames) {
      names.push_back(model.segments[s].joint.name + "_" + angle);
    }
  }
  return names;
}

std::vector<Limits> DofLimits(const BodyModel& model) {
  std::vector<Limits> limits(model.root_limits.begin(), model.root_limits.end());
  for (int s = 1; s < model.SegmentCount(); ++s) {
    for (const Limits& l : model.segments[s].joint.limits) limits.push_back(l);
  }
  return limits;
}

int FindDof(const BodyModel& model, const std::string& dof_name) {
  const std::vector<std::string> names = DofNames(model);
  for (int i = 0; i < static_cast<int>(names.size()); ++i) {
    if (names[i] == dof_name) return i;
  }
  return -1;
}

static void CheckPoseSize(const BodyModel& model, const Pose& pose) {
  if (static_cast<int>(pose.dof.size()) != model.DofCount()) {
    throw InvalidArgument("pose has " + std::to_string(pose.dof.size()) + " DoF, model '" +
                          model.name + "' has " + std::to_string(model.DofCount()));
  }
}

Pose ClampToLimits(const BodyModel& model, const Pose& pose) {
  CheckPoseSize(model, pose);
  const std::vector<Limits> limits = DofLimits(model);
  Pose out = pose;
  for (std::size_t i = 0; i < out.dof.size(); ++i) out.dof[i] = limits[i].Clamp(out.dof[i]);
  return out;
}

std::vector<std::string> LimitViolations(const BodyModel& model, const Pose& pose) {
  CheckPoseSize(model, pose);
  const std::vector<Limits> limits = DofLimits(model);
  const std::vector<std::string> names = DofNames(model);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < pose.dof.size(); ++i) {
    if (!limits[i].Contains(pose.dof[i])) out.push_back(names[i]);
  }
  return out;
}

std::vector<PointDef> PointDefs(const BodyModel& model) {
  std::vector<PointDef> points;
  points.push_back({"root", 0, glm::dvec3(0.0)});
  for (int s = 1; s < model.SegmentCount(); ++s) {
    const Segment& seg = model.segments[s];
    points.push_back({seg.joint.name, seg.parent, seg.joint.offset});
  }
  for (int s = 0; s < model.SegmentCount(); ++s) {
    const Segment& seg = model.segments[s];
    if (seg.tip) points.push_back({seg.name + "_tip", s, *seg.tip});
  }
  return points;
}

std::vector<std::string> PointNames(const BodyModel& model) {
  std::vector<std::string> names;
  for (const PointDef& p : PointDefs(model)) names.push_back(p.name);
  return names;
}

std::vector<int> SolidOffsets(const BodyModel& model) {
  std::vector<int> offsets{0};
  for (const Segment& s : model.segments) {
    offsets.push_back(offsets.back() + static_cast<int>(s.solids.size()));
  }
  return offsets;
}

std::vector<int> SolidsOfSegments(const BodyModel& model, const std::vector<int>& segments) {
  const std::vector<int> offsets = SolidOffsets(model);
  std::vector<int> out;
  for (int s : segments) {
    if (s < 0 || s >= model.SegmentCount()) {
      throw InvalidArgument("segment index " + std::to_string(s) + " out of range");
    }
    for (int i = offsets[s]; i < offsets[s + 1]; ++i) out.push_back(i);
  }
  return out;
}

double SolidVolume(const Solid& solid) {
  return 4.0 / 3.0 * std::numbers::pi * solid.semi_axes.x * solid.semi_axes.y * solid.semi_axes.z;
}

double SegmentVolume(const Segment& segment) {
  double v = 0.0;
  for (const Solid& s : segment.solids) v += SolidVolume(s);
  return v;
}

double SegmentMass(const Segment& segment) {
  double m = 0.0;
  for (const Solid& s : segment.solids) m += s.density * SolidVolume(s);
  return m;
}

double TotalMass(const BodyModel& model) {
  double m = 0.0;
  for (const Segment& s : model.segments) m += SegmentMass(s);
  return m;
}

std::vector<std::vector<int>> ChildrenOf(const BodyModel& model) {
  std::vector<std::vector<int>> children(model.segments.size());
  for (int s = 1; s < model.SegmentCount(); ++s) {
    const int p = model.segments[s].parent;
    if (p >= 0 && p < model.SegmentCount()) children[p].push_back(s);
  }
  return children;
}

namespace {

void CheckLimits(const std::string& file, const std::string& field, const Limits& l) {
  if (!std::isfinite(l.min) || !std::isfinite(l.max) || l.min > l.max) {
    throw InputError(file, field, "limits must be finite with min <= max, got [" +
                                      std::to_string(l.min) + ", " + std::to_string(l.max) + "]");
  }
}

// Plausible sizes of a human body model (metres): a length beyond them is a
// unit mistake (millimetres for metres), which would otherwise load and
// track nothing.
constexpr double kMaxSemiAxisM = 2.0;
constexpr double kMaxOffsetM = 3.0;
constexpr double kMaxJointAngleDeg = 360.0;

void CheckLength(const std::string& file, const std::string& field, const glm::dvec3& v) {
  if (!(glm::length(v) <= kMaxOffsetM))
    throw InputError(file, field, "more than 3 m from the segment origin (lengths are metres)");
}

void CheckSolid(const std::string& file, const std::string& field, const Solid& solid) {
  for (int i = 0; i < 3; ++i) {
    if (!(solid.semi_axes[i] > 0.0) || !std::isfinite(solid.semi_axes[i])) {
      throw InputError(file, field + ".semi_axes",
                       "semi-axes must be positive lengths, got " + std::to_string(solid.semi_axes[i]));
    }
    if (solid.semi_axes[i] > kMaxSemiAxisM)
      throw InputError(file, field + ".semi_axes",
                       "semi-axes must be at most 2 m (lengths are metres), got " + std::to_string(solid.semi_axes[i]));
  }
  CheckLength(file, field + ".centre", solid.centre);
  const glm::dmat3 should_be_identity = glm::transpose(solid.segment_from_solid) * solid.segment_from_solid;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) {
      if (std::abs(should_be_identity[c][r] - (c == r ? 1.0 : 0.0)) > 1e-6) {
        throw InputError(file, field + ".orientation", "solid frame is not orthonormal");
      }
    }
  }
  if (!(solid.density > 0.0)) {
    throw InputError(file, field + ".density", "density must be positive (kg/m^3)");
  }
  for (int i = 0; i < 3; ++i)
    if (!(solid.colour[i] >= 0.0f && solid.colour[i] <= 1.0f))
      throw InputError(file, field + ".colour", "each component must be in [0, 1] (linear RGB), got " +
                                                    std::to_string(solid.colour[i]));
}

void CheckJoint(const std::string& file, const std::string& field, const Joint& joint) {
  std::set<int> axes;
  std::set<int> order;
  for (int a = 0; a < 3; ++a) {
    axes.insert(joint.axis[a].index);
    order.insert(joint.order[a]);
    CheckLimits(file, field + ".limits." + kAngleNames[a], joint.limits[a]);
    if (joint.limits[a].min < -kMaxJointAngleDeg || joint.limits[a].max > kMaxJointAngleDeg)
      throw InputError(file, field + ".limits." + kAngleNames[a], "joint angles are degrees within -360 .. 360");
  }
  CheckLength(file, field + ".offset", joint.offset);
  if (axes.size() != 3) throw InputError(file, field + ".axes", "the three axes must be distinct (x, y, z)");
  if (order.size() != 3 || *order.begin() != 0 || *order.rbegin() != 2) {
    throw InputError(file, field + ".order", "must be a permutation of flexion, abduction, rotation");
  }
}

}  // namespace

void ValidateModel(const BodyModel& model, const std::string& file) {
  if (model.segments.empty()) throw InputError(file, "segment", "model has no segments");
  std::set<std::string> names;
  for (int s = 0; s < model.SegmentCount(); ++s) {
    const Segment& seg = model.segments[s];
    const std::string field = "segment." + seg.name;
    for (const std::string& n : {seg.name, s > 0 ? seg.joint.name : std::string()}) {
      if (n.empty()) continue;
      if (!names.insert(n).second) throw InputError(file, field, "duplicate name '" + n + "'");
    }
    if (s == 0 && seg.parent != -1) throw InputError(file, field + ".parent", "the first segment must be the root");
    if (s > 0 && (seg.parent < 0 || seg.parent >= model.SegmentCount())) {
      throw InputError(file, field + ".parent", "unknown parent");
    }
    if (s > 0 && seg.parent == s) throw InputError(file, field + ".parent", "segment is its own parent (cycle)");
    if (s > 0) CheckJoint(file, field + ".joint", seg.joint);
    if (seg.solids.empty()) throw InputError(file, field + ".solid", "segment has no solids");
    std::set<std::string> solid_names;
    for (const Solid& solid : seg.solids) {
      CheckSolid(file, field + ".solid." + solid.name, solid);
      if (!solid_names.insert(solid.name).second) {
        throw InputError(file, field + ".solid", "duplicate solid name '" + solid.name + "'");
      }
    }
  }
  for (int a = 0; a < kRootDofCount; ++a) CheckLimits(file, std::string("root.limits.") + kRootDofNames[a], model.root_limits[a]);
  // Every parent chain must reach the root within SegmentCount() steps.
  for (int s = 1; s < model.SegmentCount(); ++s) {
    int cur = s;
    for (int steps = 0; cur != 0; ++steps) {
      if (steps > model.SegmentCount()) {
        throw InputError(file, "segment." + model.segments[s].name + ".parent",
                         "parent links form a cycle that does not reach the root '" +
                             model.segments[0].name + "'");
      }
      cur = model.segments[cur].parent;
    }
  }
}

}  // namespace ellitrack::body
