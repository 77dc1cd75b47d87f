// Shared fixtures for the engine tests: one Vulkan context per test binary
// (validation on when ELLITRACK_VALIDATION=1, as ctest sets it), and small
// random scenes from engine/synthetic_scene.h.
#pragma once

#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>

#include "engine/context.h"
#include "engine/cpu_engine.h"
#include "engine/frame_images.h"
#include "engine/synthetic_scene.h"

namespace ellitrack::engine::testing {

inline VulkanContext& TestContext() {
  static VulkanContext context;
  return context;
}

// Fails the current test if the validation layer said anything.
inline void RequireNoValidationMessages() {
  const auto messages = TestContext().TakeValidationMessages();
  for (const auto& m : messages) UNSCOPED_INFO("validation: " << m);
  REQUIRE(messages.empty());
}

inline cv::Mat ToMat(const std::vector<std::uint8_t>& rgb, int width, int height) {
  return cv::Mat(height, width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data())).clone();
}

struct TestScene {
  std::vector<View> views;
  Lighting lighting;
  std::vector<Ellipsoid> truth;  // the pose the targets were rendered from
  std::vector<cv::Mat> targets, backgrounds;
};

// `num_ellipsoids` random ellipsoids around (0, 0, 1) m seen by cameras on a
// ring (synthetic::RingOfViews) of the given sizes (width, height in pixels;
// each view's principal point at its image centre, the same focal length);
// targets are the truth rendered by the CPU twin over a noisy background,
// plus noise.
inline TestScene MakeTestScene(std::uint32_t seed, const std::vector<std::pair<int, int>>& sizes,
                               int num_ellipsoids = 12) {
  std::mt19937 rng(seed);
  TestScene s;
  const glm::dvec3 centre(0.0, 0.0, 1.0);
  s.views = synthetic::RingOfViews(static_cast<int>(sizes.size()), centre, 4.0, 0.8, sizes[0].first,
                                   sizes[0].second, 40.0);
  for (std::size_t v = 0; v < sizes.size(); ++v) {
    View& view = s.views[v];
    view.width = sizes[v].first, view.height = sizes[v].second;
    view.cx = 0.5 * (view.width - 1), view.cy = 0.5 * (view.height - 1);
  }
  s.lighting = synthetic::TwoSpotLights(centre);
  s.truth = synthetic::RandomEllipsoids(rng, num_ellipsoids, centre, 0.35, 0.05, 0.25);
  for (const View& view : s.views)
    s.backgrounds.push_back(
        ToMat(synthetic::NoiseImage(rng, view.width, view.height, 10, 90), view.width, view.height));
  CpuEngine cpu;
  cpu.SetScene(s.views, s.lighting);
  cpu.SetImages(std::make_shared<FrameImages>(s.views, s.backgrounds, s.backgrounds));  // model over background
  const auto renders = cpu.RenderViews(s.truth, ~std::uint64_t{0}, 0);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (std::size_t v = 0; v < s.views.size(); ++v) {
    cv::Mat t = ToMat(renders[v].model_rgb, s.views[v].width, s.views[v].height);
    for (auto it = t.begin<cv::Vec3b>(); it != t.end<cv::Vec3b>(); ++it)
      for (int c = 0; c < 3; ++c) (*it)[c] = cv::saturate_cast<std::uint8_t>((*it)[c] + noise(rng));
    s.targets.push_back(t);
  }
  return s;
}

// `num_views` cameras of width x height.
inline TestScene MakeTestScene(std::uint32_t seed, int num_views = 3, int width = 160, int height = 120,
                               int num_ellipsoids = 12) {
  return MakeTestScene(seed, std::vector<std::pair<int, int>>(static_cast<std::size_t>(num_views), {width, height}),
                       num_ellipsoids);
}

// `n` candidates: the truth and n - 1 perturbations of it, candidate-major.
inline std::vector<Ellipsoid> MakeCandidates(std::uint32_t seed, const std::vector<Ellipsoid>& truth, int n,
                                             double translate = 0.05, double rotate_deg = 10.0) {
  std::mt19937 rng(seed);
  std::vector<Ellipsoid> out = truth;
  for (int c = 1; c < n; ++c) {
    const auto p = synthetic::Perturb(rng, truth, translate, rotate_deg);
    out.insert(out.end(), p.begin(), p.end());
  }
  return out;
}

}  // namespace ellitrack::engine::testing
