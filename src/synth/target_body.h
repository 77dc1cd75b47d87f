// The synthetic target body: the tracker's body model with every ellipsoid
// solid replaced by a differently shaped one, so that tracking synthetic
// video is not trivially exact (the paper rendered its targets from a NURBS
// body, not from the ellipsoid model it tracked).
//
// Shape rule, per solid with semi-axes sorted as c (the longest, the
// solid's long axis) and a, b (the cross-section), r = (a + b) / 2:
//   h = clamp(capsule_fraction * (c / r - 1), 0, max_half_length)
//   k = cbrt(2 (h + 1) / (3 h + 2))
// the solid becomes the elliptical capsule (synth/capsule.h) of half-length
// h (local units) along the long axis, with local-to-metre scales
//   (a k, b k, c k / (h + 1))
// i.e. the same cross-section shape and a length of 2 c k: the same volume as
// the ellipsoid, every dimension shrunk by k (k = 1 for h = 0; 0.95 for
// h = 0.5; 0.93 for h = 1) to pay for the fuller capsule. Then each of the
// three scales is multiplied by (1 + e), e uniform in [-perturbation,
// +perturbation], drawn from std::mt19937(seed) solid by solid in model
// order. Round solids (c <= r) stay ellipsoids (up to the perturbation).
//
// The skeleton is the model's: same segments, joints and joint centres, so
// the true pose and joint positions are those of the model. Colours are the
// model's solid colours. capsule_fraction = 0 and perturbation = 0 give the
// model's own ellipsoids.
//
// Frames and units: segment frames as in body/model.h; metres.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "body/model.h"
#include "synth/capsule.h"

namespace ellitrack::synth {

struct TargetOptions {
  double capsule_fraction = 0.5;  // >= 0; 0 keeps the ellipsoids' shape
  double max_half_length = 1.0;   // >= 0, local units
  double perturbation = 0.03;     // in [0, 0.5): relative change of each scale
  std::uint32_t seed = 1;
};

struct TargetSolid {
  int segment = 0;
  glm::dvec3 centre{0.0};                // segment frame, metres
  glm::dmat3 segment_from_local{1.0};    // orthonormal, det +1; column 2 = the long axis
  glm::dvec3 scale{0.1};                 // metres per local unit along local x, y, z
  double half_length = 0.0;              // h, local units
  glm::vec3 colour{0.5f};
};

struct TargetBody {
  std::vector<TargetSolid> solids;  // model solid order (body::SolidOffsets)
};

// Throws InvalidArgument for options out of range.
TargetBody MakeTargetBody(const body::BodyModel& model, const TargetOptions& options = {});

// The target's capsules in the world for `pose` (metres, degrees; body::Pose).
std::vector<Capsule> PoseCapsules(const body::BodyModel& model, const TargetBody& target, const body::Pose& pose);

// Volume of one target solid, m^3.
double TargetSolidVolume(const TargetSolid& solid);

}  // namespace ellitrack::synth
