#include "synth/sensor.h"

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace ellitrack::synth {

cv::Mat ApplySensor(const cv::Mat& image, const SensorOptions& options, std::uint32_t seed) {
  if (image.type() != CV_8UC3) throw InvalidArgument("ApplySensor: expected a CV_8UC3 image");
  if (!(options.blur_px >= 0) || !std::isfinite(options.blur_px) || !(options.noise_sigma >= 0) ||
      !std::isfinite(options.noise_sigma))
    throw InvalidArgument("ApplySensor: blur and noise must be finite and >= 0");
  cv::Mat out;
  if (options.blur_px > 0) {
    const int half = static_cast<int>(std::ceil(3.0 * options.blur_px));
    cv::GaussianBlur(image, out, cv::Size(2 * half + 1, 2 * half + 1), options.blur_px, options.blur_px,
                     cv::BORDER_REFLECT_101);
  } else {
    out = image.clone();
  }
  if (options.noise_sigma > 0) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, options.noise_sigma);
    for (int v = 0; v < out.rows; ++v) {
      std::uint8_t* p = out.ptr<std::uint8_t>(v);
      for (int i = 0; i < out.cols * 3; ++i)
        p[i] = cv::saturate_cast<std::uint8_t>(std::lround(p[i] + noise(rng)));
    }
  }
  return out;
}

std::uint32_t MixSeed(std::uint32_t seed, std::uint32_t frame, std::uint32_t camera) {
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) ^ (static_cast<std::uint64_t>(frame) << 8) ^ camera;
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<std::uint32_t>(z ^ (z >> 32));
}

}  // namespace ellitrack::synth
