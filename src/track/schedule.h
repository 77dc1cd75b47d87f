// The tracker's stage schedule, as data (issue 5): which DoF each stage
// optimises, which segments it renders, its step sizes, and how the whole
// schedule is repeated coarse-to-fine with successively smaller steps.
//
// A frame is tracked round by round; each round runs every stage in order.
// A stage renders the segments already fitted in this frame plus its own:
// in round 0, stage k renders the segments of stages 0..k, so stage 0 (the
// root) sees only the torso, as in the paper; in later rounds every segment
// has been fitted once, and by default (Round::whole_body) every stage
// renders the whole body (the torso alone barely constrains the twist).
// Round r uses pyramid level `rounds[r].level`, steps scaled by
// `rounds[r].step_scale` and the round's method (multi-parameter pattern
// search early, single-variable stepping with a parabola late).
//
// Units: step_m in metres (root_x/y/z), step_deg in degrees (every angle).
//
// TOML layout (every key optional but a stage's dofs; defaults are DefaultSchedule's):
//
//   fixed = ["l_wrist_rotation", "r_ankle"]  # DoF held at the start pose;
//                                            # a joint name means its 3 DoF
//   max_evaluations = 20000                  # per stage per round
//   branch_check = true   # after the rounds, each limb tried on the other side of its angle sequence (below)
//   min_body_px = 48      # coarsest level's floor: the body's stature in pixels (Schedule::min_body_px)
//   [[round]]
//   level = 2             # pyramid level 0 (full), 1 (1/2), 2 (1/4)
//   step_scale = 1.0      # multiplies every stage's steps
//   method = "pattern"    # "pattern" (multi-parameter) or "single"
//   min_step_scale = 0.25 # stop when the step falls below this x the start step
//   shrink = 0.5          # step factor when no candidate improves
//   pattern_moves = true  # after each move, the step repeated while it improves (PatternOptions; default false)
//   whole_body = true     # every stage renders every segment (see below)
//   stages = ["body"]     # names of the stages this round runs, in schedule
//                         # order (default: all of them)
//   [[stage]]
//   name = "root"         # unique (round.stages names stages); default "stage<i>"
//   dofs = ["root"]       # required; DoF names; "root" = the 6 root DoF; a
//                         # joint name (e.g. "l_shoulder") = its 3 angles;
//                         # [] = none (the stage only adds segments)
//   segments = ["pelvis", "abdomen", "thorax"]  # segments this stage adds
//   step_m = 0.04
//   step_deg = 8.0
//   pairs = true          # pattern search also tries (+-, +-) on each pair
//   isolated = false      # single rounds also move each segment alone (its
//                         # children keep their world orientation; moves.h)
//   aimed = false         # single rounds also move each DoF with everything
//                         # below it re-aimed at its distal points (moves.h)
//   scan = ["l_upper_arm"]  # first round: grid over these segments' joint
//                         # flexion x abduction before the search
//   scan_step_deg = 10.0
//   scan_range_deg = 180.0
//
// Errors are InputError naming the file and the key, e.g.
//   "session.toml: track.stage[2].dofs[1]: unknown DoF or joint 'l_shoulda'".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "body/model.h"

