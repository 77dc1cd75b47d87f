#include "synth/capsule.h"

#include <algorithm>
#include <cmath>

namespace ellitrack::synth {

namespace {

glm::dvec3 Local(const Capsule& c, const glm::dvec3& x) { return c.linear * x + c.offset; }

// Nearest point of the axis segment to local point p.
glm::dvec3 AxisPoint(const Capsule& c, const glm::dvec3& p) {
  return {0.0, 0.0, std::clamp(p.z, -c.half_length, c.half_length)};
}

// Entry t of the ray o + t d into the unit ball at `centre`, when > 0.
std::optional<double> BallEntry(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& centre) {
  const glm::dvec3 oc = o - centre;
  const double a = glm::dot(d, d), b = glm::dot(oc, d), k = glm::dot(oc, oc) - 1.0;
  const double disc = b * b - a * k;
  if (disc < 0) return std::nullopt;
  const double t = (-b - std::sqrt(disc)) / a;
  return t > 0 ? std::optional<double>(t) : std::nullopt;
}

}  // namespace

bool Contains(const Capsule& c, const glm::dvec3& x_world) {
  const glm::dvec3 p = Local(c, x_world);
  const glm::dvec3 r = p - AxisPoint(c, p);
  return glm::dot(r, r) <= 1.0;
}

std::optional<double> IntersectRay(const Capsule& c, const glm::dvec3& origin, const glm::dvec3& direction) {
  if (Contains(c, origin)) return std::nullopt;
  const glm::dvec3 o = Local(c, origin), d = c.linear * direction;
  // The capsule is the union of the finite cylinder and the two balls; for a
  // ray from outside, its entry is the earliest entry into any of them. A ray
  // entering the finite cylinder through a flat end has entered the ball
  // there first, so only the cylinder's side (|z| <= h) needs testing.
  std::optional<double> best;
  const auto take = [&](std::optional<double> t) {
    if (t && (!best || *t < *best)) best = t;
  };
  const double a = d.x * d.x + d.y * d.y;
  if (a > 0) {
    const double b = o.x * d.x + o.y * d.y, k = o.x * o.x + o.y * o.y - 1.0;
    const double disc = b * b - a * k;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / a;
      if (t > 0 && std::abs(o.z + t * d.z) <= c.half_length) take(t);
    }
  }
  take(BallEntry(o, d, {0.0, 0.0, c.half_length}));
  if (c.half_length > 0) take(BallEntry(o, d, {0.0, 0.0, -c.half_length}));
  return best;
}

glm::dvec3 NormalAt(const Capsule& c, const glm::dvec3& x_world) {
  const glm::dvec3 p = Local(c, x_world);
  // Gradient of |p - axis point|^2 / 2 in world coordinates.
  return glm::transpose(c.linear) * (p - AxisPoint(c, p));
}

std::array<Ellipsoid, 2> EndEllipsoids(const Capsule& c) {
  std::array<Ellipsoid, 2> out;
  for (int i = 0; i < 2; ++i) {
    out[static_cast<std::size_t>(i)].linear = c.linear;
    out[static_cast<std::size_t>(i)].offset = c.offset - glm::dvec3(0.0, 0.0, i == 0 ? -c.half_length : c.half_length);
    out[static_cast<std::size_t>(i)].colour = c.colour;
    out[static_cast<std::size_t>(i)].segment = c.segment;
  }
  return out;
}

}  // namespace ellitrack::synth
