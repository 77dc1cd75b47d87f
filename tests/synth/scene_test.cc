#include "synth/scene.h"

#include <catch2/catch.hpp>

#include "camera/camera.h"
#include "body/kinematics.h"
#include "core/error.h"
#include "synth/motion.h"
#include "synth_test_util.h"

namespace ellitrack::synth {
namespace {

using Catch::Matchers::Contains;

const char* kMinimal = R"(
[[camera]]
name = "a"
position = [5, 0, 1]
look_at = [0, 0, 1]
width = 80
height = 60
focal = 100
)";

std::string Error(const std::string& text) {
  try {
    ParseScene(text, "s.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST_CASE("the paper scene has front, side and top cameras framing the somersault") {
  const Scene s = LoadScene(testing::PaperScenePath());
  REQUIRE(s.cameras.size() == 3);
  CHECK(s.cameras[0].name == "front");
  CHECK(s.cameras[1].name == "side");
  CHECK(s.cameras[2].name == "top");
  CHECK(s.lighting.lights.size() == 2);
  const camera::CameraSet cams = SceneCameras(s);
  for (const camera::Camera& c : cams) {
    CHECK(c.width == 768);
    CHECK(c.height == 576);
  }
  // Every joint centre and tip of every asset motion, 5 cm out from it along
  // each axis (the solids' reach), lies inside every camera's image.
  const body::BodyModel& model = testing::Adult();
  for (const char* name : {"half_twisting_somersault", "star_jump", "piked_somersault"}) {
    const Motion motion = LoadMotion(testing::SourceDir() + "/assets/motions/" + name + ".csv", model);
    for (std::size_t f = 0; f < motion.poses.size(); ++f)
      for (const glm::dvec3& p : body::JointCentres(model, motion.poses[f]))
        for (const camera::Camera& c : cams)
          for (int axis = 0; axis < 3; ++axis)
            for (double sign : {-1.0, 1.0}) {
              glm::dvec3 q = p;
              q[axis] += sign * 0.05;
              const auto uv = camera::Project(c, q);
              INFO(name << " frame " << f << " camera " << c.name << " point " << q.x << " " << q.y << " " << q.z);
              REQUIRE(uv);
              CHECK(uv->x > 0);
              CHECK(uv->x < c.width - 1);
              CHECK(uv->y > 0);
              CHECK(uv->y < c.height - 1);
            }
  }
  // Front sees the subject's front (+x), side the right (-y), top from above
  // with the direction of travel (+x) up in the image.
  CHECK(cams[0].Centre().x > 5);
  CHECK(cams[1].Centre().y < -5);
  CHECK(cams[2].Centre().z > 5);
  const auto a = camera::Project(cams[2], {0.0, 0.0, 1.0}), b = camera::Project(cams[2], {1.0, 0.0, 1.0});
  CHECK(b->y < a->y);
}

TEST_CASE("hfov and focal give the same camera, and ScaledScene keeps the field of view") {
  const Scene s = ParseScene(kMinimal, "s.toml");
  CHECK(s.cameras[0].focal_px == 100);
  CHECK(s.lighting.lights.size() == 1);  // the default light
  std::string text = kMinimal;
  text.replace(text.find("focal = 100"), 11, "hfov = 43.60281897270362");  // 2 atan(40 / 100)
  CHECK(ParseScene(text, "s.toml").cameras[0].focal_px == Approx(100).epsilon(1e-12));
  const Scene half = ScaledScene(s, 0.5);
  CHECK(half.cameras[0].width == 40);
  CHECK(half.cameras[0].height == 30);
  CHECK(half.cameras[0].focal_px == 50);
  const engine::View v = SceneViews(half)[0];
  CHECK(v.cx == 19.5);
  CHECK(v.cy == 14.5);
  const camera::Camera full = SceneCameras(s)[0], small = SceneCameras(half)[0];
  const glm::dvec3 p(0.2, 0.3, 1.4);
  CHECK((camera::Project(small, p)->x + 0.5) * 2 == Approx(camera::Project(full, p)->x + 0.5));
}

TEST_CASE("scene errors are one line naming the file and the key") {
  const std::string m = kMinimal;
  CHECK_THAT(Error(m + "colour = 1\n"), Contains("s.toml: camera[0].colour: unknown key"));
  CHECK_THAT(Error("fov = 3\n" + m), Contains("s.toml: fov: unknown key"));
  CHECK_THAT(Error(""), Contains("s.toml: camera: at least one"));
  CHECK_THAT(Error(m + "hfov = 40\n"), Contains("camera[0].hfov: give exactly one"));
  CHECK_THAT(Error(m + m), Contains("camera[1].name: duplicate camera 'a'"));
  std::string bad = m;
  bad.replace(bad.find("width = 80"), 10, "width = -8");
  CHECK_THAT(Error(bad), Contains("camera[0].width: must be in 1..16384"));
  bad = m;
  bad.replace(bad.find("\"a\""), 3, "\"a/b\"");
  CHECK_THAT(Error(bad), Contains("camera[0].name:"));
  CHECK_THAT(Error(m + "[lighting]\n[[lighting.light]]\nintensity = 1\n"),
             Contains("s.toml: lighting.light[0].position: required"));
  CHECK_THAT(Error(m + "[lighting]\n[[lighting.light]]\nposition = [0, 0, 3]\ncolour = 1\n"),
             Contains("lighting.light[0].colour: unknown key"));
  CHECK_THAT(Error(m + "[background]\nlevel = 2\n"), Contains("s.toml: background.level: must be in [0, 1]"));
  CHECK_THAT(Error(m + "[background]\ngrey = 2\n"), Contains("background.grey: unknown key"));
  CHECK_THAT(Error(m + "[background]\ntexture_px = 1e6\n"), Contains("background.texture_px: must be <= 4096"));
  CHECK_THAT(Error(m + "[background]\nseed = 1e12\n"), Contains("background.seed: expected an integer"));
  bad = m;
  bad.replace(bad.find("width = 80"), 10, "width = 1e10");
  CHECK_THAT(Error(bad), Contains("camera[0].width: expected an integer"));
  CHECK_THAT(Error("[[camera]\n"), Contains("s.toml: line 1"));
  CHECK_THROWS_AS(LoadScene("/nonexistent/scene.toml"), InputError);
}

}  // namespace
}  // namespace ellitrack::synth
