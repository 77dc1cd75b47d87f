#include "synth/target_body.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "body/kinematics.h"
#include "core/error.h"

namespace ellitrack::synth {

TargetBody MakeTargetBody(const body::BodyModel& model, const TargetOptions& options) {
  if (!(options.capsule_fraction >= 0) || !(options.max_half_length >= 0) || !(options.perturbation >= 0) ||
      !(options.perturbation < 0.5))
    throw InvalidArgument("target body: capsule_fraction and max_half_length must be >= 0, perturbation in [0, 0.5)");
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  TargetBody out;
  for (std::size_t s = 0; s < model.segments.size(); ++s)
    for (const body::Solid& solid : model.segments[s].solids) {
      const glm::dvec3 ax = solid.semi_axes;
      const int k_long = ax.x >= ax.y && ax.x >= ax.z ? 0 : (ax.y >= ax.z ? 1 : 2);
      // Cyclic permutation (det +1) putting the long axis last.
      const int i0 = (k_long + 1) % 3, i1 = (k_long + 2) % 3;
      const double a = ax[i0], b = ax[i1], c = ax[k_long], r = 0.5 * (a + b);
      const double h = std::clamp(options.capsule_fraction * (c / r - 1.0), 0.0, options.max_half_length);
      const double k = std::cbrt(2.0 * (h + 1.0) / (3.0 * h + 2.0));
      TargetSolid t;
      t.segment = static_cast<int>(s);
      t.centre = solid.centre;
      t.segment_from_local = glm::dmat3(solid.segment_from_solid[i0], solid.segment_from_solid[i1],
                                        solid.segment_from_solid[k_long]);
      t.scale = glm::dvec3(a * k, b * k, c * k / (h + 1.0));
      for (int i = 0; i < 3; ++i) t.scale[i] *= 1.0 + options.perturbation * unit(rng);
      t.half_length = h;
      t.colour = solid.colour;
      out.solids.push_back(t);
    }
  return out;
}

std::vector<Capsule> PoseCapsules(const body::BodyModel& model, const TargetBody& target, const body::Pose& pose) {
  const std::vector<Rigid3> world_from_segment = body::SegmentTransforms(model, pose);
  std::vector<Capsule> out;
  out.reserve(target.solids.size());
  for (const TargetSolid& t : target.solids) {
    const Rigid3& w = world_from_segment.at(static_cast<std::size_t>(t.segment));
    // local = diag(1/scale) * local_from_world_rotation * (x - centre_world), as MakeEllipsoid.
    const glm::dmat3 world_from_local = w.rotation * t.segment_from_local;
    const glm::dvec3 centre = w * t.centre;
    glm::dmat3 inv_scale(1.0);
    for (int i = 0; i < 3; ++i) inv_scale[i][i] = 1.0 / t.scale[i];
    Capsule c;
    c.linear = inv_scale * glm::transpose(world_from_local);
    c.offset = -(c.linear * centre);
    c.half_length = t.half_length;
    c.colour = t.colour;
    c.segment = static_cast<std::uint32_t>(t.segment);
    out.push_back(c);
  }
  return out;
}

double TargetSolidVolume(const TargetSolid& solid) {
  return M_PI * solid.scale.x * solid.scale.y * solid.scale.z * (2.0 * solid.half_length + 4.0 / 3.0);
}

}  // namespace ellitrack::synth
