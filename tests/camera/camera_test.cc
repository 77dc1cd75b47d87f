#include "camera/camera.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "synthetic.h"

using namespace ellitrack;
using namespace ellitrack::camera;

namespace {
Camera Distorted() {
  Camera c = testing::LookAt("c1", {3.0, -2.0, 1.5}, {0.0, 0.0, 1.0}, 1400.0);
  c.cx = 970.3;
  c.cy = 530.8;
  c.fy = 1410.0;
  c.distortion = {-0.12, 0.05, 0.001, -0.0007, 0.01};
  return c;
}
}  // namespace

TEST_CASE("Project agrees with cv::projectPoints including distortion") {
  const Camera c = Distorted();
  const auto pts = testing::ControlVolume(50);
  const auto cv_pix = ProjectAll(c, pts);
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto p = Project(c, {pts[i].x, pts[i].y, pts[i].z});
    REQUIRE(p.has_value());
    CHECK(p->x == Approx(cv_pix[i].x).margin(1e-9));
    CHECK(p->y == Approx(cv_pix[i].y).margin(1e-9));
  }
}

TEST_CASE("Points behind the camera do not project") {
  const Camera c = Distorted();
  const glm::dvec3 behind = c.Centre() + (c.Centre() - glm::dvec3(0, 0, 1));  // opposite the target
  CHECK_FALSE(Project(c, behind).has_value());
}

TEST_CASE("BackProject inverts Project") {
  const Camera c = Distorted();
  for (const auto& x : testing::ControlVolume(20, 3)) {
    const glm::dvec3 xw(x.x, x.y, x.z);
    const auto pix = Project(c, xw);
    REQUIRE(pix.has_value());
    const Ray ray = BackProject(c, *pix);
    const glm::dvec3 to_point = glm::normalize(xw - ray.origin);
    CHECK(glm::length(to_point - ray.direction) < 1e-7);
  }
}

TEST_CASE("Undistortion maps send a distorted pixel to its pinhole position") {
  Camera c = Distorted();
  c.width = 480;  // small image keeps the test fast
  c.height = 270;
  c.fx = c.fy = 350.0;
  c.cx = 240.2;
  c.cy = 134.6;
  const Camera pin = UndistortedPinhole(c);
  CHECK_FALSE(pin.HasDistortion());
  const UndistortionMaps maps = MakeUndistortionMaps(c);
  REQUIRE(maps.map_x.size() == cv::Size(480, 270));
  // For pixel (u, v) of the undistorted image, the map gives where to sample
  // the distorted image: projecting the same ray with distortion.
  for (int v = 20; v < 270; v += 60) {
    for (int u = 20; u < 480; u += 90) {
      const glm::dvec3 ray_cam((u - pin.cx) / pin.fx, (v - pin.cy) / pin.fy, 1.0);
      const glm::dvec3 xw = glm::transpose(c.cam_from_world.rotation) * (ray_cam - c.cam_from_world.translation);
      const auto distorted = Project(c, xw);
      REQUIRE(distorted.has_value());
      CHECK(maps.map_x.at<float>(v, u) == Approx(distorted->x).margin(2e-3));
      CHECK(maps.map_y.at<float>(v, u) == Approx(distorted->y).margin(2e-3));
    }
  }
}

TEST_CASE("The normalised-coordinate map holds the ray each distorted pixel records") {
  Camera c = Distorted();
  c.width = 320;  // a wide-angle lens on a small image: the corners are where 5 iterations fall short
  c.height = 180;
  c.fx = 210.0;
  c.fy = 212.0;
  c.cx = 163.4;
  c.cy = 86.9;
  REQUIRE(DistortionMonotonic(c));
  const cv::Mat map = NormalisedCoordinateMap(c);
  REQUIRE(map.type() == CV_64FC2);
  REQUIRE(map.size() == cv::Size(320, 180));
  double worst = 0.0;
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      const cv::Vec2d n = map.at<cv::Vec2d>(v, u);
      // The ray's world point at depth 1 projects back onto the pixel's centre.
      const glm::dvec3 xw = glm::transpose(c.cam_from_world.rotation) * (glm::dvec3(n[0], n[1], 1.0) - c.cam_from_world.translation);
      const auto p = Project(c, xw);
      REQUIRE(p.has_value());
      worst = std::max(worst, std::hypot(p->x - u, p->y - v));
    }
  CHECK(worst < 1e-6);
  const glm::dvec2 one = NormalisedFromPixel(c, {0.0, 0.0});  // the corner, one pixel at a time
  CHECK(one.x == Approx(map.at<cv::Vec2d>(0, 0)[0]).margin(1e-12));
  CHECK(one.y == Approx(map.at<cv::Vec2d>(0, 0)[1]).margin(1e-12));
}

