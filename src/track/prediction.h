// The starting estimate of a frame (issue 5, paper): the initial pose for the
// first frame, the previous result for the second, and linear extrapolation
// from the previous two results after that; always clamped into the limits
// (angles are never wrapped: an extrapolation past a limit stops at it).
//
// With PredictionSpace::kRotations, each joint's rotation is extrapolated as
// a rotation instead: it turns on by its last change (the relative rotation
// between the two results, about the segment's own axes) and is written back
// as the angle triple nearest the last result's (body::NearestJointAngles).
// Angle sequences have a gimbal lock (the shoulder's at 90 degrees of
// abduction, where flexion turns the arm about its own axis); extrapolating
// the three angles one by one there points the arm elsewhere. The root's
// angles are extrapolated one by one in both modes (Yeadon's somersault, tilt
// and twist are the angles a flight phase is smooth in; their lock, tilt 90,
// lies outside sport movements). Measured on the three demo motions the
// rotation mode was not better overall (docs/track.md), so the default is
// the paper's angle-by-angle extrapolation.
#pragma once

#include <span>
#include <vector>

#include "body/model.h"

namespace ellitrack::track {

enum class PredictionSpace {
  kAngles,     // every DoF linearly, angle by angle (the paper; default)
  kRotations,  // joint rotations as rotations, the rest angle by angle
};

struct PredictionOptions {
  PredictionSpace space = PredictionSpace::kAngles;
  // Optional cap on the change from the last result, per DoF (the paper
  // constrained its starts to within 8 degrees); 0 = no cap. With
  // kRotations the angle cap applies to each rotation's change (the angle of
  // the relative rotation), which for one moving angle is the same.
  double max_change_m = 0.0;    // root_x/y/z, metres
  double max_change_deg = 0.0;  // angles, degrees
  // DoF (model indices) whose start is the last result, not an
  // extrapolation (in either space; session key prediction.hold, default
  // none). For DoF the images hardly see (the legs' rotations about their own
  // axes: README "Which angles to trust", 0.5-7 score units per degree) the
  // change between two results is mostly the search's wander, which an
  // extrapolation carries on doubled (a foot turned 70 deg about the leg).
  // Measured in docs/track.md, session 21: fewer limbs lost in forward passes,
  // but the refined demo's Table 1 no better; not the default.
  std::vector<int> hold;
};

// The limbs' rotations about their own long axes in the standard model's
// layout: the shoulder, elbow, hip and knee rotation (the upper arms',
// forearms', thighs' and shanks' joints' third angle), left then right; empty
// when the model lacks one of those segments.
std::vector<int> LimbTurnDofs(const body::BodyModel& model);

// `history`: results of the frames before this one, oldest first (only the
// last two are used; empty for the first frame). Poses in metres / degrees.
// Throws InvalidArgument on a DoF count mismatch.
body::Pose PredictPose(const body::BodyModel& model, std::span<const body::Pose> history, const body::Pose& initial,
                       const PredictionOptions& options = {});

// The pose halfway between `a` and `b` (metres / degrees): positions
// averaged; with kAngles every DoF averaged; with kRotations each joint's
// rotation halfway along the shortest arc between the two, as the angle
// triple nearest the two triples' mean. Clamped into the limits. Throws
// InvalidArgument on a DoF count mismatch.
body::Pose MidwayPose(const body::BodyModel& model, const body::Pose& a, const body::Pose& b,
                      PredictionSpace space = PredictionSpace::kAngles);

}  // namespace ellitrack::track
