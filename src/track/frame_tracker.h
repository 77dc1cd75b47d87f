// Tracking one frame (the schedule's rounds x stages) and a sequence of
// frames (prediction, then the frame search, results handed out as they are
// made, so a caller can write files frame by frame and resume).
//
// Poses are metres / degrees (body/model.h layout); times are wall-clock
// seconds; scores are those of optimiser.h (lower is better).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "body/model.h"
#include "engine/engine.h"
#include "track/optimiser.h"
#include "track/prediction.h"
#include "track/schedule.h"
#include "track/sensitivity.h"

namespace ellitrack::track {

// One stage run within one round.
struct StageTiming {
  std::string stage;     // Stage::name
  int round = 0;         // index into Schedule::rounds
  int level = 0;         // pyramid level it ran at
  long evaluations = 0;  // poses scored
  long score_calls = 0;  // Engine::Score calls (batches)
  double score = 0.0;    // its objective at the end (its segments, its level)
  double wall_s = 0.0;
};

struct FrameResult {
  body::Pose pose;          // final estimate, within limits
  double score = 0.0;       // final pose at level 0, every scheduled segment rendered
  long evaluations = 0;     // poses scored in this frame (the final score and any sensitivity probes included)
  long score_calls = 0;     // Engine::Score calls in this frame
  std::vector<StageTiming> stages;  // in execution order (round-major; "sensitivity" last when asked)
  // Per model DoF, with TrackOptions::sensitivity: DofSensitivity at the
  // final pose (level 0, every scheduled segment; NaN for held DoF). Empty otherwise.
  std::vector<double> sensitivity;
  double wall_s = 0.0;      // whole frame
};

struct TrackOptions {
  ScoreOptions score;
  // Other plausible starts (TrackSequence: the previous frame's result, when
  // the start is an extrapolation). Before each stage of the first round,
  // every joint of the stage (the root: its translation and its rotation)
  // is also tried at each alternative's values and half-way to them, in one
  // batch; each joint takes its best option, and the combination is kept
  // when it beats the best single change. A fast limb that stops (the
  // extrapolation overshoots by tens of degrees) is then found again.
  std::vector<body::Pose> alternatives;
  // After the search, the score's sensitivity to each free DoF at the final
  // pose (sensitivity.h); it does not change the pose or the score.
  std::optional<SensitivityOptions> sensitivity;
};

// The body's height in pixels at full resolution as the engine's views show
// it at `pose`: per view, body::Stature(model) x sqrt(fx fy) / the camera
// depth of the root joint; the median over the views that have the root in
// front (0 when none do). Pose-independent but for the root's position, so
// a tucked body counts as tall as a stretched one.
double BodyHeightPx(const engine::Engine& engine, const body::BodyModel& model, const body::Pose& pose);

// `schedule` with every round's level lowered to the coarsest one at which
// the body stays at least `schedule.min_body_px` tall (body_px / 2^level),
// level 0 at worst; unchanged when min_body_px is 0.
Schedule LevelsForBody(const Schedule& schedule, double body_px);

// Tracks one frame from `start`, its rounds at LevelsForBody(schedule,
// BodyHeightPx(engine, model, start)) (StageTiming::level records them). The engine must have its scene and this
// frame's images set (with as many pyramid levels as the schedule uses, and
// backgrounds when options.score.weights.background).
// Borrows everything. Throws InvalidArgument for a start pose of the wrong
// size or a level the images lack.
FrameResult TrackFrame(engine::Engine& engine, const body::BodyModel& model, const Schedule& schedule,
                       const body::Pose& start, const TrackOptions& options = {});

// Images of frame `frame` (the caller's numbering), e.g. read from files.
using FrameImagesFn = std::function<std::shared_ptr<const engine::FrameImages>(int frame)>;
// Called once per finished frame, in order, before the next frame starts.
using FrameResultFn = std::function<void(int frame, const FrameResult& result)>;

struct SequenceOptions {
  int first_frame = 0;
  int num_frames = 1;
  // Results of the frames just before first_frame, oldest first (resume: the
  // last two rows of pose.csv); empty starts from `initial`.
  std::vector<body::Pose> history;
  PredictionOptions prediction;
  TrackOptions track;
};

// The start of a frame tracked after `history` (the results of the frames
// before it, oldest first; only the last two are used): PredictPose from
// them (or `initial`), and `track` with the last result as the alternative
// start once there are two. TrackSequence starts every frame so, and the
// refinement's sweeps (run.h RunRefine) with time reversed for a backward one.
struct FrameStart {
  body::Pose pose;
  TrackOptions track;
};
FrameStart SequenceStart(const body::BodyModel& model, std::span<const body::Pose> history, const body::Pose& initial,
                         const PredictionOptions& prediction, const TrackOptions& track);

// For each frame: images(frame) -> engine.SetImages, SequenceStart from the
// last two results (or `initial`), TrackFrame from it, on_result(frame, result).
// The engine must have its scene set. Returns the results in order. Throws
// InvalidArgument when images() returns null, or returns images without
// backgrounds while options.track.score.weights.background is set.
std::vector<FrameResult> TrackSequence(engine::Engine& engine, const body::BodyModel& model,
                                       const Schedule& schedule, const body::Pose& initial,
                                       const SequenceOptions& options, const FrameImagesFn& images,
                                       const FrameResultFn& on_result = {});

}  // namespace ellitrack::track