TEST_CASE("ProjectSeen refuses a point beyond the lens's field of view that Project folds into the image") {
  Camera c = Distorted();
  c.width = 480;
  c.height = 270;
  c.fx = c.fy = 500.0;
  c.cx = 239.5;
  c.cy = 134.5;
  c.distortion = {-0.3, 0.0, 0.0, 0.0, 0.0};  // r (1 - 0.3 r^2) folds at r = 1.05
  const double fov = FieldOfViewRadius(c);
  CHECK(fov == Approx(0.621).margin(0.002));  // the corners' rays: r (1 - 0.3 r^2) = 0.55, their pinhole radius
  auto world = [&](double x, double y) {  // camera-frame point at depth 1, in world coordinates
    return glm::transpose(c.cam_from_world.rotation) * (glm::dvec3(x, y, 1.0) - c.cam_from_world.translation);
  };
  // 58 degrees off the axis: distorted radius 1.6 (1 - 0.3 x 2.56) = 0.37, inside the image.
  const auto folded = Project(c, world(1.6, 0.0));
  REQUIRE(folded.has_value());
  CHECK(folded->x > 0);
  CHECK(folded->x < c.width - 1);
  CHECK_FALSE(ProjectSeen(c, world(1.6, 0.0)).has_value());
  // Inside the field of view both agree; a pinhole sees every point in front.
  const auto seen = ProjectSeen(c, world(0.3, 0.1));
  REQUIRE(seen.has_value());
  CHECK(*seen == *Project(c, world(0.3, 0.1)));
  c.distortion = {};
  CHECK(ProjectSeen(c, world(1.6, 0.0)).has_value());
}

TEST_CASE("Validate rejects nonsense cameras with the field named") {
  Camera c = Distorted();
  REQUIRE_NOTHROW(Validate(c, "f.toml"));
  Camera bad = c;
  bad.fx = std::nan("");
  CHECK_THROWS_WITH(Validate(bad, "f.toml"), Catch::Contains("f.toml: c1.matrix"));
  bad = c;
  bad.cam_from_world.rotation[0][0] *= 1.1;
  CHECK_THROWS_WITH(Validate(bad, "f.toml"), Catch::Contains("not a rotation"));
  bad = c;
  bad.fy = 1e-300;  // positive, but not in pixels
  CHECK_THROWS_WITH(Validate(bad, "f.toml"), Catch::Contains("f.toml: c1.matrix: focal lengths below 1 pixel"));
  bad = c;
  bad.cam_from_world.translation = glm::dvec3(1e308);  // finite, but not metres
  CHECK_THROWS_WITH(Validate(bad, "f.toml"), Catch::Contains("f.toml: c1.translation: the camera is more than 1000 km"));
  bad = c;
  bad.width = 0;
  CHECK_THROWS_AS(Validate(bad, "f.toml"), InputError);
  CHECK_THROWS_WITH(ValidateSet({c, c}, "f.toml"), Catch::Contains("appears twice"));
}

TEST_CASE("Rodrigues conversions round-trip") {
  const glm::dvec3 r(0.3, -1.2, 0.7);
  const glm::dvec3 back = RodriguesFromRotation(RotationFromRodrigues(r));
  CHECK(glm::length(back - r) < 1e-12);
  CHECK(RotationAngleDeg(RotationFromRodrigues({0, 0, 0.1}), glm::dmat3(1.0)) == Approx(0.1 * 180 / M_PI));
}