namespace ellitrack::track {

enum class Method { kPattern, kSingle };

struct Stage {
  std::string name;
  std::vector<int> dofs;      // DoF indices (body/model.h layout), fixed ones removed
  std::vector<int> segments;  // segments this stage adds to the render
  double step_m = 0.04;       // start step of root_x/y/z, metres (> 0)
  double step_deg = 8.0;      // start step of every angle, degrees (> 0)
  bool pairs = false;         // pattern search: also the 4 diagonal moves of each DoF pair
  // Single-variable rounds also step along each DoF's isolated move (the
  // segment alone, its children keeping their world orientation; track/moves.h).
  bool isolated = false;
  // Single-variable rounds also step along each DoF's aimed move (the
  // segments below re-aimed at their distal points' old positions; moves.h).
  bool aimed = false;
  // First round only, before the search: for each of these segments, a grid
  // over its joint's flexion x abduction around the start (scan_step_deg
  // apart, up to scan_range_deg away, within the limits) in one batch,
  // keeping the best (track/moves.h JointGrid). Finds a limb the prediction
  // put tens of degrees off. A smaller range keeps it from jumping to another
  // angle set for nearly the same limb direction (an arm overhead is flexion
  // 170 or abduction 170, told apart only by the rotation about its long
  // axis); on the three synthetic motions the full range gave the smaller
  // joint-centre errors (README). Joints whose flexion or abduction is not among
  // the stage's free DoF are not scanned.
  std::vector<int> scan;
  // After each scan's grid, a second batch at the grid's best direction:
  // the angle sequence's other representation of it with the joint's
  // rotation about the segment's long axis over its limits, scan_step_deg
  // apart (track/moves.h RotationScan; only the shoulders have one inside
  // their limits); only when the joint's three angles are free.
  bool scan_rotation = false;
  double scan_step_deg = 10.0;   // degrees (>= 0.5: the grid is one batch)
  double scan_range_deg = 180.0;  // degrees (>= 0); 180 covers every joint's limits
};

struct Round {
  int level = 0;               // pyramid level
  double step_scale = 1.0;     // multiplies Stage::step_m / step_deg (> 0)
  Method method = Method::kPattern;
  double min_step_scale = 0.25;  // pattern: stop below this fraction of the start step (0 < . <= 1)
  double shrink = 0.5;         // pattern: step factor when nothing improves (0 < . < 1)
  bool pattern_moves = false;  // pattern: Hooke-Jeeves pattern moves after each move (PatternOptions; off by default)
  // false: stage k renders the segments of stages 0..k; true: every stage
  // renders every scheduled segment (they have all been fitted once).
  bool whole_body = false;
  // Names of the stages this round runs (each must name a stage of the
  // schedule; they run in the schedule's order); empty = every stage. A
  // stage skipped in round 0 still adds its segments to the later stages'
  // renders there (RenderedSegments), so the torso-first order is unchanged.
  std::vector<std::string> stages;
  bool Runs(const std::string& stage_name) const;
};

struct Schedule {
  std::vector<Stage> stages;
  std::vector<Round> rounds;
  std::vector<bool> free;             // per DoF; false = held at the start pose
  long max_evaluations = 20000;       // candidate evaluations per stage per round (> 0)
  // After the rounds, at full resolution, each joint whose angle sequence
  // has another representation of its segment's direction inside the limits
  // (track/moves.h RotationScan: the template's shoulders) is tried there:
  // the best of RotationScan (its rotation 10 degrees apart), then a
  // single-variable search of that limb's joints (the joint's and its
  // descendants'), kept only when the frame's score falls. The two sides differ only in the rotation about the limb's
  // own axis and in the forearm, so a search that settled on the wrong one
  // does not cross over by itself.
  bool branch_check = false;
  // A round's pyramid level is only as coarse as keeps the body's stature at
  // least this many pixels tall there (track/frame_tracker.h BodyHeightPx,
  // the median over the views at the frame's start): a body 40 px tall has
  // forearms and shanks little more than a pixel wide, where a round's scans
  // and steps follow the noise, so such rounds run at the next finer level
  // that keeps it (at worst full resolution). 0: the levels as given. The
  // default leaves the demo's 768 x 576 views (the body 79 px tall at 1/4)
  // as they were and moves its half-size previews' first round (40 px at
  // 1/4) to 1/2 (docs/track.md, session 22).
  double min_body_px = 48.0;

  // Bitmask (bit = segment id) of the segments stage `k` renders in round
  // `round` (see Round::whole_body); round >= rounds.size(): all of them.
  std::uint64_t RenderedSegments(std::size_t round, std::size_t k) const;
  // Indices of the free DoF, ascending.
  std::vector<int> FreeDofs() const;
};

// The paper's hierarchy for the standard 18-segment model: root (6 DoF,
// torso rendered), spine, arms (clavicles, shoulders, elbows), legs (hips,
// knees), head, hands, feet; three rounds: level 2 pattern (steps x1),
// level 1 pattern (x0.5), level 0 single-variable + parabola (x0.25).
// Throws InvalidArgument if the model lacks the standard segment names.
Schedule DefaultSchedule(const body::BodyModel& model);

// Parses a schedule table (layout above). `file` and `prefix` (the table's
// dotted path, e.g. "track") only name the source in error messages. Keys
// absent from the table keep DefaultSchedule's values: no [[stage]] means
// the default stages, no [[round]] the default rounds.
Schedule ParseSchedule(const toml::table& table, const body::BodyModel& model, const std::string& file,
                       const std::string& prefix = "");
// Parses TOML text (the whole document is the schedule table).
Schedule ParseScheduleText(const std::string& toml_text, const body::BodyModel& model, const std::string& file);

// TOML text of `schedule` in the layout above (DoF and segments by name,
// every key written), which ParseScheduleText reads back to the same
// schedule; for the run's summary and for users to start from.
std::string FormatSchedule(const Schedule& schedule, const body::BodyModel& model);

// DoF indices a name stands for: a DoF name, "root", or a joint name (its 3
// angles). Empty when unknown.
std::vector<int> ResolveDofs(const body::BodyModel& model, const std::string& name);

class Fields;  // track/toml_fields.h

// ResolveDofs of each name of the list at `key` of `f`, concatenated in
// order; an unknown name fails as `<key>[i]: unknown DoF or joint '<name>'`.
std::vector<int> ResolveDofList(const body::BodyModel& model, const Fields& f, const std::string& key,
                                const std::vector<std::string>& names);

}  // namespace ellitrack::track
