#include "synth/scene.h"

#include <catch2/catch.hpp>
#include <glm/gtc/matrix_access.hpp>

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
  // each axis (the solids' reach), lies inside every camera's image, also
  // through the lenses of lenses.toml (the same rig, distorted).
  const body::BodyModel& model = testing::Adult();
  const camera::CameraSet lens_cams = SceneCameras(LoadScene(testing::SourceDir() + "/assets/scenes/lenses.toml"));
  REQUIRE(lens_cams.size() == 3);
  for (const camera::Camera& c : lens_cams) CHECK(c.HasDistortion());
  for (const char* name : {"half_twisting_somersault", "star_jump", "piked_somersault"}) {
    const Motion motion = LoadMotion(testing::SourceDir() + "/assets/motions/" + name + ".csv", model);
    for (std::size_t f = 0; f < motion.poses.size(); ++f)
      for (const glm::dvec3& p : body::JointCentres(model, motion.poses[f]))
        for (const camera::CameraSet* set : {&cams, &lens_cams})
          for (const camera::Camera& c : *set)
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

TEST_CASE("a camera may have non-square pixels, an off-centre principal point, roll and lens distortion") {
  const std::string lens = std::string(kMinimal) +
                           "aspect = 1.02\nprincipal_point = [41.5, 27.0]\nroll = 10\n"
                           "distortion = [-0.12, 0.05, 0.001, -0.002, 0.01]\n";
  const Scene s = ParseScene(lens, "s.toml");
  const camera::Camera plain = SceneCameras(ParseScene(kMinimal, "s.toml"))[0], c = SceneCameras(s)[0];
  CHECK(plain.cx == 39.5);
  CHECK_FALSE(plain.HasDistortion());
  CHECK(c.fx == 100);
  CHECK(c.fy == Approx(102));
  CHECK(c.cx == 41.5);
  CHECK(c.cy == 27.0);
  CHECK(c.distortion == std::array<double, 5>{-0.12, 0.05, 0.001, -0.002, 0.01});
  CHECK(c.Centre().x == Approx(plain.Centre().x));
  CHECK(glm::length(c.Centre() - plain.Centre()) < 1e-12);
  // The roll turns the camera about its optical axis: the axis stays, and
  // the aimed camera's x axis is the rolled one's (cos 10, -sin 10) in image
  // terms, so a point to the camera's right moves up in the image.
  const glm::dvec3 axis_plain = glm::row(plain.cam_from_world.rotation, 2), axis = glm::row(c.cam_from_world.rotation, 2);
  CHECK(glm::length(axis - axis_plain) < 1e-12);
  const glm::dvec3 right = plain.Centre() + 5.0 * axis_plain + 0.5 * glm::row(plain.cam_from_world.rotation, 0);
  const glm::dvec3 in_rolled = c.cam_from_world * right;
  CHECK(in_rolled.x == Approx(0.5 * std::cos(glm::radians(10.0))));
  CHECK(in_rolled.y == Approx(-0.5 * std::sin(glm::radians(10.0))));
  // The views are the undistorted pinholes of the same cameras.
  const engine::View v = SceneViews(s)[0];
  CHECK(v.fy == c.fy);
  CHECK(v.cx == c.cx);
  CHECK(v.cam_from_world.rotation == c.cam_from_world.rotation);
  // Scaling moves the principal point with the pixel grid and keeps the distortion.
  const camera::Camera half = SceneCameras(ScaledScene(s, 0.5))[0];
  CHECK(half.cx == 20.5);
  CHECK(half.cy == 13.25);
  CHECK(half.fy == Approx(51));
  CHECK(half.distortion == c.distortion);
  const glm::dvec3 p(0.2, 0.3, 1.4);
  CHECK((camera::Project(half, p)->x + 0.5) * 2 == Approx(camera::Project(c, p)->x + 0.5));
  CHECK((camera::Project(half, p)->y + 0.5) * 2 == Approx(camera::Project(c, p)->y + 0.5));

  const std::string m = kMinimal;
  CHECK_THAT(Error(m + "aspect = 3\n"), Contains("s.toml: camera[0].aspect: must be in [0.5, 2]"));
  CHECK_THAT(Error(m + "principal_point = [80, 30]\n"), Contains("camera[0].principal_point: must lie inside the image"));
  CHECK_THAT(Error(m + "principal_point = [40]\n"), Contains("camera[0].principal_point: expected [cx, cy]"));
  CHECK_THAT(Error(m + "roll = 200\n"), Contains("camera[0].roll: must be in [-180, 180]"));
  CHECK_THAT(Error(m + "distortion = [0.1, 0.0]\n"), Contains("camera[0].distortion: expected [k1, k2, p1, p2, k3]"));
  CHECK_THAT(Error(m + "distortion = [-5, 0, 0, 0, 0]\n"), Contains("camera[0].distortion: folds the image"));
  CHECK_THAT(Error(m + "distortion = [nan, 0, 0, 0, 0]\n"), Contains("camera[0].distortion: must hold finite numbers"));
  // Monotonic over the pinhole's corners, but a barrel this strong never
  // reaches the image's corners from inside: no ray for them.
  CHECK_THAT(Error(m + "distortion = [-1.2, 0, 0, 0, 0]\n"), Contains("camera[0].distortion: cannot be inverted"));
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
