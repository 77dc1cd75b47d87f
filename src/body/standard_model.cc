#include "body/standard_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "body/rotation.h"
#include "core/error.h"

namespace ellitrack::body {

namespace {

constexpr double kPi = std::numbers::pi;

SignedAxis Ax(const char* s) { return SignedAxis{s[1] - 'x', s[0] == '-' ? -1 : 1}; }

// Right side: the mirror image (y -> -y) of the left. A rotation about a
// mirrors to a rotation about M a with the opposite sense, so the same
// anatomical angle turns about -(M a).
SignedAxis MirrorAxis(SignedAxis a) { return SignedAxis{a.index, a.index == 1 ? a.sign : -a.sign}; }

struct SegmentSpec {
  const char* name;    // without side prefix
  const char* parent;  // without side prefix; "" for the root
  const char* joint;   // without side prefix
  const char* axes[3];  // left-side axes of flexion, abduction, rotation
  Limits limits[3];    // degrees
  glm::vec3 colour;
  const char* density_group;
  std::vector<const char*> solids;
  bool sided;
  bool tip;
};

const std::vector<SegmentSpec>& Specs() {
  static const std::vector<SegmentSpec> specs = {
      {"pelvis", "", "", {"+y", "-x", "+z"}, {}, {0.20f, 0.22f, 0.55f}, "abdomen-pelvis", {"pelvis"}, false, false},
      {"abdomen", "pelvis", "lumbar", {"+y", "-x", "+z"}, {{-30, 60}, {-35, 35}, {-30, 30}},
       {0.75f, 0.22f, 0.15f}, "abdomen-pelvis", {"abdomen"}, false, false},
      {"thorax", "abdomen", "thoracic", {"+y", "-x", "+z"}, {{-25, 45}, {-30, 30}, {-35, 35}},
       {0.85f, 0.28f, 0.15f}, "thorax", {"lower_chest", "upper_chest"}, false, false},
      {"head", "thorax", "neck", {"+y", "-x", "+z"}, {{-60, 70}, {-45, 45}, {-80, 80}}, {0.90f, 0.72f, 0.58f},
       "head-neck", {"neck", "jaw", "skull"}, false, true},
      {"clavicle", "thorax", "sternoclavicular", {"-z", "+x", "+y"}, {{-25, 25}, {-10, 40}, {-30, 30}},
       {0.80f, 0.35f, 0.20f}, "shoulders", {"shoulder"}, true, false},
      {"upper_arm", "clavicle", "shoulder", {"-y", "+x", "-z"}, {{-60, 180}, {-30, 180}, {-90, 90}},
       {0.85f, 0.65f, 0.30f}, "upper-arm", {"upper", "lower"}, true, false},
      {"forearm", "upper_arm", "elbow", {"-y", "+x", "-z"}, {{0, 150}, {-10, 10}, {-90, 90}},
       {0.90f, 0.72f, 0.50f}, "forearm", {"upper", "lower"}, true, false},
      {"hand", "forearm", "wrist", {"-y", "+x", "-z"}, {{-70, 80}, {-20, 30}, {-10, 10}}, {0.92f, 0.76f, 0.62f},
       "hand", {"palm", "fingers"}, true, true},
      {"thigh", "pelvis", "hip", {"-y", "+x", "-z"}, {{-30, 140}, {-30, 90}, {-45, 45}}, {0.25f, 0.30f, 0.70f},
       "thigh", {"upper", "lower"}, true, false},
      {"shank", "thigh", "knee", {"+y", "+x", "-z"}, {{0, 150}, {-10, 10}, {-30, 30}}, {0.35f, 0.45f, 0.80f},
       "lower-leg", {"upper", "lower"}, true, false},
      {"foot", "shank", "ankle", {"-y", "+x", "-z"}, {{-80, 30}, {-30, 30}, {-30, 30}}, {0.15f, 0.15f, 0.15f},
       "foot", {"rear", "fore"}, true, true},
  };
  return specs;
}

// Per-segment density group names, parallel to StandardSkeleton().segments.
std::vector<std::string> DensityGroups() {
  std::vector<std::string> groups;
  for (const SegmentSpec& spec : Specs()) {
    for (int side = 0; side < (spec.sided ? 2 : 1); ++side) groups.push_back(spec.density_group);
  }
  return groups;
}

// ---- Yeadon geometry -------------------------------------------------------

struct Level {
  double z;  // distance from the segment origin along the loft axis (m)
  Stadium st;
};

// Loft axes in the segment frame: the solid frame is (depth, lateral, long)
// with depth = lateral x long (right-handed).
struct LoftFrame {
  glm::dvec3 origin{0.0};
  glm::dvec3 longitudinal{0.0, 0.0, 1.0};
  glm::dvec3 lateral{0.0, 1.0, 0.0};
};

glm::dmat3 SolidAxes(const LoftFrame& f) {
  return glm::dmat3(glm::cross(f.lateral, f.longitudinal), f.lateral, f.longitudinal);
}

// Semi-axes (depth, lateral, long) of an ellipsoid of volume v whose long
// semi-axis is `half_long` and whose cross-section has the aspect lat/dep.
glm::dvec3 SemiAxesForVolume(double v, double half_long, double lat_extent, double dep_extent) {
  const double ab = 3.0 * v / (4.0 * kPi * half_long);
  return {std::sqrt(ab * dep_extent / lat_extent), std::sqrt(ab * lat_extent / dep_extent), half_long};
}

// Ellipsoid replacing the stadium solids between levels i0 < i1 of `lv`.
Solid FitPiece(const std::vector<Level>& lv, int i0, int i1, const LoftFrame& f, double density) {
  double volume = 0.0, lat = 0.0, dep = 0.0;
  for (int i = i0; i < i1; ++i) {
    const double h = lv[i + 1].z - lv[i].z;
    volume += StadiumSolidVolume(lv[i].st, lv[i + 1].st, h);
    for (const Stadium* s : {&lv[i].st, &lv[i + 1].st}) {
      lat += 0.5 * h * (s->ap ? s->Depth() : s->Width());
      dep += 0.5 * h * (s->ap ? s->Width() : s->Depth());
    }
  }
  const double height = lv[i1].z - lv[i0].z;
  Solid s;
  s.centre = f.origin + f.longitudinal * (0.5 * (lv[i0].z + lv[i1].z));
  s.segment_from_solid = SolidAxes(f);
  s.semi_axes = SemiAxesForVolume(volume, 0.5 * kEllipsoidElongation * height, lat, dep);
  s.density = density;
  return s;
}

struct Builder {
  const YeadonMeasurements& m;
  std::vector<std::string>* warnings;
  BodyModel model;
  std::vector<std::string> groups = DensityGroups();

