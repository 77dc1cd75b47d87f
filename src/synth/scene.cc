#include "synth/scene.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "core/error.h"
#include "engine/synthetic_scene.h"
#include "track/lighting_toml.h"
#include "track/toml_fields.h"

namespace ellitrack::synth {

namespace {

using track::Fields;

int Pixels(const Fields& f, const std::string& key) {
  const std::optional<int> v = f.Integer(key);
  if (!v) f.Fail(key, "required: image size in pixels");
  if (*v < 1 || *v > 16384) f.Fail(key, "must be in 1..16384 pixels");
  return *v;
}

bool ValidName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

camera::Camera MakeCamera(const SceneCamera& c);

SceneCamera ParseCamera(const Fields& f) {
  f.CheckKeys({"name", "position", "look_at", "width", "height", "hfov", "focal", "aspect", "principal_point", "roll",
               "distortion"});
  SceneCamera c;
  c.name = f.String("name").value_or("");
  if (!ValidName(c.name)) f.Fail("name", "required: letters, digits, '_' or '-' (it names a folder)");
  if (!f.table().get("position")) f.Fail("position", "required: [x, y, z] in metres");
  if (!f.table().get("look_at")) f.Fail("look_at", "required: [x, y, z] in metres");
  c.position = f.Vec3("position", {});
  c.look_at = f.Vec3("look_at", {});
  if (!(glm::length(c.look_at - c.position) > 1e-9)) f.Fail("look_at", "must differ from position");
  c.width = Pixels(f, "width");
  c.height = Pixels(f, "height");
  const std::optional<double> hfov = f.Number("hfov"), focal = f.Number("focal");
  if (hfov.has_value() == focal.has_value()) f.Fail("hfov", "give exactly one of hfov (degrees) and focal (pixels)");
  if (hfov) {
    if (!(*hfov > 0 && *hfov < 180)) f.Fail("hfov", "must be in (0, 180) degrees");
    c.focal_px = 0.5 * c.width / std::tan(*hfov * M_PI / 360.0);
  } else {
    if (!(*focal > 0)) f.Fail("focal", "must be > 0 pixels");
    c.focal_px = *focal;
  }
  c.aspect = f.Positive("aspect", c.aspect);
  if (c.aspect < 0.5 || c.aspect > 2.0) f.Fail("aspect", "must be in [0.5, 2] (fy / fx)");
  if (const std::optional<std::vector<double>> pp = f.Numbers("principal_point")) {
    if (pp->size() != 2) f.Fail("principal_point", "expected [cx, cy] in pixels");
    if ((*pp)[0] < -0.5 || (*pp)[0] > c.width - 0.5 || (*pp)[1] < -0.5 || (*pp)[1] > c.height - 0.5)
      f.Fail("principal_point", "must lie inside the image: [-0.5, width - 0.5] x [-0.5, height - 0.5] pixels");
    c.principal_point = glm::dvec2((*pp)[0], (*pp)[1]);
  }
  c.roll_deg = f.Number("roll").value_or(0.0);
  if (!(std::abs(c.roll_deg) <= 180.0)) f.Fail("roll", "must be in [-180, 180] degrees");
  if (const std::optional<std::vector<double>> d = f.Numbers("distortion")) {
    if (d->size() != 5) f.Fail("distortion", "expected [k1, k2, p1, p2, k3] (OpenCV's order)");
    std::copy(d->begin(), d->end(), c.distortion.begin());
    const camera::Camera cam = MakeCamera(c);
    if (!camera::DistortionMonotonic(cam))
      f.Fail("distortion", "folds the image back on itself before its corners (radial distortion not increasing)");
    // The renderer casts each pixel's ray (its undistortion): a barrel lens's
    // corners look further out than the pinhole's, so check they invert.
    for (const glm::dvec2& corner : camera::CornerPixels(cam)) {
      const glm::dvec2 n = camera::NormalisedFromPixel(cam, corner);
      const glm::dvec3 x = cam.Centre() + glm::transpose(cam.cam_from_world.rotation) * glm::dvec3(n, 1.0);
      const std::optional<glm::dvec2> back = camera::Project(cam, x);
      if (!back || !(glm::length(*back - corner) < 1e-3))
        f.Fail("distortion", "cannot be inverted at the image's corners (the lens model folds beyond them)");
    }
  }
  return c;
}

camera::Camera MakeCamera(const SceneCamera& c) {
  // engine::synthetic::LookAtView: image x horizontal (world z up is up in
  // the image; a camera looking straight down has +x up), principal point at
  // the image centre; then the exact focal lengths, principal point and roll.
  const double hfov_deg = 2.0 * glm::degrees(std::atan(0.5 * c.width / c.focal_px));
  const engine::View v = engine::synthetic::LookAtView(c.position, c.look_at, c.width, c.height, hfov_deg);
  camera::Camera out;
  out.name = c.name;
  out.width = v.width;
  out.height = v.height;
  out.fx = c.focal_px;
  out.fy = c.focal_px * c.aspect;
  out.cx = c.principal_point ? c.principal_point->x : v.cx;
  out.cy = c.principal_point ? c.principal_point->y : v.cy;
  out.distortion = c.distortion;
  // The rolled camera's axes in the aimed camera's frame: x' = (cos, sin, 0),
  // y' = (-sin, cos, 0); cam'_from_cam holds them as rows.
  const double r = glm::radians(c.roll_deg), cr = std::cos(r), sr = std::sin(r);
  glm::dmat3 roll(1.0);  // column-major: roll[col][row]
  roll[0][0] = cr, roll[1][0] = sr;
  roll[0][1] = -sr, roll[1][1] = cr;
  out.cam_from_world.rotation = roll * v.cam_from_world.rotation;
  out.cam_from_world.translation = roll * v.cam_from_world.translation;
  return out;
}

Background ParseBackground(const Fields& f) {
  f.CheckKeys({"level", "texture", "texture_px", "seed"});
  Background b;
  b.level = f.NonNegative("level", b.level);
  if (b.level > 1) f.Fail("level", "must be in [0, 1]");
  b.texture = f.NonNegative("texture", b.texture);
  if (b.texture > 1) f.Fail("texture", "must be in [0, 1]");
  b.texture_px = f.Positive("texture_px", b.texture_px);
  if (b.texture_px > 4096) f.Fail("texture_px", "must be <= 4096 (pixels)");
  const std::optional<int> seed = f.Integer("seed");
  if (seed && *seed < 0) f.Fail("seed", "must be >= 0");
  b.seed = static_cast<std::uint32_t>(seed.value_or(static_cast<int>(b.seed)));
  return b;
}

}  // namespace

Scene ParseScene(const std::string& toml_text, const std::string& path) {
  toml::table doc;
  try {
    doc = toml::parse(toml_text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, "line " + std::to_string(e.source().begin.line), std::string(e.description()));
  }
  Scene s;
  s.file = path;
  const Fields top(doc, path, "");
  top.CheckKeys({"camera", "lighting", "background"});
  const toml::array* cams = top.Tables("camera");
  if (!cams) top.Fail("camera", "at least one [[camera]] is required");
  std::set<std::string> names;
  for (std::size_t i = 0; i < cams->size(); ++i) {
    const Fields f(*cams->get(i)->as_table(), path, "camera[" + std::to_string(i) + "]");
    s.cameras.push_back(ParseCamera(f));
    if (!names.insert(s.cameras.back().name).second) f.Fail("name", "duplicate camera '" + s.cameras.back().name + "'");
  }
  const toml::table empty;
  s.lighting.ambient = 0.3;
  if (!track::ParseLighting(Fields(top.SubTable("lighting", empty), path, "lighting"), s.lighting)) {
    glm::dvec3 mean(0.0);
    for (const SceneCamera& c : s.cameras) mean += c.position / static_cast<double>(s.cameras.size());
    engine::Light light;
    light.position_world = mean + glm::dvec3(0.0, 0.0, 2.0);
    light.intensity = 0.7;
    s.lighting.lights.push_back(light);
  }
  s.background = ParseBackground(Fields(top.SubTable("background", empty), path, "background"));
  return s;
}

Scene LoadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read the scene file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseScene(text.str(), path);
}

