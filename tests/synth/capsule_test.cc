#include "synth/capsule.h"

#include <random>

#include <catch2/catch.hpp>

namespace ellitrack::synth {
namespace {

glm::dmat3 RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const glm::dvec3 a = glm::normalize(glm::dvec3(n(rng), n(rng), n(rng)));
  glm::dvec3 b = glm::normalize(glm::cross(a, glm::dvec3(n(rng), n(rng), n(rng))));
  return glm::dmat3(a, b, glm::cross(a, b));
}

Capsule RandomCapsule(std::mt19937& rng, double h) {
  std::uniform_real_distribution<double> u(0.05, 0.3);
  glm::dmat3 inv_scale(1.0);
  for (int i = 0; i < 3; ++i) inv_scale[i][i] = 1.0 / u(rng);
  const glm::dmat3 world_from_local = RandomRotation(rng);
  const glm::dvec3 centre(u(rng), u(rng), 1.0 + u(rng));
  Capsule c;
  c.linear = inv_scale * glm::transpose(world_from_local);
  c.offset = -(c.linear * centre);
  c.half_length = h;
  return c;
}

TEST_CASE("capsule ray intersection agrees with brute-force sampling along the ray") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Capsule c = RandomCapsule(rng, trial % 4 == 0 ? 0.0 : 1.5 * (u(rng) + 1.0));
    const glm::dvec3 origin(3.0, 0.5 * u(rng), 1.2 + 0.5 * u(rng));
    const glm::dvec3 target(0.15 + 0.4 * u(rng), 0.15 + 0.4 * u(rng), 1.15 + 0.5 * u(rng));
    const glm::dvec3 dir = (target - origin) * 0.37;  // any length
    const std::optional<double> t = IntersectRay(c, origin, dir);
    // First inside sample with a step of 1e-4 of the ray parameter.
    std::optional<double> first;
    const double step = 1e-4;
    for (double s = 0; s < 30.0; s += step)
      if (Contains(c, origin + s * dir)) {
        first = s;
        break;
      }
    INFO("trial " << trial);
    REQUIRE(t.has_value() == first.has_value());
    if (!t) {
      ++misses;
      continue;
    }
    ++hits;
    CHECK(*t <= *first + 1e-9);
    CHECK(*t > *first - step - 1e-9);
    // The hit is on the surface and the normal points out of the solid.
    const glm::dvec3 x = origin + *t * dir;
    const glm::dvec3 n = glm::normalize(NormalAt(c, x));
    CHECK(Contains(c, x - 1e-6 * n));
    CHECK_FALSE(Contains(c, x + 1e-6 * n));
    CHECK(glm::dot(n, dir) < 0);
  }
  CHECK(hits > 50);
  CHECK(misses > 20);
}

TEST_CASE("a ray from inside the capsule sees nothing, and h = 0 is the ellipsoid") {
  std::mt19937 rng(4);
  const Capsule c = RandomCapsule(rng, 0.0);
  const glm::dvec3 centre = -(glm::inverse(c.linear) * c.offset);
  CHECK_FALSE(IntersectRay(c, centre, {1.0, 0.0, 0.0}).has_value());
  const Ellipsoid e = EndEllipsoids(c)[0];
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (int i = 0; i < 1000; ++i) {
    const glm::dvec3 x = centre + glm::dvec3(u(rng), u(rng), u(rng));
    const glm::dvec3 p = e.linear * x + e.offset;
    CHECK(Contains(c, x) == (glm::dot(p, p) <= 1.0));
  }
  // The end ellipsoids of a long capsule lie at local z = -h and +h.
  const Capsule l = RandomCapsule(rng, 2.0);
  const auto ends = EndEllipsoids(l);
  const glm::dvec3 top_centre = -(glm::inverse(ends[1].linear) * ends[1].offset);
  const glm::dvec3 p = l.linear * top_centre + l.offset;
  CHECK(p.z == Approx(2.0));
  CHECK(std::abs(p.x) < 1e-9);
}

}  // namespace
}  // namespace ellitrack::synth
