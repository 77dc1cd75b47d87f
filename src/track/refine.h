// Temporal refinement of a tracked sequence: after the forward pass (each
// frame started from an extrapolation of the two before it), every frame is
// searched again from the mean of its neighbours' estimates, an
// interpolation, which is far closer to the truth than an extrapolation when
// a limb accelerates or stops; the new estimate is kept only when its frame
// score is lower. Passes repeat over the whole sequence, each from the
// previous pass's estimates (all frames of a pass start from the same
// estimates: the result does not depend on the order).
//
// Measured on the three synthetic motions (docs/track.md): the search from
// an extrapolated start ends in minima whose errors sit in weakly observed
// DoF, different from frame to frame; started between two such neighbours
// it finds lower-scoring poses in most frames, and since the truth scores
// better than the tracked poses, lower scores mean smaller errors on
// average. Poses: metres / degrees (body/model.h layout).
#pragma once

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "body/model.h"
#include "engine/engine.h"
#include "track/frame_tracker.h"
#include "track/prediction.h"
#include "track/schedule.h"
#include "track/root_search.h"
#include "track/split.h"

namespace ellitrack::track {

struct RefineOptions {
  int passes = 6;       // >= 0; 0 = no refinement (6: session 5, over three noise draws)
  // The schedule's rounds from this index on; the first of them also runs
  // the stages' joint scans (TrackFrame: round 0), at its level (1/2 by default).
  int first_round = 1;
  // One refinement per value, each from the forward track with `passes`
  // passes; with several, each frame keeps the estimate of the one whose
  // image score is lowest. A value is the weight of the pull of a frame with
  // both neighbours towards their mean (its start): PosePrior with weight
  // `smoothness` per deg^2 on angles and per cm^2 on positions, in
  // full-resolution score units. It penalises the estimate's second
  // difference in time (acceleration), so DoF the images hardly see follow
  // their neighbours instead of wandering. 0: none.
  // Default: four (session 6: over three noise draws of the demo motions the
  // pick beat the single unsmoothed refinement's joint-centre RMS in 9 of 9
  // runs, at four times the time).
  std::vector<double> smoothness = {0.0, 0.03, 0.1, 1.0};
  // Sweeps before the refinements (>= 0): the rows tracked again with the
  // whole schedule (round 0 included), the first sweep from the last frame to
  // the first, the next from the first to the last, and so on; each row
  // started from the extrapolation of the two rows before it in the sweep's
  // direction (their estimates kept so far, PredictPose) and keeping the
  // lower-scoring of its estimates; the refinements start from those. A
  // forward pass that drifted into a wrong minimum (a hidden pelvis in a
  // pike, a limb lost) stays there for the rest of its run of frames, while
  // a backward sweep enters the same stretch from the other side
  // (docs/track.md, session 9). 0: none.
  int sweeps = 1;
  // In every pass, the first and the last frame of each run of >= 3
  // consecutive frames are also searched from the linear extrapolation of
  // their two inner neighbours (PredictPose: the start the forward pass, or
  // a backward sweep, gives them), the lower-scoring estimate kept. Without
  // it they start from their own estimate only, and the sequence's last
  // frame, where a backward sweep begins, never gets a start from its
  // neighbours (docs/track.md, sessions 15-16: a tuck jump's refined joint
  // centres 3.0 / 14.8 -> 2.5 / 10.5 mm; the half-twisting somersault at two
  // noise levels and the piked somersault unchanged; on by default since
  // session 16, for ~2 / frames more evaluations per pass).
  bool extrapolate_ends = true;
  // In every pass, each frame with two neighbours on each side (within its
  // run of consecutive frames) is also searched from the four-point cubic
  // interpolation of them (CubicStarts), with the same smoothness prior as
  // its search from the neighbours' mean, the lower-scoring estimate kept.
  // The neighbours' mean is off by half the motion's second difference (an
  // arm swinging 70 degrees between frames, a somersault's acceleration);
  // the cubic by a sixth of the fourth. Measured (docs/track.md, session
  // 17, the three demo motions and a second noise draw): the refined joint
  // centres better in 4 of 4 runs (e.g. 2.4 / 7.4 -> 2.1 / 6.1 mm RMS / max),
  // frame scores lower in 42 of the 46 frames it changed at sigma 2.0;
  // costs up to one frame search more per frame and pass (x 1.7-2.1 the refinement's evaluations).
  // On by default since session 17.
  bool cubic_starts = true;
  // Applied to the written rows after the refinements (track/split.h);
  // default (session): DefaultSplit; no turns: none.
  LongAxisSplit split;
  // The refinements (all smoothness values, their pick, the split) run this
  // many times (>= 1), each from the split rows the one before wrote: the
  // neighbours' mean of split rows is a better start than that of rows whose
  // angles split the same picture differently (docs/track.md, session 12;
  // again from unsplit rows gained nothing).
  int repeats = 2;
  // After the last repeat, on the rows written: the six root DoF searched
  // jointly as composed aimed moves (track/root_search.h), each row kept
  // when it scores lower. generations = 0: off.
  RootSearchOptions root_search;
};

// The runs of consecutive frame numbers in `frames` (ascending rows), as row
// ranges [first, second), in order: {0, 1, 2, 5, 6} -> [0, 3), [3, 5).
std::vector<std::pair<std::size_t, std::size_t>> ConsecutiveRuns(const std::vector<int>& frames);

// The extrapolated start of each row that is the first or the last of a run
// of >= 3 consecutive frames (PredictPose from its two inner neighbours, with
// `prediction`: its space and held DoF; no caps); nullopt for the other rows.
// RefineOptions::extrapolate_ends.
std::vector<std::optional<body::Pose>> EndStarts(const body::BodyModel& model, const std::vector<int>& frames,
                                                 const std::vector<body::Pose>& poses,
                                                 const PredictionOptions& prediction = {});

// The cubic start of each row with two neighbours on each side in its run
// of consecutive frames: the cubic through frames k-2, k-1, k+1 and k+2 at
// k, per DoF (-p[k-2] + 4 p[k-1] + 4 p[k+1] - p[k+2]) / 6 (exact for motions
// up to cubic in time; the neighbours' mean is off by half the second
// difference), angles as they are (the tracker's are continuous in time;
// whatever the prediction space), clamped into the limits; nullopt for the
// other rows.
// RefineOptions::cubic_starts. Throws InvalidArgument for mismatched sizes.
std::vector<std::optional<body::Pose>> CubicStarts(const body::BodyModel& model, const std::vector<int>& frames,
                                                   const std::vector<body::Pose>& poses);

// Start of each frame in one pass: frames with both neighbours in the
// sequence start midway between them (MidwayPose in `space`: by default
// the mean of their DoF; clamped into the limits), the first and the last at their own
// estimate. Angles are never wrapped (the tracker's are continuous in
// time). Throws InvalidArgument for poses of the wrong size.
std::vector<body::Pose> RefineStarts(const body::BodyModel& model, const std::vector<body::Pose>& poses,
                                     PredictionSpace space = PredictionSpace::kAngles);

// `schedule` with only the rounds from `first_round` on. Throws
// InvalidArgument unless 0 <= first_round < rounds.size().
Schedule RefineSchedule(const Schedule& schedule, int first_round);

struct RefinedFrame {
  FrameResult result;      // the kept estimate: the new search's, or `previous` with its score
  bool improved = false;   // the new search's frame score beat previous's
  double previous_score = 0.0;
};

// RefineOptions::smoothness as a PosePrior centred on `centre`: `smoothness`
// per deg^2 on the rotational DoF, smoothness * 1e4 per m^2 (per cm^2) on
// root_x/y/z.
PosePrior SmoothnessPrior(const body::BodyModel& model, const body::Pose& centre, double smoothness);

// One frame of a pass: TrackFrame from `start` with `schedule`, and the
// frame score of `previous` (level 0, every scheduled segment: the score of
// pose.csv); the lower one is kept. With options.sensitivity the kept
// estimate's sensitivity is returned either way. The engine must have this
// frame's images set. Borrows everything.
RefinedFrame RefineFrame(engine::Engine& engine, const body::BodyModel& model, const Schedule& schedule,
                         const body::Pose& start, const body::Pose& previous, const TrackOptions& options);

}  // namespace ellitrack::track