Scene ScaledScene(const Scene& scene, double scale) {
  if (!(scale > 0) || !std::isfinite(scale)) throw InvalidArgument("scene scale must be > 0");
  Scene out = scene;
  for (SceneCamera& c : out.cameras) {
    c.width = std::max(1, static_cast<int>(std::lround(c.width * scale)));
    c.height = std::max(1, static_cast<int>(std::lround(c.height * scale)));
    c.focal_px *= scale;
    if (c.principal_point) *c.principal_point = (*c.principal_point + 0.5) * scale - 0.5;
  }
  out.background.texture_px *= scale;
  return out;
}

std::vector<engine::View> SceneViews(const Scene& scene) {
  std::vector<engine::View> views;
  for (const camera::Camera& c : SceneCameras(scene)) {
    engine::View v;
    v.fx = c.fx, v.fy = c.fy, v.cx = c.cx, v.cy = c.cy;
    v.width = c.width, v.height = c.height;
    v.cam_from_world = c.cam_from_world;
    views.push_back(v);
  }
  return views;
}

camera::CameraSet SceneCameras(const Scene& scene) {
  camera::CameraSet out;
  for (const SceneCamera& c : scene.cameras) out.push_back(MakeCamera(c));
  return out;
}

}  // namespace ellitrack::synth
