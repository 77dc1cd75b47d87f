// The empty scene behind the synthetic body: a dim, low-contrast, smooth
// grey texture, static over the sequence (the tracker scores "model over
// background" against it, so it must not change and should be darker than
// the lit body).
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "synth/scene.h"

namespace ellitrack::synth {

// RGB8 width x height: grey level * 255 + texture * 255 * n(u, v), n a smooth
// value noise in [-1, 1] (uniform values on a grid of texture_px pixels,
// interpolated bicubically, from std::mt19937(MixSeed(seed, 0, camera))),
// rounded and clamped. Deterministic.
cv::Mat BackgroundImage(const Background& background, int width, int height, std::uint32_t camera);

}  // namespace ellitrack::synth