  double L(const std::string& key) const { return m.Get(key); }
  Segment& Seg(const std::string& name) { return model.segments[model.FindSegment(name)]; }
  double Density(const std::string& name) { return YeadonDensity(groups[model.FindSegment(name)]); }
  Stadium PW(const std::string& level) {
    return StadiumFromPerimeterWidth(L(level + "p"), L(level + "w"), level, warnings);
  }
  Stadium C(const std::string& level) { return CircleFromPerimeter(L(level + "p")); }

  void RequireIncreasing(const std::vector<std::string>& keys) {
    for (std::size_t i = 1; i < keys.size(); ++i) {
      if (!(L(keys[i]) > L(keys[i - 1]))) {
        throw InputError(m.file, keys[i], "must exceed " + keys[i - 1] + " (lengths are measured from the same level)");
      }
    }
  }

  // Fits `pieces` (level index pairs) of loft `lv` to the solids of segment `name`.
  void SetSolids(const std::string& name, const std::vector<Level>& lv, const LoftFrame& f,
                 const std::vector<std::pair<int, int>>& pieces) {
    Segment& seg = Seg(name);
    const double density = Density(name);
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      Solid fitted = FitPiece(lv, pieces[k].first, pieces[k].second, f, density);
      fitted.name = seg.solids[k].name;
      fitted.colour = seg.solids[k].colour;
      seg.solids[k] = fitted;
    }
  }

