// The root search: the pelvis's six DoF searched jointly as composed aimed
// moves, after the refinement.
//
// The refinements move one DoF, one isolated or aimed direction, or a pair
// of plain DoF at a time. The pelvis's error is often a combination of them:
// e.g. root_x, root_z and root_somersault at once, each limb re-aimed
// (AimedMoves, track/moves.h) so that the knees, feet, hands and head stay
// where they are. Each alone scores worse; together they score better. On
// the tracking model rendered as its own target the truth scored 213-513
// units below the refined poses, and this search took the pelvis's RMS error
// from 0.83 to 0.23 mm (A-P) and 0.60 to 0.29 deg (somersault); on the
// piked somersault with the capsule body 5.9 -> 2.0 mm and 4.0 -> 1.5 deg
// (docs/track.md, session 13).
//
// The search: CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial",
// 2016, the standard (mu/mu_w, lambda) settings) over x in R^k, the pose
// being `pose` moved by aimed move of dofs[0] by x[0] * unit, then dofs[1]
// by x[1] * unit, and so on (unit: unit_m for root_x/y/z, unit_deg for the
// angles). One Objective::Evaluate call per generation (the population as
// one batch). A fixed seed: the same inputs give the same result. Poses:
// metres / degrees (body/model.h layout).
#pragma once

#include <cstdint>
#include <vector>

#include "body/model.h"
#include "track/optimiser.h"

namespace ellitrack::track {

struct RootSearchOptions {
  int generations = 80;    // 0: no search
  int population = 12;     // lambda, candidates per generation (>= 4)
  double sigma = 0.5;      // initial step, in units
  double unit_m = 0.002;   // unit of root_x/y/z, metres (> 0)
  double unit_deg = 1.0;   // unit of the angles, degrees (> 0)
};

struct RootSearchResult {
  body::Pose pose;        // the best pose scored (`pose` itself when none scored lower); within limits
  double score = 0.0;     // its objective
  long evaluations = 0;   // poses scored
};

// Searches the free root DoF (those of `free` among root_x ... root_twist
// whose aimed move applies) from `pose`, whose objective is `score`,
// rendering `segments` at level 0. Returns `pose` unchanged when nothing
// scores lower, no root DoF is free or options.generations is 0. Borrows
// everything. Throws InvalidArgument for a population below 4.
RootSearchResult SearchRoot(Objective& objective, const body::BodyModel& model, const std::vector<bool>& free,
                            const body::Pose& pose, double score, std::uint64_t segments,
                            const RootSearchOptions& options);

}  // namespace ellitrack::track
