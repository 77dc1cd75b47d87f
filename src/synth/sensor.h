// The camera "sensor" of the synthetic video: optical blur then pixel noise.
// Images: cv::Mat CV_8UC3 (any channel order; channels are treated alike).
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

namespace ellitrack::synth {

struct SensorOptions {
  double blur_px = 0.0;      // Gaussian blur sigma, pixels (0: none); kernel 2*ceil(3 sigma)+1, reflected borders
  double noise_sigma = 0.0;  // additive Gaussian noise sigma, grey levels of 255 (0: none)
};

// Blur (cv::GaussianBlur), then add independent N(0, noise_sigma) noise to
// every pixel and channel, drawn in row-major order from std::mt19937(seed),
// rounded and saturated to [0, 255]. Deterministic for a given seed.
// Throws InvalidArgument for a negative or non-finite option or a non-CV_8UC3 image.
cv::Mat ApplySensor(const cv::Mat& image, const SensorOptions& options, std::uint32_t seed);

// A seed for (base seed, frame, camera) so that any frame can be made alone
// and still be identical (a splitmix64-style mix).
std::uint32_t MixSeed(std::uint32_t seed, std::uint32_t frame, std::uint32_t camera);

}  // namespace ellitrack::synth