  void Torso() {
    RequireIncreasing({"Ls1L", "Ls2L", "Ls3L", "Ls4L", "Ls5L"});
    RequireIncreasing({"Ls6L", "Ls7L", "Ls8L"});
    const Stadium s0 = PW("Ls0"), s1 = PW("Ls1"), s2 = PW("Ls2"), s3 = PW("Ls3");
    const Stadium s4 = StadiumFromDepthWidth(L("Ls4d"), L("Ls4w"), "Ls4", warnings);
    // Acromion (as yeadon and Yeadon's ISEG): r = 0.57 r(Ls4), same width as Ls4.
    Stadium s5{0.57 * s4.radius, 0.0, false};
    s5.thickness = 0.5 * s4.Width() - s5.radius;
    const double z1 = L("Ls1L"), z2 = L("Ls2L"), z3 = L("Ls3L"), z4 = L("Ls4L"), z5 = L("Ls5L");

    SetSolids("pelvis", {{0.0, s0}, {z1, s1}}, {}, {{0, 1}});
    Seg("abdomen").joint.offset = {0.0, 0.0, z1};
    SetSolids("abdomen", {{0.0, s1}, {z2 - z1, s2}}, {}, {{0, 1}});
    Seg("thorax").joint.offset = {0.0, 0.0, z2 - z1};
    SetSolids("thorax", {{0.0, s2}, {z3 - z2, s3}, {z4 - z2, s4}}, {}, {{0, 1}, {1, 2}});
    Seg("head").joint.offset = {0.0, 0.0, z5 - z2};

    // Head: the neck (lower half of Ls5..Ls6), the jaw (upper half) and the
    // skull: Yeadon's Ls6..Ls7 stadium solid plus his semi-ellipsoid above
    // Ls7 as one ellipsoid of the same volume spanning Ls6..Ls8.
    const Stadium s5n = C("Ls5"), s6 = C("Ls6"), s7 = C("Ls7");
    const Stadium mid{0.5 * (s5n.radius + s6.radius), 0.0, false};
    SetSolids("head", {{0.0, s5n}, {0.5 * L("Ls6L"), mid}, {L("Ls6L"), s6}}, {}, {{0, 1}, {1, 2}});
    Solid& skull = Seg("head").solids[2];
    const double h7 = L("Ls7L") - L("Ls6L"), h8 = L("Ls8L") - L("Ls7L");
    const double v_skull = StadiumSolidVolume(s6, s7, h7) + 2.0 / 3.0 * kPi * s7.radius * s7.radius * h8;
    const double half = 0.5 * (L("Ls8L") - L("Ls6L"));
    skull.centre = {0.0, 0.0, L("Ls6L") + half};
    skull.semi_axes = SemiAxesForVolume(v_skull, half, 1.0, 1.0);
    Seg("head").tip = glm::dvec3(0.0, 0.0, L("Ls8L"));

    // Shoulder girdles: each takes half of Yeadon's Ls4..Ls5 "shoulders"
    // solid, from the midline to the shoulder joint centre at +-w(Ls4)/2.
    // The sternoclavicular joint sits at +-w(Ls4)/10 on the Ls4 level.
    const double half_width = 0.5 * s4.Width();
    const double v_half = 0.5 * StadiumSolidVolume(s4, s5, z5 - z4);
    for (int side : {1, -1}) {
      const std::string p = side > 0 ? "l_" : "r_";
      Segment& clav = Seg(p + "clavicle");
      clav.joint.offset = {0.0, side * 0.2 * half_width, z4 - z2};
      Seg(p + "upper_arm").joint.offset = {0.0, side * 0.8 * half_width, 0.0};
      Solid& s = clav.solids[0];
      s.centre = {0.0, side * 0.3 * half_width, 0.5 * (z5 - z4)};
      // Solid axes (depth x, lateral y, long z) with the long axis lateral.
      s.segment_from_solid = glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1), glm::dvec3(0, -1, 0));
      const glm::dvec3 ax = SemiAxesForVolume(v_half, 0.5 * kEllipsoidElongation * half_width,
                                              z5 - z4, s4.radius + s5.radius);
      s.semi_axes = ax;
      s.density = Density(p + "clavicle");
    }
    // Hip joint centres at +-w(Ls0)/4, as in the yeadon package.
    for (int side : {1, -1}) {
      Seg(side > 0 ? "l_thigh" : "r_thigh").joint.offset = {0.0, side * 0.25 * s0.Width(), 0.0};
    }
  }

  void Arm(const std::string& side, const std::string& a) {
    RequireIncreasing({a + "2L", a + "3L", a + "4L"});
    RequireIncreasing({a + "5L", a + "6L", a + "7L"});
    const LoftFrame down{glm::dvec3(0.0), {0.0, 0.0, -1.0}, {0.0, 1.0, 0.0}};
    const double l2 = L(a + "2L"), l3 = L(a + "3L"), l4 = L(a + "4L");
    SetSolids(side + "upper_arm", {{0.0, C(a + "0")}, {0.5 * l2, C(a + "1")}, {l2, C(a + "2")}}, down,
              {{0, 1}, {1, 2}});
    Seg(side + "forearm").joint.offset = {0.0, 0.0, -l2};
    SetSolids(side + "forearm", {{0.0, C(a + "2")}, {l3 - l2, C(a + "3")}, {l4 - l2, PW(a + "4")}}, down,
              {{0, 1}, {1, 2}});
    Seg(side + "hand").joint.offset = {0.0, 0.0, -(l4 - l2)};
    SetSolids(side + "hand",
              {{0.0, PW(a + "4")}, {L(a + "5L"), PW(a + "5")}, {L(a + "6L"), PW(a + "6")}, {L(a + "7L"), PW(a + "7")}},
              down, {{0, 2}, {2, 3}});
    Seg(side + "hand").tip = glm::dvec3(0.0, 0.0, -L(a + "7L"));
  }

  void Leg(const std::string& side, const std::string& j, const Stadium& ls0) {
    RequireIncreasing({j + "1L", j + "3L", j + "4L", j + "5L"});
    RequireIncreasing({j + "6L", j + "8L", j + "9L"});
    const LoftFrame down{glm::dvec3(0.0), {0.0, 0.0, -1.0}, {0.0, 1.0, 0.0}};
    const double l1 = L(j + "1L"), l3 = L(j + "3L"), l4 = L(j + "4L"), l5 = L(j + "5L");
    // Top of the thigh as in yeadon: perimeter pi sqrt(r w) of the Ls0 stadium.
    const Stadium j0 = CircleFromPerimeter(kPi * std::sqrt(ls0.radius * ls0.Width()));
    SetSolids(side + "thigh", {{0.0, j0}, {l1, C(j + "1")}, {0.5 * (l1 + l3), C(j + "2")}, {l3, C(j + "3")}}, down,
              {{0, 2}, {2, 3}});
    Seg(side + "shank").joint.offset = {0.0, 0.0, -l3};
    SetSolids(side + "shank", {{0.0, C(j + "3")}, {l4 - l3, C(j + "4")}, {l5 - l3, C(j + "5")}}, down,
              {{0, 1}, {1, 2}});
    Seg(side + "foot").joint.offset = {0.0, 0.0, -(l5 - l3)};
    // Foot: the loft runs from the ankle towards the toes, pitched down.
    const double pitch = Radians(kFootPitchDeg);
    const LoftFrame fwd{glm::dvec3(0.0), {std::cos(pitch), 0.0, -std::sin(pitch)}, {0.0, 1.0, 0.0}};
    Stadium heel = StadiumFromPerimeterWidth(L(j + "6p"), L(j + "6d"), j + "6", warnings);
    heel.ap = true;
    const double l6 = L(j + "6L"), l8 = L(j + "8L"), l9 = L(j + "9L");
    SetSolids(side + "foot",
              {{0.0, C(j + "5")}, {l6, heel}, {0.5 * (l6 + l8), C(j + "7")}, {l8, PW(j + "8")}, {l9, PW(j + "9")}},
              fwd, {{0, 2}, {2, 4}});
    Seg(side + "foot").tip = fwd.longitudinal * l9;
  }
};

