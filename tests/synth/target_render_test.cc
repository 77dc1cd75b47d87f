#include "synth/target_render.h"

#include <chrono>

#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "body/kinematics.h"
#include "camera/camera.h"
#include "engine/cpu_engine.h"
#include "engine/synthetic_scene.h"
#include "synth/background.h"
#include "synth/target_body.h"
#include "synth_test_util.h"

namespace ellitrack::synth {
namespace {

TEST_CASE("with ellipsoids, the target renderer matches the engine's CPU twin pixel for pixel") {
  const body::BodyModel& model = testing::Adult();
  const Scene scene = testing::PaperScene(0.5);  // 384 x 288
  const std::vector<engine::View> views = SceneViews(scene);
  engine::CpuEngine cpu;
  cpu.SetScene(views, scene.lighting);
  const TargetBody ellipsoids = MakeTargetBody(model, {.capsule_fraction = 0, .perturbation = 0});
  for (int f : {0, 4}) {
    const body::Pose pose = testing::TestPose(f);
    const std::vector<engine::Render> renders = cpu.RenderViews(body::PoseEllipsoids(model, pose), ~std::uint64_t{0}, 0);
    const std::vector<Capsule> caps = PoseCapsules(model, ellipsoids, pose);
    for (std::size_t v = 0; v < views.size(); ++v) {
      cv::Mat mask;
      const cv::Mat mine = RenderTarget(caps, views[v], scene.lighting, cv::Mat(), &mask);
      const engine::Render& r = renders[v];
      int covered = 0, mask_differs = 0, colour_off = 0, max_diff = 0;
      for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * r.width + x;
          const bool engine_hit = r.segment[i] != 255, my_hit = mask.at<std::uint8_t>(y, x) != 255;
          covered += engine_hit ? 1 : 0;
          if (engine_hit != my_hit || (engine_hit && r.segment[i] != mask.at<std::uint8_t>(y, x))) {
            ++mask_differs;  // a silhouette pixel whose centre lies on an edge (float vs double)
            continue;
          }
          for (int c = 0; c < 3; ++c) {
            const int d = std::abs(int(r.model_rgb[3 * i + c]) - int(mine.at<cv::Vec3b>(y, x)[c]));
            max_diff = std::max(max_diff, d);
            colour_off += d > 1 ? 1 : 0;
          }
        }
      INFO("frame " << f << " view " << v << ": " << covered << " covered, " << mask_differs
                    << " mask pixels differ, max colour difference " << max_diff);
      CHECK(covered > 500);
      CHECK(mask_differs <= 3);
      CHECK(colour_off == 0);  // within 1/255 everywhere else
    }
  }
}

TEST_CASE("through a lens with distortion the renderer draws the image that undistorts to the pinhole's") {
  const body::BodyModel& model = testing::Adult();
  const Scene scene = testing::PaperScene(0.5);
  // A wide-angle camera (70 degrees, 384 x 288) 3 m away, aimed beside the
  // body so that it fills the outer part of the image, where a lens bends most.
  const engine::View pinhole = engine::synthetic::LookAtView({0.3, -3.0, 1.4}, {0.9, 0.0, 1.6}, 384, 288, 70.0);
  camera::Camera lens;
  lens.name = "wide";
  lens.width = pinhole.width, lens.height = pinhole.height;
  lens.fx = pinhole.fx, lens.fy = pinhole.fy, lens.cx = pinhole.cx, lens.cy = pinhole.cy;
  lens.cam_from_world = pinhole.cam_from_world;
  const std::vector<Capsule> caps = PoseCapsules(model, MakeTargetBody(model), testing::TestPose(2));
  cv::Mat pin_mask, lens_mask, flat_mask;
  const cv::Mat pin = RenderTarget(caps, pinhole, scene.lighting, cv::Mat(), &pin_mask);
  // Zero distortion through the map path: the pinhole image, but for
  // silhouette pixels whose centre lies on an edge (1 / fx vs a division).
  const cv::Mat flat =
      RenderTarget(caps, pinhole, scene.lighting, cv::Mat(), &flat_mask, camera::NormalisedCoordinateMap(lens));
  CHECK(cv::countNonZero(flat_mask != pin_mask) <= 3);
  // A wide-angle lens's barrel distortion (about 20 px at the image's corners).
  lens.distortion = {-0.25, 0.06, 0.002, -0.001, 0.0};
  REQUIRE(camera::DistortionMonotonic(lens));
  const cv::Mat distorted =
      RenderTarget(caps, pinhole, scene.lighting, cv::Mat(), &lens_mask, camera::NormalisedCoordinateMap(lens));
  CHECK_THROWS(RenderTarget(caps, pinhole, scene.lighting, cv::Mat(), nullptr, cv::Mat(10, 10, CV_64FC2)));
  // Where the body is, the distorted image is not the pinhole's ...
  const int body = cv::countNonZero(pin_mask != 255);
  REQUIRE(body > 1000);
  const int moved = cv::countNonZero(lens_mask != pin_mask);
  INFO(body << " body pixels; " << moved << " differ in the distorted image's mask");
  CHECK(moved > body / 20);
  // ... but undistorted as the tracker does (camera::UndistortImage), it is, up to
  // the interpolation: a pixel of it mixes the scene within about 2 px of
  // where the pinhole's pixel looks, so it differs from the pinhole's by no
  // more than the pinhole image's range over the 5 x 5 pixels around it.
  cv::Mat pin_grey, lo, hi;
  cv::cvtColor(pin, pin_grey, cv::COLOR_RGB2GRAY);
  cv::erode(pin_grey, lo, cv::Mat::ones(5, 5, CV_8U));
  cv::dilate(pin_grey, hi, cv::Mat::ones(5, 5, CV_8U));
  cv::Mat range = hi - lo;
  auto off = [&](const cv::Mat& image) {  // pixels further off the pinhole's than that (+ 3 levels of rounding)
    cv::Mat grey, diff;
    cv::cvtColor(image, grey, cv::COLOR_RGB2GRAY);
    cv::absdiff(grey, pin_grey, diff);
    return cv::countNonZero(diff > range + 3);
  };
  const int lens_off = off(camera::UndistortImage(lens, distorted));
  INFO(lens_off << " pixels further off than the interpolation explains");
  CHECK(lens_off == 0);
  // Undistorting the pinhole image instead (the wrong model for it) is far off.
  CHECK(off(camera::UndistortImage(lens, pin)) > body / 20);
}

TEST_CASE("the target renderer draws over the background and is fast enough at 768 x 576") {
  const body::BodyModel& model = testing::Adult();
  const Scene scene = testing::PaperScene(1.0);
  const std::vector<engine::View> views = SceneViews(scene);
  const std::vector<Capsule> caps = PoseCapsules(model, MakeTargetBody(model), testing::TestPose(1));
  const cv::Mat bg = BackgroundImage(scene.background, views[0].width, views[0].height, 0);
  const auto t0 = std::chrono::steady_clock::now();
  cv::Mat mask;
  std::vector<cv::Mat> images;
  for (const engine::View& v : views) images.push_back(RenderTarget(caps, v, scene.lighting, bg, &mask));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO("3 views at 768 x 576: " << seconds << " s");
  CHECK(seconds < 2.0);  // well under a second on the 2-core machine when idle
  // Outside the mask, the background exactly; inside, the lit body is brighter than it.
  double body_sum = 0, bg_sum = 0;
  int body_n = 0;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      const cv::Vec3b p = images[2].at<cv::Vec3b>(y, x), b = bg.at<cv::Vec3b>(y, x);
      if (mask.at<std::uint8_t>(y, x) == 255) {
        REQUIRE(p == b);
      } else {
        body_sum += p[0] + p[1] + p[2];
        bg_sum += b[0] + b[1] + b[2];
        ++body_n;
      }
    }
  CHECK(body_n > 1000);
  CHECK(body_sum > 1.5 * bg_sum);
  CHECK_THROWS(RenderTarget(caps, views[0], scene.lighting, cv::Mat(10, 10, CV_8UC3)));
}

}  // namespace
}  // namespace ellitrack::synth
