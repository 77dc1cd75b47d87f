#include "synth/background.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "synth/sensor.h"

namespace ellitrack::synth {

cv::Mat BackgroundImage(const Background& background, int width, int height, std::uint32_t camera) {
  const double cell = std::max(background.texture_px, 1.0);
  const int gw = static_cast<int>(std::ceil(width / cell)) + 4, gh = static_cast<int>(std::ceil(height / cell)) + 4;
  std::mt19937 rng(MixSeed(background.seed, 0, camera));
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  cv::Mat grid(gh, gw, CV_32FC1);
  for (int y = 0; y < gh; ++y)
    for (int x = 0; x < gw; ++x) grid.at<float>(y, x) = unit(rng);
  cv::Mat smooth;
  cv::resize(grid, smooth, cv::Size(static_cast<int>(std::lround(gw * cell)), static_cast<int>(std::lround(gh * cell))),
             0, 0, cv::INTER_CUBIC);
  const cv::Mat crop = smooth(cv::Rect(static_cast<int>(2 * cell), static_cast<int>(2 * cell), width, height));
  cv::Mat out(height, width, CV_8UC3);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const double n = std::clamp(static_cast<double>(crop.at<float>(v, u)), -1.0, 1.0);
      const auto g = cv::saturate_cast<std::uint8_t>(std::lround(255.0 * (background.level + background.texture * n)));
      out.at<cv::Vec3b>(v, u) = cv::Vec3b(g, g, g);
    }
  return out;
}

}  // namespace ellitrack::synth
