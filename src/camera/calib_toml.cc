#include "camera/calib_toml.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <toml++/toml.h>

#include "core/error.h"

namespace ellitrack::camera {
namespace {

struct Reader {
  const std::string& path;
  std::string table;

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw InputError(path, table + "." + field, what);
  }
  const toml::array& Array(const toml::table& t, const std::string& field, size_t min_n, size_t max_n) const {
    const toml::array* a = t[field].as_array();
    if (a == nullptr) Fail(field, "missing or not an array");
    if (a->size() < min_n || a->size() > max_n) {
      std::string what = "expected ";
      what += std::to_string(min_n);
      if (min_n != max_n) {
        what += " to ";
        what += std::to_string(max_n);
      }
      what += " values, got ";
      what += std::to_string(a->size());
      Fail(field, what);
    }
    return *a;
  }
  double Number(const toml::node& n, const std::string& field) const {
    const std::optional<double> v = n.value<double>();
    if (!v) Fail(field, "not a number");
    if (!std::isfinite(*v)) Fail(field, "not finite");
    return *v;
  }
  std::vector<double> Numbers(const toml::table& t, const std::string& field, size_t min_n, size_t max_n) const {
    std::vector<double> out;
    for (const toml::node& n : Array(t, field, min_n, max_n)) out.push_back(Number(n, field));
    return out;
  }
};

Camera ReadCamera(const std::string& path, const std::string& key, const toml::table& t) {
  Reader r{path, key};
  // The keys Pose2Sim and Anipose (aniposelib) write; anything else is a typo
  // (e.g. `fishey`) that would otherwise be ignored.
  static constexpr std::array<std::string_view, 7> kKeys = {"name",     "size",        "matrix", "distortions",
                                                            "rotation", "translation", "fisheye"};
  for (const auto& [k, unused] : t)
    if (std::find(kKeys.begin(), kKeys.end(), k.str()) == kKeys.end())
      r.Fail(std::string(k.str()), "unknown key (expected name, size, matrix, distortions, rotation, translation, fisheye)");
  Camera c;
  if (t.contains("name") && !t["name"].is_string()) r.Fail("name", "must be a string");
  c.name = t["name"].value_or(key);
  const std::vector<double> size = r.Numbers(t, "size", 2, 2);
  if (size[0] != std::round(size[0]) || size[1] != std::round(size[1])) r.Fail("size", "must be whole pixels");
  if (!(size[0] >= 1 && size[0] <= 65536 && size[1] >= 1 && size[1] <= 65536))  // before the int conversion
    r.Fail("size", "must be 1 .. 65536 pixels each");
  c.width = static_cast<int>(size[0]);
  c.height = static_cast<int>(size[1]);
  const toml::array& m = r.Array(t, "matrix", 3, 3);
  double k[3][3];
  for (size_t i = 0; i < 3; ++i) {
    const toml::array* row = m[i].as_array();
    if (row == nullptr || row->size() != 3) r.Fail("matrix", "expected a 3x3 array of arrays");
    for (size_t j = 0; j < 3; ++j) k[i][j] = r.Number((*row)[j], "matrix");
  }
  if (k[1][0] != 0.0 || k[2][0] != 0.0 || k[2][1] != 0.0 || k[2][2] != 1.0) {
    r.Fail("matrix", "not an intrinsic matrix (expected [[fx,0,cx],[0,fy,cy],[0,0,1]])");
  }
  if (std::abs(k[0][1]) > 1e-9 * std::abs(k[0][0])) r.Fail("matrix", "skew is not supported");
  c.fx = k[0][0];
  c.fy = k[1][1];
  c.cx = k[0][2];
  c.cy = k[1][2];
  const std::vector<double> d = r.Numbers(t, "distortions", 4, 5);
  for (size_t i = 0; i < d.size(); ++i) c.distortion[i] = d[i];
  const std::vector<double> rv = r.Numbers(t, "rotation", 3, 3);
  const std::vector<double> tv = r.Numbers(t, "translation", 3, 3);
  c.cam_from_world.rotation = RotationFromRodrigues({rv[0], rv[1], rv[2]});
  c.cam_from_world.translation = {tv[0], tv[1], tv[2]};
  if (t.contains("fisheye") && !t["fisheye"].is_boolean()) r.Fail("fisheye", "must be true or false");
  if (t["fisheye"].value_or(false)) r.Fail("fisheye", "fisheye cameras are not supported");
  return c;
}

template <typename T>
toml::array ToArray(const T& values) {
  toml::array a;
  for (double v : values) a.push_back(v);
  return a;
}

}  // namespace

CameraSet ReadCalibToml(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "", "no such calibration file");
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw InputError(path, "line " + std::to_string(where.line), std::string(e.description()));
  }
  CameraSet cameras;
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    if (name == "metadata") continue;
    const toml::table* t = node.as_table();
    if (t == nullptr) throw InputError(path, name, "expected a camera table");
    cameras.push_back(ReadCamera(path, name, *t));
  }
  ValidateSet(cameras, path);
  return cameras;
}

void WriteCalibToml(const std::string& path, const CameraSet& cameras) {
  ValidateSet(cameras, path);
  toml::table root;
  for (const Camera& c : cameras) {
    toml::table t;
    t.insert("name", c.name);
    t.insert("size", ToArray(std::array<double, 2>{double(c.width), double(c.height)}));
    toml::array m;
    m.push_back(ToArray(std::array<double, 3>{c.fx, 0.0, c.cx}));
    m.push_back(ToArray(std::array<double, 3>{0.0, c.fy, c.cy}));
    m.push_back(ToArray(std::array<double, 3>{0.0, 0.0, 1.0}));
    t.insert("matrix", m);
    const auto& d = c.distortion;
    t.insert("distortions", d[4] == 0.0 ? ToArray(std::array<double, 4>{d[0], d[1], d[2], d[3]}) : ToArray(d));
    const glm::dvec3 rv = RodriguesFromRotation(c.cam_from_world.rotation);
    t.insert("rotation", ToArray(std::array<double, 3>{rv.x, rv.y, rv.z}));
    const glm::dvec3& tv = c.cam_from_world.translation;
    t.insert("translation", ToArray(std::array<double, 3>{tv.x, tv.y, tv.z}));
    t.insert("fisheye", false);
    root.insert(c.name, t);
  }
  toml::table meta;
  meta.insert("adjusted", false);
  meta.insert("error", 0.0);
  root.insert("metadata", meta);
  std::ofstream out(path);
  if (!out) throw InputError(path, "", "cannot write file");
  out << root << '\n';
  if (!out) throw InputError(path, "", "write failed");
}

}  // namespace ellitrack::camera