void CopyStyle(const BodyModel& style, BodyModel* model) {
  model->root_limits = style.root_limits;
  for (int s = 0; s < model->SegmentCount(); ++s) {
    Segment& dst = model->segments[s];
    const Segment& src = style.segments[s];
    dst.joint.axis = src.joint.axis;
    dst.joint.order = src.joint.order;
    dst.joint.limits = src.joint.limits;
    for (std::size_t k = 0; k < dst.solids.size(); ++k) dst.solids[k].colour = src.solids[k].colour;
  }
  model->name = style.name;
}

}  // namespace

BodyModel StandardSkeleton() {
  BodyModel model;
  model.name = "standard";
  model.notes =
      "Densities: Dempster (1955) as tabled by Yeadon (1990-ii) and the yeadon package (segmental_densities "
      "['Dempster'], kg/m^3).";
  model.root_limits = kDefaultRootLimits;
  for (const SegmentSpec& spec : Specs()) {
    for (int side = 0; side < (spec.sided ? 2 : 1); ++side) {
      const std::string prefix = spec.sided ? (side == 0 ? "l_" : "r_") : "";
      const bool right = side == 1;
      Segment seg;
      seg.name = prefix + spec.name;
      if (*spec.parent) {
        const bool parent_sided = std::string(spec.parent) != "pelvis" && std::string(spec.parent) != "thorax";
        seg.parent = -1;
        const std::string parent_name = (parent_sided ? prefix : "") + spec.parent;
        for (int i = 0; i < model.SegmentCount(); ++i) {
          if (model.segments[i].name == parent_name) seg.parent = i;
        }
        seg.joint.name = prefix + spec.joint;
        for (int a = 0; a < 3; ++a) {
          const SignedAxis ax = Ax(spec.axes[a]);
          seg.joint.axis[a] = right ? MirrorAxis(ax) : ax;
          seg.joint.limits[a] = spec.limits[a];
        }
      }
      const glm::vec3 tint = !spec.sided ? glm::vec3(1.0f) : (right ? glm::vec3(0.8f, 0.9f, 1.0f) : glm::vec3(1.0f, 0.9f, 0.8f));
      for (const char* solid_name : spec.solids) {
        Solid solid;
        solid.name = solid_name;
        solid.colour = glm::min(spec.colour * tint, glm::vec3(1.0f));
        solid.density = YeadonDensity(spec.density_group);
        seg.solids.push_back(solid);
      }
      if (spec.tip) seg.tip = glm::dvec3(0.0);
      model.segments.push_back(seg);
    }
  }
  // Standard order: pelvis, abdomen, thorax, head, then each sided spec's
  // left and right. Specs() lists them in that order already.
  return model;
}

