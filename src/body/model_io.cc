#include "body/model_io.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "body/rotation.h"
#include "core/error.h"

namespace ellitrack::body {

namespace {

const Joint& OrientationJoint() {
  static const Joint joint = [] {
    Joint j;
    j.axis = {SignedAxis{0, 1}, SignedAxis{1, 1}, SignedAxis{2, 1}};
    j.order = {2, 1, 0};  // Rz(c) Ry(b) Rx(a)
    return j;
  }();
  return joint;
}

// Reads typed values from one TOML table, recording missing keys by their
// full dotted path and throwing InputError for present but malformed ones.
class Reader {
 public:
  Reader(std::string file, std::vector<std::string>* missing) : file_(std::move(file)), missing_(missing) {}

  void CheckKeys(const toml::table& t, const std::string& path, const std::set<std::string>& allowed) const {
    for (const auto& [key, node] : t) {
      if (!allowed.count(std::string(key.str()))) {
        throw InputError(file_, Join(path, std::string(key.str())), "unknown key");
      }
    }
  }

  const toml::node* Node(const toml::table& t, const std::string& path, const std::string& key, bool required) const {
    const toml::node* n = t.get(key);
    if (!n && required) missing_->push_back(Join(path, key));
    return n;
  }

  std::string String(const toml::table& t, const std::string& path, const std::string& key, bool required) const {
    const toml::node* n = Node(t, path, key, required);
    if (!n) return "";
    if (!n->is_string()) throw InputError(file_, Join(path, key), "expected a string");
    return std::string(**n->as_string());
  }

  double Number(const toml::table& t, const std::string& path, const std::string& key) const {
    const toml::node* n = Node(t, path, key, true);
    if (!n) return 0.0;
    const std::optional<double> v = n->value<double>();
    if (!v) throw InputError(file_, Join(path, key), "expected a number");
    if (!std::isfinite(*v)) throw InputError(file_, Join(path, key), "not finite");
    return *v;
  }

  std::vector<double> Numbers(const toml::table& t, const std::string& path, const std::string& key,
                              std::size_t count, bool required) const {
    const toml::node* n = Node(t, path, key, required);
    if (!n) return {};
    const toml::array* a = n->as_array();
    std::vector<double> out;
    if (a) {
      for (const toml::node& e : *a) {
        const std::optional<double> v = e.value<double>();
        if (!v) break;
        out.push_back(*v);
      }
    }
    if (!a || out.size() != count || a->size() != count) {
      throw InputError(file_, Join(path, key), "expected an array of " + std::to_string(count) + " numbers");
    }
    for (double x : out)
      if (!std::isfinite(x)) throw InputError(file_, Join(path, key), "not finite (nan or inf)");
    return out;
  }

  glm::dvec3 Vec3(const toml::table& t, const std::string& path, const std::string& key, bool required) const {
    const std::vector<double> v = Numbers(t, path, key, 3, required);
    return v.empty() ? glm::dvec3(0.0) : glm::dvec3(v[0], v[1], v[2]);
  }

  Limits Range(const toml::table& t, const std::string& path, const std::string& key) const {
    const std::vector<double> v = Numbers(t, path, key, 2, true);
    return v.empty() ? Limits{} : Limits{v[0], v[1]};
  }

