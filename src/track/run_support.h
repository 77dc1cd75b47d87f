// Pieces shared by the run loops of `ellitrack track`, `render` and
// `refine` (run.cc, run_refine.cc): the engine choice, frames read one ahead,
// frame ranges, warnings, the sensitivity.csv columns and the settings'
// JSON shared by summary.json and the refine journal. Internal to
// ellitrack_track.
#pragma once

#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "body/model.h"
#include "engine/context.h"
#include "engine/engine.h"
#include "engine/frame_images.h"
#include "io/frame_csv.h"
#include "io/frame_source.h"
#include "track/session_inputs.h"

namespace ellitrack::track::run_support {

// The engine and the Vulkan context it borrows (none for the CPU twin).
struct EngineHolder {
  std::unique_ptr<engine::VulkanContext> context;
  std::unique_ptr<engine::Engine> engine;
};

// "cpu": the CPU twin; else the Vulkan device whose name contains `device`
// (ContextOptions; empty = the default choice).
EngineHolder MakeEngine(const std::string& device);

// Reads frames one ahead on a background thread: while frame f is tracked,
// the next frame asked for (f + 1, or the one Get names: the refinement's
// next frame searched) is read, undistorted and packed into its pyramid. The inputs
// are used only by that thread while a read is pending (Get waits for it
// first), so their readers need no locking. A read's error (missing or
// unreadable frame) is thrown by the Get that asks for that frame, at the
// same point of the run as without reading ahead.
class FramePrefetcher {
 public:
  FramePrefetcher(SessionInputs& inputs, int end_frame) : inputs_(inputs), end_(end_frame) {}  // borrows inputs
  ~FramePrefetcher() {
    if (next_.valid()) next_.wait();
  }
  FramePrefetcher(const FramePrefetcher&) = delete;
  FramePrefetcher& operator=(const FramePrefetcher&) = delete;

  // The images of `frame`, then a read of `next` (default frame + 1; none
  // when outside 0..end_frame - 1) started in the background.
  std::shared_ptr<const engine::FrameImages> Get(int frame) { return Get(frame, frame + 1); }
  std::shared_ptr<const engine::FrameImages> Get(int frame, int next) {
    std::shared_ptr<const engine::FrameImages> images;
    if (next_.valid() && next_frame_ == frame) {
      images = next_.get();
    } else {
      if (next_.valid()) next_.wait();  // a read ahead of another frame: let it finish, unused
      next_ = {};
      images = Load(frame);
    }
    if (next >= 0 && next < end_) {
      next_frame_ = next;
      next_ = std::async(std::launch::async, [this, next] { return Load(next); });
    }
    return images;
  }

 private:
  std::shared_ptr<const engine::FrameImages> Load(int frame) {
    return std::make_shared<const engine::FrameImages>(inputs_.views(), inputs_.ReadFrame(frame), inputs_.backgrounds());
  }

  SessionInputs& inputs_;
  int end_;
  int next_frame_ = -1;
  std::future<std::shared_ptr<const engine::FrameImages>> next_;
};

// Columns of sensitivity.csv: the DoF names (score units per ±1 cm / ±1°, 2 decimals).
std::vector<io::CsvColumn> SensitivityColumns(const body::BodyModel& model);

// ParseFrameRange, its errors naming where the text came from (`file`: `key`).
io::FrameRange Range(const std::string& text, int frame_count, const std::string& file, const std::string& key);

// A pose.csv row's DoF as the tracker had them: a value within half a
// written digit outside its limits is put on them (pose.csv rounds root_x/y/z
// to 0.01 mm and angles to 0.001 deg, io/result_csv.h, so a pose tracked at a
// limit may read just beyond it); values further out are left as they are,
// for body::LimitViolations to name.
body::Pose PoseAsWritten(const std::vector<body::Limits>& limits, const std::vector<double>& dof);

// The names of DoF `dofs` (model indices) as a JSON array.
nlohmann::json DofNamesJson(const body::BodyModel& model, const std::vector<int>& dofs);

// Wall seconds since `since` (steady clock).
double SecondsSince(std::chrono::steady_clock::time_point since);

// The lights as JSON: {"ambient", "lights": [{"position", "direction" (world
// frame, metres / unit vector), "cone_half_angle", "penumbra" (degrees),
// "intensity"}]}.
nlohmann::json LightingJson(const engine::Lighting& lighting);

// The [score] options as JSON: {"rgb", "norm", "background", "uncovered_cost"}.
nlohmann::json ScoreJson(const ScoreOptions& score);

// The session's field separation: "top", "bottom" (first field) or "off".
const char* FieldsName(const Session& s);

// Per camera of the session: name (the calibration's), input, first_index,
// background (resolved paths, as the session gives them).
nlohmann::json CamerasJson(const Session& s, const SessionInputs& in);

// Moves an earlier run's results out of the way before a fresh run writes
// its own: each of `entries` (paths relative to `out`, files or folders)
// that exists is renamed to out/previous/<entry>, after out/previous/ and
// what it held are removed. Nothing moves, and previous/ stays, unless
// out/pose.csv holds at least one row (a run that failed before its first
// frame leaves only a header, which must not push the last real results
// out of previous/). previous/ is removed only when it is a folder whose
// every top-level name `ours` accepts (what such a move puts there); else
// InputError asks the user to move it away. `what` names the results in
// errors ("earlier track"). Throws InputError naming the entry when a move
// fails.
void KeepEarlierResults(const std::string& out, const std::vector<std::string>& entries, const std::string& what,
                        const std::function<bool(const std::string&)>& ours);

// Passes each line to `warn` (which may be empty).
void Warn(const std::function<void(const std::string&)>& warn, const std::vector<std::string>& lines);

}  // namespace ellitrack::track::run_support
