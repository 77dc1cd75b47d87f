#include "track/lighting_toml.h"

#include <charconv>
#include <cstdio>

#include "engine/batch_prep.h"  // kMaxLights

namespace ellitrack::track {

bool ParseLighting(const Fields& f, engine::Lighting& lighting) {
  f.CheckKeys({"ambient", "light"});
  lighting.ambient = f.NonNegative("ambient", lighting.ambient);
  const toml::array* lights = f.Tables("light");
  if (!lights) return false;
  if (lights->size() > engine::kMaxLights)
    f.Fail("light", std::to_string(lights->size()) + " lights; the engine draws at most " +
                        std::to_string(engine::kMaxLights));
  for (std::size_t i = 0; i < lights->size(); ++i) {
    const Fields l(*lights->get(i)->as_table(), f.file(), f.Key("light[" + std::to_string(i) + "]"));
    l.CheckKeys({"position", "direction", "cone_half_angle", "penumbra", "intensity"});
    engine::Light light;
    if (!l.table().get("position")) l.Fail("position", "required: [x, y, z] in metres");
    light.position_world = l.Vec3("position", {});
    light.direction_world = l.Vec3("direction", light.direction_world);
    if (glm::length(light.direction_world) == 0) l.Fail("direction", "must not be zero");
    light.direction_world = glm::normalize(light.direction_world);
    light.cone_half_angle_deg = l.Positive("cone_half_angle", light.cone_half_angle_deg);
    if (light.cone_half_angle_deg > 180) l.Fail("cone_half_angle", "must be in (0, 180] degrees");
    light.penumbra_deg = l.NonNegative("penumbra", light.penumbra_deg);
    // The fall-off lies inside the cone: a wider one has no meaning (the
    // engine would start it at the axis), so it is a typo to report.
    if (light.penumbra_deg > light.cone_half_angle_deg)
      l.Fail("penumbra", "must not exceed cone_half_angle (" + ShortestDouble(light.cone_half_angle_deg) + " degrees)");
    light.intensity = l.NonNegative("intensity", light.intensity);
    lighting.lights.push_back(light);
  }
  return true;
}

namespace {

std::string Exact(double v) { return ShortestDouble(v); }

std::string Vec(const glm::dvec3& v) {
  std::string out = "[";
  out += Exact(v.x);
  out += ", ";
  out += Exact(v.y);
  out += ", ";
  out += Exact(v.z);
  out += "]";
  return out;
}

}  // namespace

std::string FormatLightingToml(const engine::Lighting& lighting) {
  std::string out = "[lighting]\nambient = " + Exact(lighting.ambient) + "\n";
  for (const engine::Light& l : lighting.lights) {
    out += "[[lighting.light]]\n";
    out += "position = " + Vec(l.position_world) + "\n";
    out += "direction = " + Vec(l.direction_world) + "\n";
    out += "cone_half_angle = " + Exact(l.cone_half_angle_deg) + "\n";
    out += "penumbra = " + Exact(l.penumbra_deg) + "\n";
    out += "intensity = " + Exact(l.intensity) + "\n";
  }
  return out;
}

}  // namespace ellitrack::track
