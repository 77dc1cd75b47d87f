#include "camera/calib_toml.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "core/error.h"
#include "synthetic.h"
#include "temp_dir.h"

using namespace ellitrack;
using namespace ellitrack::camera;

namespace {
CameraSet TwoCameras() {
  Camera a = testing::LookAt("cam_01", {3.1, -2.2, 1.7}, {0, 0, 1}, 1512.25);
  a.fy = 1509.5;
  a.cx = 955.125;
  a.distortion = {-0.1, 0.02, 0.001, -0.002, 0.0};
  Camera b = testing::LookAt("side view", {-2.5, 2.0, 2.2}, {0, 0.1, 1}, 1111.0, 1280, 720);
  b.distortion = {0.05, -0.01, 0.0, 0.0, 0.003};
  return {a, b};
}

void RequireEqual(const Camera& a, const Camera& b) {
  CHECK(a.name == b.name);
  CHECK(a.width == b.width);
  CHECK(a.height == b.height);
  CHECK(a.fx == b.fx);
  CHECK(a.fy == b.fy);
  CHECK(a.cx == b.cx);
  CHECK(a.cy == b.cy);
  for (size_t i = 0; i < 5; ++i) CHECK(a.distortion[i] == b.distortion[i]);
  CHECK(RotationAngleDeg(a.cam_from_world.rotation, b.cam_from_world.rotation) < 1e-9);
  CHECK(glm::length(a.cam_from_world.translation - b.cam_from_world.translation) < 1e-12);
}

std::string Write(const testing::TempDir& dir, const std::string& text) {
  std::ofstream(dir.File("c.toml")) << text;
  return dir.File("c.toml");
}

const char* kPose2SimStyle = R"([cam_01]
name = "cam_01"
size = [ 1088.0, 1920.0]
matrix = [ [ 1681.2, 0.0, 533.0], [ 0.0, 1681.1, 948.1], [ 0.0, 0.0, 1.0]]
distortions = [ -0.046, 0.14, 0.0006, 0.0007]
rotation = [ 1.5, -0.3, 0.2]
translation = [ 0.5, 1.2, 3.1]
fisheye = false

[metadata]
adjusted = false
error = 0.0
)";
}  // namespace

TEST_CASE("Calib.toml round-trips every field") {
  testing::TempDir dir;
  const CameraSet cams = TwoCameras();
  WriteCalibToml(dir.File("Calib.toml"), cams);
  const CameraSet back = ReadCalibToml(dir.File("Calib.toml"));
  REQUIRE(back.size() == 2);
  // Tables come back in key order.
  RequireEqual(back[0], cams[0]);
  RequireEqual(back[1], cams[1]);
}

TEST_CASE("A Pose2Sim-style Calib.toml is read as written") {
  testing::TempDir dir;
  const CameraSet cams = ReadCalibToml(Write(dir, kPose2SimStyle));
  REQUIRE(cams.size() == 1);
  CHECK(cams[0].width == 1088);
  CHECK(cams[0].height == 1920);
  CHECK(cams[0].cx == 533.0);
  CHECK(cams[0].distortion[3] == 0.0007);
  CHECK(cams[0].distortion[4] == 0.0);
  CHECK(glm::length(RodriguesFromRotation(cams[0].cam_from_world.rotation) - glm::dvec3(1.5, -0.3, 0.2)) < 1e-12);
  CHECK(cams[0].cam_from_world.translation.z == 3.1);
}

TEST_CASE("Malformed Calib.toml files are one-line errors naming the field") {
  testing::TempDir dir;
  std::string text = kPose2SimStyle;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return Write(dir, t);
  };
  CHECK_THROWS_WITH(ReadCalibToml(with("translation = [ 0.5, 1.2, 3.1]", "")),
                    Catch::Contains("c.toml: cam_01.translation: missing"));
  CHECK_THROWS_WITH(ReadCalibToml(with("[ 0.5, 1.2, 3.1]", "[ 0.5, nan, 3.1]")), Catch::Contains("not finite"));
  CHECK_THROWS_WITH(ReadCalibToml(with("-0.046, 0.14, 0.0006, 0.0007", "-0.046, 0.14")),
                    Catch::Contains("cam_01.distortions: expected 4 to 5 values, got 2"));
  CHECK_THROWS_WITH(ReadCalibToml(with("[ 1681.2, 0.0, 533.0]", "[ 1681.2, 2.0, 533.0]")), Catch::Contains("skew"));
  CHECK_THROWS_WITH(ReadCalibToml(with("fisheye = false", "fisheye = true")), Catch::Contains("fisheye"));
  CHECK_THROWS_WITH(ReadCalibToml(with("fisheye = false", "fisheye = \"true\"")),
                    Catch::Contains("c.toml: cam_01.fisheye: must be true or false"));
  CHECK_THROWS_WITH(ReadCalibToml(with("name = \"cam_01\"", "name = 5")), Catch::Contains("c.toml: cam_01.name: must be a string"));
  CHECK_THROWS_WITH(ReadCalibToml(with("[metadata]", "[metadata")), Catch::Contains("c.toml: line 10"));
  CHECK_THROWS_WITH(ReadCalibToml(with("[ 1088.0, 1920.0]", "[ 1e12, 1920.0]")),
                    Catch::Contains("cam_01.size: must be 1 .. 65536 pixels each"));
  CHECK_THROWS_WITH(ReadCalibToml(with("fisheye = false", "fishey = false")),
                    Catch::Contains("c.toml: cam_01.fishey: unknown key"));
  CHECK_THROWS_WITH(ReadCalibToml(with("fisheye = false", "distortion_k3 = 0.5")),
                    Catch::Contains("c.toml: cam_01.distortion_k3: unknown key"));
  CHECK_THROWS_WITH(ReadCalibToml(dir.File("absent.toml")), dir.File("absent.toml") + ": no such calibration file");
}