void RequireStandardTopology(const BodyModel& model, const std::string& file) {
  const BodyModel ref = StandardSkeleton();
  if (model.SegmentCount() != ref.SegmentCount()) {
    throw InputError(file, "segment", "expected the standard " + std::to_string(ref.SegmentCount()) +
                                          " segments, found " + std::to_string(model.SegmentCount()));
  }
  for (int s = 0; s < ref.SegmentCount(); ++s) {
    const Segment& a = model.segments[s];
    const Segment& b = ref.segments[s];
    const std::string field = "segment." + b.name;
    if (a.name != b.name) throw InputError(file, field, "segment " + std::to_string(s) + " is '" + a.name + "'");
    if (a.parent != b.parent || a.joint.name != b.joint.name) {
      throw InputError(file, field, "parent or joint differs from the standard model");
    }
    if (a.solids.size() != b.solids.size()) {
      throw InputError(file, field, "expected " + std::to_string(b.solids.size()) + " solids");
    }
  }
}

BodyModel BuildModelFromYeadon(const YeadonMeasurements& m, const BodyModel* style,
                               std::vector<std::string>* warnings) {
  Builder b{m, warnings, StandardSkeleton()};
  b.model.name = "yeadon";
  if (style) {
    RequireStandardTopology(*style, "<style model '" + style->name + "'>");
    CopyStyle(*style, &b.model);
  }
  b.Torso();
  b.Arm("l_", "La");
  b.Arm("r_", "Lb");
  const Stadium ls0 = StadiumFromPerimeterWidth(m.Get("Ls0p"), m.Get("Ls0w"), "Ls0", nullptr);
  b.Leg("l_", "Lj", ls0);
  b.Leg("r_", "Lk", ls0);
  if (warnings) {  // a stadium used by two segments is reported once
    std::vector<std::string> unique;
    for (const std::string& w : *warnings) {
      if (std::find(unique.begin(), unique.end(), w) == unique.end()) unique.push_back(w);
    }
    *warnings = unique;
  }
  if (m.total_mass_kg > 0.0) {
    const double k = m.total_mass_kg / TotalMass(b.model);
    for (Segment& seg : b.model.segments) {
      for (Solid& s : seg.solids) s.density *= k;
    }
  }
  ValidateModel(b.model, m.file);
  return b.model;
}

}  // namespace ellitrack::body
