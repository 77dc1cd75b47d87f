// The target body's primitive: an elliptical capsule, with an exact ray
// intersection.
//
// Frames and units: world frame, metres, z up. The capsule's local frame is
// dimensionless: p = linear * x_world + offset (local_from_world). In it the
// solid is the set of points within distance 1 of the axis segment from
// (0, 0, -h) to (0, 0, +h): a unit-radius cylinder of half-length h capped by
// two unit half-balls. `linear` holds an anisotropic scale, so in the world
// the cross-section is an ellipse and the caps are half-ellipsoids. With
// h = 0 the capsule is exactly the ellipsoid with the same linear/offset
// (core/ellipsoid.h).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include <glm/glm.hpp>

#include "core/ellipsoid.h"

namespace ellitrack::synth {

struct Capsule {
  glm::dmat3 linear{1.0};     // local_from_world, linear part (1/m)
  glm::dvec3 offset{0.0};     // local_from_world, translation (dimensionless)
  double half_length = 0.0;   // h >= 0, local units
  glm::vec3 colour{0.5f};     // albedo, linear RGB in [0, 1]
  std::uint32_t segment = 0;  // body segment id
};

// Whether the world point x (m) lies in the capsule (boundary included).
bool Contains(const Capsule& c, const glm::dvec3& x_world);

// Nearest entry of the ray x(t) = origin + t * direction (world; direction of
// any length > 0) into the capsule: the smallest t > 0 on its surface, or
// nullopt when the ray misses it or starts inside it (a camera inside a
// solid sees nothing of it, as in the engine).
std::optional<double> IntersectRay(const Capsule& c, const glm::dvec3& origin, const glm::dvec3& direction);

// Outward normal (world, not normalised) at a world point on the surface.
glm::dvec3 NormalAt(const Capsule& c, const glm::dvec3& x_world);

// The two end ellipsoids (the unit balls at local z = -h and +h): the capsule
// is their convex hull, so its image lies in the union of their images.
std::array<Ellipsoid, 2> EndEllipsoids(const Capsule& c);

}  // namespace ellitrack::synth
