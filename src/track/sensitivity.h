// How much the images determine each DoF at a pose: the rise of the score
// when one DoF alone moves a little away from it.
//
// For each listed DoF the pose moved by +step and by -step (metres for
// root_x/y/z, degrees for every angle) is scored, every move in one batch
// (Objective::Evaluate with the pose as the reference). The sensitivity is
// the mean rise over the moves that fit inside the DoF's limits:
//   (f(pose + step) + f(pose - step)) / 2 - f(pose),
// one side alone when the other would cross a limit. Units: the
// objective's score units (optimiser.h; their scale depends on the image
// size, the views and the weights) per move of `step`.
//
// Read it as "how much worse the images say a pose `step` away is": near
// zero, the images do not determine the DoF here (e.g. a straight limb's
// rotation about its own axis) and its value is the search's guess; large
// values are DoF the images fix. Negative: a move of `step` scores better,
// so the pose is not a minimum along that DoF (the search stopped short at
// its own, other step sizes). At a quadratic minimum sum_i w_i (x_i - c_i)^2
// it is w_i step^2.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "body/model.h"
#include "track/optimiser.h"

namespace ellitrack::track {

struct SensitivityOptions {
  double step_m = 0.01;   // move of root_x/y/z, metres (> 0)
  double step_deg = 1.0;  // move of every angle, degrees (> 0)
};

// Sensitivity (above) of every DoF in `dofs` at `pose` (within the limits),
// whose score `score` the caller knows, rendering `segments` at pyramid
// `level`. Returns one value per model DoF: NaN for DoF not listed and for
// listed ones that cannot move by a whole step either way. One Evaluate
// call (none when nothing can move). Throws InvalidArgument for a pose of
// the wrong size, a DoF index out of range or a step <= 0.
std::vector<double> DofSensitivity(Objective& objective, const body::Pose& pose, double score, std::uint64_t segments,
                                   int level, std::span<const int> dofs, const SensitivityOptions& options = {});

}  // namespace ellitrack::track
