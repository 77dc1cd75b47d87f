// Running a session: `ellitrack track` (track the frames, writing the
// outputs frame by frame, resumable) and `ellitrack render` (draw given poses).
//
// Outputs of RunTrack in the output folder:
//   pose.csv, joints.csv           io/result_csv.h, one row per finished frame
//   summary.json                   io/summary_json.h; settings (session, schedule
//                                  as TOML text), device, per frame: score,
//                                  evaluations, wall_s (the search), stage_s
//                                  {stage: s}, level_s {level: s}, read_s
//                                  (waiting for the frame's read + undistort +
//                                  pyramid, done on a background thread while
//                                  the previous frame was tracked), write_s
//   images/<camera>/<frame>_model.png, <frame>_target.png
//                                  (target through the model mask), for the
//                                  frames of output.images
//   montage_<camera>.avi           video | model | target-through-mask; a resumed
//                                  run writes montage_<camera>_from<frame>.avi
// Frame numbers are the inputs' (fields when separated); time = frame / rate.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "track/session.h"

namespace ellitrack::track {

struct Progress {
  int done = 0;          // frames finished in this run
  int total = 0;         // frames this run tracks
  int frame = 0;         // the frame just finished
  double elapsed_s = 0;  // wall seconds since tracking started
};

struct RunOptions {
  std::string out_dir;  // empty: session.output.folder
  std::string frames;   // frame range text; empty: session.frames
  bool resume = false;  // continue after the last frame pose.csv and joints.csv both hold
  // Vulkan device name substring (ContextOptions); "cpu": the engine's CPU twin.
  std::string device;
  std::function<void(const std::string&)> warn;        // one line per warning; may be empty
  std::function<void(const Progress&)> progress;       // after every frame; may be empty
  // Checked after every frame: true stops the run cleanly (outputs closed,
  // RunSummary::interrupted set). Borrowed; may be null.
  const std::atomic<bool>* stop = nullptr;
};

struct RunSummary {
  int first_frame = 0;  // first frame tracked by this run
  int frames = 0;       // frames tracked by this run (0: nothing left to resume)
  std::string device;   // engine name
  double wall_s = 0;
  bool interrupted = false;  // RunOptions::stop ended the run before the range's end
  // Vulkan validation messages (only with validation on, e.g. ELLITRACK_VALIDATION=1).
  std::vector<std::string> validation_messages;
};

// Tracks the session's frames. Throws InputError / InvalidArgument with a
// one-line reason (missing frame, size mismatch, unreadable video, initial
// pose outside the limits, bad frame range, resume mismatch).
RunSummary RunTrack(const Session& session, const RunOptions& options);

struct RefineProgress {
  int pass = 0;          // 1-based
  int passes = 0;
  int done = 0;          // frames finished in this pass
  int total = 0;         // frames per pass
  double elapsed_s = 0;  // wall seconds since refining started
};

struct RefineRunOptions {
  std::string dir;     // the track's output folder (its pose.csv); empty: session.output.folder
  int passes = -1;     // < 0: session.refine.passes (per refinement)
  std::vector<double> smoothness;  // empty: session.refine.smoothness (one refinement per value)
  int sweeps = -1;                 // < 0: session.refine.sweeps (tracking sweeps before the refinements)
  int repeats = -1;                // < 1: session.refine.repeats (the refinements run again from their split rows)
  std::string device;  // as RunOptions::device
  std::function<void(const std::string&)> warn;         // may be empty
  std::function<void(const RefineProgress&)> progress;  // after every frame of every pass; may be empty
  // Checked before every pass and after every frame but a pass's last: true
  // ends the run (the refined files hold the last complete pass, the
  // journal every finished frame). Borrowed; may be null.
  const std::atomic<bool>* stop = nullptr;
  // Continue an interrupted run from DIR/refined/journal.jsonl (its frames
  // are not searched again; the files end as an uninterrupted run's). No
  // journal: a warning, and the run starts from the beginning.
  bool resume = false;
  // A frame whose start is the same as in the pass before is not searched
  // again (the same files: the search is deterministic); false searches
  // every frame in every pass (for checking that claim).
  bool skip_unchanged = true;
};

struct RefineSummary {
  std::string out_dir;        // DIR/refined
  int frames = 0;             // rows of pose.csv refined
  int passes = 0;             // passes completed and written, over all refinements (not the sweeps)
  std::vector<int> sweep_improved;  // per completed sweep: rows whose estimate it changed
  std::vector<int> improved;  // per completed pass (all refinements in turn): frames whose estimate changed
  std::string device;
  double wall_s = 0;
  bool interrupted = false;
  int resumed = 0;            // frames of passes taken from the journal instead of searched
  std::vector<int> picked;    // per row: the refinement (index in refine.smoothness) whose estimate the files hold
  std::vector<std::string> validation_messages;
};

// `ellitrack refine`: the temporal refinement (track/refine.h) of a track's
// results. Reads DIR/pose.csv (the DoF of the session's model; rows of
// consecutive frames are neighbours, a gap starts a new run of frames),
// moves an earlier run's refined files (with its journal) into
// DIR/refined/previous/, runs the sweeps
// (RefineOptions::sweeps) and then the refinements, each repeat of them
// (RefineOptions::repeats) ended by the long-axis split of the rows written
// (RefineOptions::split, track/split.h) and the next started from those rows,
// and writes after every pass and split, replacing them whole (write, then
// rename; summary.json last):
//   DIR/refined/pose.csv, joints.csv, sensitivity.csv (output.sensitivity)
//   DIR/refined/summary.json  settings (source, passes, first_round, sweeps,
//                             repeats, split), split (per repeat, per frame),
//                             device, per pass (a sweep: "pass": 0, "sweep": k
//                             1-based, "direction": "backward" / "forward", its
//                             frames in visiting order) and frame:
//                             previous_score, score, improved, evaluations, wall_s
// and appends every finished frame of every pass to DIR/refined/journal.jsonl
// (track/refine_journal.h), which options.resume continues from.
// Each frame is searched with the session's schedule from refine.first_round
// on and its images read again. Throws InputError for a missing or
// malformed pose.csv, a frame outside the inputs, and as RunTrack.
RefineSummary RunRefine(const Session& session, const RefineRunOptions& options);

// Renders the poses of `pose_csv` (rows within `frames`, "" = all) into
// out_dir/<camera>/<frame>_{model,segment,target}.png, and writes them to
// out_dir/pose.csv with `score` recomputed (and out_dir/joints.csv, the poses' joint
// centres): the tracker's frame score on
// this session's images (full resolution, every scheduled segment; the
// same as a track's pose.csv score, so a run can be checked against
// another pose, e.g. synthetic truth). Returns the number of poses drawn.
int RunRender(const Session& session, const std::string& pose_csv, const std::string& out_dir,
              const std::string& frames, const std::string& device, const std::function<void(const std::string&)>& warn);

}  // namespace ellitrack::track
