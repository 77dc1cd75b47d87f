// The long-axis split: among poses the images cannot tell apart, the one a
// biomechanist would report.
//
// A limb segment whose solids are round about its long axis (the template's
// upper arms, forearms, thighs and shanks) looks the same turned about that
// axis when everything below it keeps its place: the turn is the segment's
// joint rotation (e.g. l_shoulder_rotation) moved by d and the next joint's
// angles re-solved (AimedMoves, track/moves.h), so the elbow's flexion and
// abduction trade places and its rotation takes -d. The images fix only the
// world pose, not how the angles split it, and a search leaves the split
// wherever it wandered: on the half-twisting somersault 20-30 deg RMS in the
// shoulder, elbow, hip and knee rotations with the segments drawn right
// (docs/track.md, session 12). Anatomy decides instead: the elbow and the
// knee are hinges (their abduction near 0), the wrist has no rotation of its
// own (pronation is the forearm's), a straight knee does not rotate.
//
// SplitLongAxis moves each turn DoF to the turn that minimises the weighted
// sum of squares of the `zero` DoF (degrees squared), a search over the pose
// alone, then checks the images: the turn (or half, or a quarter of it) is
// kept only when the frame score rises by no more than `tolerance`, so a
// segment the images do see turned (not round, or the next joint out of its
// limits) stays where the search put it. `ellitrack refine` ends each
// repeat of its refinements with it (run.h RunRefine), on the rows it
// writes, and the next repeat starts from them; no search sees it inside a
// pass (fed to the next frame's extrapolation, the split angles sent an arm
// to the other side of its angle sequence). Poses: metres / degrees
// (body/model.h layout).
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "body/model.h"
#include "track/moves.h"
#include "track/optimiser.h"

namespace ellitrack::track {

// What the split turns and towards what ([refine.split] in the session).
struct LongAxisSplit {
  std::vector<int> turns;                    // DoF indices, in order: each a segment's rotation about its long axis
  std::vector<std::pair<int, double>> zero;  // DoF index, weight (> 0) per deg^2: pulled towards 0 along the turns
  // Largest rise of the frame score kept per turn (full-resolution score units, >= 0).
  double tolerance = 1.0;
  double range_deg = 90.0;                   // largest turn tried, degrees (0 < . <= 180)
};

// Sum over split.zero of weight * angle^2 (degrees squared).
double SplitCost(const LongAxisSplit& split, const body::Pose& pose);

// The turn of DoF `dof` along its aimed move (degrees, within
// +-split.range_deg; the moved DoF and the re-solved ones inside their
// limits) with the lowest SplitCost, found on a 1-degree grid and refined to
// 0.01 degree; nullopt when no turn lowers the cost by more than 1e-6 deg^2
// or the move does not apply. Pure kinematics: no images.
std::optional<double> BestSplitTurn(const AimedMoves& aimed, const LongAxisSplit& split, const body::Pose& pose,
                                    int dof);

struct SplitResult {
  body::Pose pose;       // within limits
  double score = 0.0;    // its objective (level 0, `segments`)
  int turns_kept = 0;    // turns applied
};

// Up to four sweeps over split.turns (those free whose aimed move changes
// only free DoF), each turn: BestSplitTurn, then one batch of the turn, its
// half and its quarter scored at level 0 with `segments`; the largest whose
// score is at most score + split.tolerance is kept. `score` is `pose`'s
// objective. Borrows everything.
SplitResult SplitLongAxis(Objective& objective, const body::BodyModel& model, const LongAxisSplit& split,
                          const std::vector<bool>& free, const body::Pose& pose, double score,
                          std::uint64_t segments);

// The default for the standard 18-segment model (DefaultSchedule's): the
// rotations of the upper arms, forearms, thighs and shanks turned; zero:
// elbow and knee abduction and the wrist and ankle rotation (weight 1), the
// knee rotation (0.01: a flexed knee's rotation is real, so it yields to the
// abduction; a straight knee's is not). Empty when the model lacks those segments.
LongAxisSplit DefaultSplit(const body::BodyModel& model);

}  // namespace ellitrack::track