  const toml::table* Table(const toml::table& t, const std::string& path, const std::string& key, bool required) const {
    const toml::node* n = Node(t, path, key, required);
    if (!n) return nullptr;
    if (!n->is_table()) throw InputError(file_, Join(path, key), "expected a table");
    return n->as_table();
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::string>* missing_;
};

SignedAxis ParseAxis(const std::string& s, const std::string& file, const std::string& field) {
  if (s.size() != 2 || (s[0] != '+' && s[0] != '-') || s[1] < 'x' || s[1] > 'z') {
    throw InputError(file, field, "axis must be one of +x -x +y -y +z -z, got '" + s + "'");
  }
  return SignedAxis{s[1] - 'x', s[0] == '-' ? -1 : 1};
}

void ParseJoint(const Reader& r, const toml::table& t, const std::string& path, Joint* joint) {
  r.CheckKeys(t, path, {"name", "offset", "axes", "order", "limits"});
  joint->name = r.String(t, path, "name", true);
  joint->offset = r.Vec3(t, path, "offset", true);
  if (const toml::node* axes = r.Node(t, path, "axes", true)) {
    const toml::array* a = axes->as_array();
    if (!a || a->size() != 3) throw InputError(r.file(), path + ".axes", "expected 3 axes, e.g. [\"+y\", \"-x\", \"+z\"]");
    for (int i = 0; i < 3; ++i) {
      joint->axis[i] = ParseAxis(a->get(i)->value_or(std::string()), r.file(), path + ".axes");
    }
  }
  if (const toml::node* order = r.Node(t, path, "order", false)) {
    const toml::array* a = order->as_array();
    if (!a || a->size() != 3) throw InputError(r.file(), path + ".order", "expected 3 angle names");
    for (int i = 0; i < 3; ++i) {
      const std::string name = a->get(i)->value_or(std::string());
      int idx = -1;
      for (int k = 0; k < 3; ++k) {
        if (name == kAngleNames[k]) idx = k;
      }
      if (idx < 0) throw InputError(r.file(), path + ".order", "unknown angle '" + name + "'");
      joint->order[i] = idx;
    }
  }
  if (const toml::table* lim = r.Table(t, path, "limits", true)) {
    const std::string lpath = path + ".limits";
    r.CheckKeys(*lim, lpath, {"flexion", "abduction", "rotation"});
    for (int k = 0; k < 3; ++k) joint->limits[k] = r.Range(*lim, lpath, kAngleNames[k]);
  }
}

Solid ParseSolid(const Reader& r, const toml::table& t, const std::string& path) {
  r.CheckKeys(t, path, {"name", "centre", "semi_axes", "orientation", "colour", "density"});
  Solid s;
  s.name = r.String(t, path, "name", true);
  s.centre = r.Vec3(t, path, "centre", true);
  s.semi_axes = r.Vec3(t, path, "semi_axes", true);
  const glm::dvec3 orientation = r.Vec3(t, path, "orientation", false);
  for (int i = 0; i < 3; ++i)
    if (std::abs(orientation[i]) > 360.0)
      throw InputError(r.file(), path + ".orientation", "angles are degrees within -360 .. 360");
  s.segment_from_solid = OrientationMatrix(orientation);
  const glm::dvec3 c = r.Vec3(t, path, "colour", true);
  s.colour = glm::vec3(c);
  if (r.Node(t, path, "density", true)) s.density = r.Number(t, path, "density");
  return s;
}

}  // namespace

glm::dmat3 OrientationMatrix(const glm::dvec3& degrees) {
  return JointRotation(OrientationJoint(), {Radians(degrees.x), Radians(degrees.y), Radians(degrees.z)});
}

glm::dvec3 OrientationAngles(const glm::dmat3& segment_from_solid) {
  const std::array<double, 3> q = DecomposeJointRotation(OrientationJoint(), segment_from_solid);
  return {Degrees(q[0]), Degrees(q[1]), Degrees(q[2])};
}

BodyModel LoadModel(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open model file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseModel(ss.str(), path);
}

BodyModel ParseModel(const std::string& toml_text, const std::string& file) {
  toml::table doc;
  try {
    doc = toml::parse(toml_text, file);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "line " << e.source().begin.line;
    throw InputError(file, os.str(), std::string(e.description()));
  }
  std::vector<std::string> missing;
  const Reader r(file, &missing);
  r.CheckKeys(doc, "", {"format", "version", "name", "notes", "root", "segment"});
  const std::string format = r.String(doc, "", "format", true);
  if (doc.get("format") && format != "ellitrack-body-model") {
    throw InputError(file, "format", "expected \"ellitrack-body-model\", got \"" + format + "\"");
  }
  if (r.Node(doc, "", "version", true) && r.Number(doc, "", "version") != 1.0) {
    throw InputError(file, "version", "unsupported version (expected 1)");
  }
  BodyModel model;
  model.name = r.String(doc, "", "name", false);
  model.notes = r.String(doc, "", "notes", false);

  // Optional: without it the root keeps kDefaultRootLimits (model.h).
  if (const toml::table* root = r.Table(doc, "", "root", false)) {
    r.CheckKeys(*root, "root", {"limits"});
    if (const toml::table* lim = r.Table(*root, "root", "limits", false)) {
      r.CheckKeys(*lim, "root.limits", {"x", "y", "z", "somersault", "tilt", "twist"});
      for (int a = 0; a < kRootDofCount; ++a) {
        model.root_limits[a] = r.Range(*lim, "root.limits", std::string(kRootDofNames[a]).substr(5));
      }
    }
  }

  std::vector<std::string> parent_names;
  const toml::node* segs = r.Node(doc, "", "segment", true);
  const toml::array* seg_array = segs ? segs->as_array() : nullptr;
  if (segs && (!seg_array || !seg_array->is_array_of_tables())) {
    throw InputError(file, "segment", "expected an array of tables ([[segment]])");
  }
  if (seg_array) {
    for (std::size_t i = 0; i < seg_array->size(); ++i) {
      const toml::table& t = *seg_array->get(i)->as_table();
      Segment seg;
      seg.name = r.String(t, "segment[" + std::to_string(i) + "]", "name", true);
      std::string path = "segment.";
      path += seg.name.empty() ? std::to_string(i) : seg.name;
      r.CheckKeys(t, path, {"name", "parent", "tip", "joint", "solid"});
      parent_names.push_back(r.String(t, path, "parent", i > 0));
      if (t.get("tip")) seg.tip = r.Vec3(t, path, "tip", true);
      if (i > 0) {
        if (const toml::table* jt = r.Table(t, path, "joint", true)) ParseJoint(r, *jt, path + ".joint", &seg.joint);
      } else if (!parent_names.back().empty() || t.get("joint")) {
        throw InputError(file, path, "the first segment is the root: it has no parent and no joint");
      }
      const toml::node* solids = r.Node(t, path, "solid", true);
      if (solids) {
        const toml::array* sa = solids->as_array();
        if (!sa || !sa->is_array_of_tables()) throw InputError(file, path + ".solid", "expected [[segment.solid]] tables");
        for (std::size_t k = 0; k < sa->size(); ++k) {
          seg.solids.push_back(ParseSolid(r, *sa->get(k)->as_table(), path + ".solid[" + std::to_string(k) + "]"));
        }
      }
      model.segments.push_back(seg);
    }
  }
  if (!missing.empty()) {
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw InputError(file, "", "missing keys: " + list);
  }
  std::set<std::string> seen;
  for (const Segment& seg : model.segments) {
    if (!seen.insert(seg.name).second) throw InputError(file, "segment." + seg.name, "duplicate segment name");
  }
  for (std::size_t i = 1; i < model.segments.size(); ++i) {
    const int p = model.FindSegment(parent_names[i]);
    if (p < 0) {
      throw InputError(file, "segment." + model.segments[i].name + ".parent", "unknown parent '" + parent_names[i] + "'");
    }
    model.segments[i].parent = p;
  }
  ValidateModel(model, file);
  return model;
}

std::string FormatModel(const BodyModel& model) {
  std::ostringstream os;
  // Fixed-point with `decimals` places, trailing zeros dropped ("0.0665", "-30").
  auto num = [](double v, int decimals) {
    std::ostringstream n;
    n << std::fixed << std::setprecision(decimals) << (std::abs(v) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : v);
    std::string t = n.str();
    if (t.find('.') != std::string::npos) {
      t.erase(t.find_last_not_of('0') + 1);
      if (t.back() == '.') t.pop_back();
    }
    return t;
  };
  auto vec = [&](const glm::dvec3& v, int decimals) {
    std::ostringstream o;  // (ostream, not operator+: avoids GCC 12's bogus -Wrestrict)
    o << '[' << num(v.x, decimals) << ", " << num(v.y, decimals) << ", " << num(v.z, decimals) << ']';
    return o.str();
  };
  auto range = [&](const Limits& l) {
    std::ostringstream o;
    o << '[' << num(l.min, 6) << ", " << num(l.max, 6) << ']';
    return o.str();
  };
  auto quoted = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return q + "\"";
  };
  os << "# ellitrack body model. Lengths in metres (segment frames: x anterior, y left, z up in\n"
        "# the zero pose), angles in degrees, density in kg/m^3, colour linear RGB. See docs/body.md.\n";
  os << "format = \"ellitrack-body-model\"\nversion = 1\nname = " << quoted(model.name) << "\n";
  if (!model.notes.empty()) os << "notes = " << quoted(model.notes) << "\n";
  os << "\n[root.limits]\n";
  for (int a = 0; a < kRootDofCount; ++a) {
    os << std::string(kRootDofNames[a]).substr(5) << " = " << range(model.root_limits[a]) << "\n";
  }
  for (const Segment& seg : model.segments) {
    os << "\n[[segment]]\nname = " << quoted(seg.name) << "\n";
    if (seg.parent >= 0) os << "parent = " << quoted(model.segments[seg.parent].name) << "\n";
    if (seg.tip) os << "tip = " << vec(*seg.tip, 6) << "\n";
    if (seg.parent >= 0) {
      const Joint& j = seg.joint;
      os << "[segment.joint]\nname = " << quoted(j.name) << "\noffset = " << vec(j.offset, 6) << "\naxes = [";
      for (int a = 0; a < 3; ++a) {
        os << (a ? ", " : "") << "\"" << (j.axis[a].sign > 0 ? '+' : '-') << static_cast<char>('x' + j.axis[a].index) << "\"";
      }
      os << "]\norder = [";
      for (int k = 0; k < 3; ++k) os << (k ? ", " : "") << "\"" << kAngleNames[j.order[k]] << "\"";
      os << "]\nlimits = { ";
      for (int a = 0; a < 3; ++a) os << (a ? ", " : "") << kAngleNames[a] << " = " << range(j.limits[a]);
      os << " }\n";
    }
    for (const Solid& s : seg.solids) {
      os << "[[segment.solid]]\nname = " << quoted(s.name) << "\ncentre = " << vec(s.centre, 6)
         << "\nsemi_axes = " << vec(s.semi_axes, 6) << "\norientation = " << vec(OrientationAngles(s.segment_from_solid), 6)
         << "\ncolour = " << vec(glm::dvec3(s.colour), 4) << "\ndensity = " << num(s.density, 3) << "\n";
    }
  }
  return os.str();
}

void SaveModel(const BodyModel& model, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "", "cannot write model file");
  out << FormatModel(model);
  if (!out) throw InputError(path, "", "write failed");
}

}  // namespace ellitrack::body
