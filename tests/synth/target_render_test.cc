#include "synth/target_render.h"

#include <chrono>

#include <catch2/catch.hpp>

#include "body/kinematics.h"
#include "engine/cpu_engine.h"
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
