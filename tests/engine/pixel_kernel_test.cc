// The per-pixel kernel's depth comparison (pixel_kernel.h, the CPU twin of
// shaders/include/raycast.glsl): hits compare as fractions, without dividing.
#include "engine/pixel_kernel.h"

#include <random>

#include <catch2/catch.hpp>

namespace ellitrack::engine::kernel {
namespace {

TEST_CASE("Nearer orders depths as their quotients do, away from ties", "[engine][kernel]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> depth(0.05f, 20.0f), den(1e-3f, 1e3f);
  int compared = 0;
  for (int i = 0; i < 100000; ++i) {
    const float da = den(rng), db = den(rng);
    const DepthFraction a{depth(rng) * da, da}, b{depth(rng) * db, db};
    const float sa = Depth(a), sb = Depth(b);
    if (std::abs(sa - sb) < 1e-5f * sb) continue;  // a tie to rounding: either answer is right
    ++compared;
    REQUIRE(Nearer(a, b) == (sa < sb));
  }
  CHECK(compared > 99000);
}

TEST_CASE("Nearer: nothing behind the camera or with a non-positive den is a hit", "[engine][kernel]") {
  const DepthFraction front{2.0f, 1.0f};
  CHECK(Nearer(front, kNoDepth));  // any depth in front beats no hit
  CHECK_FALSE(Nearer(DepthFraction{-1.0f, 1.0f}, kNoDepth));  // behind the camera
  CHECK_FALSE(Nearer(DepthFraction{0.0f, 1.0f}, kNoDepth));
  CHECK_FALSE(Nearer(DepthFraction{1.0f, 0.0f}, kNoDepth));   // degenerate
  CHECK_FALSE(Nearer(DepthFraction{1.0f, -1.0f}, kNoDepth));
  CHECK_FALSE(Nearer(DepthFraction{-1.0f, -1.0f}, front));    // positive quotient, but never a hit
  CHECK(Depth(front) == 2.0f);
}

TEST_CASE("NormalisedColour: components over their sum, grey for black", "[engine][kernel]") {
  const glm::vec3 n = NormalisedColour({0.2f, 0.4f, 0.6f});
  CHECK(n.r == Approx(1.0 / 6.0).epsilon(1e-6));
  CHECK(n.g == Approx(2.0 / 6.0).epsilon(1e-6));
  CHECK(n.b == Approx(3.0 / 6.0).epsilon(1e-6));
  CHECK(NormalisedColour({0, 0, 0}) == glm::vec3(1.0f / 3.0f));
}

}  // namespace
}  // namespace ellitrack::engine::kernel
