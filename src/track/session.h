// The session file (TOML) of `ellitrack track` / `ellitrack render`: which
// cameras, which inputs, which body model, the initial pose, lights, score
// weights, the stage schedule and the outputs. docs/session.md lists every
// key with its default and an example.
//
// Layout (every key optional unless marked):
//
//   calibration = "Calib.toml"        # required; camera set file
//   calibration_format = "toml"       # "toml", "qca", "yaml", "dlt"; default: from the extension
//   model = "assets/models/adult.toml"  # body model; default: the installed adult model
//   frames = ":"                      # frame range "A:B" (frames A..B-1), in fields when fields is set
//   fps = 25.0                        # frames/s of the input; default: the video's, else 25
//   fields = "top"                    # interlaced field separation: "top"/"bottom" first; default off
//   [[camera]]                        # one per input (required, at least one)
//   name = "cam1"                     # calibration camera; default: the i-th camera of the file
//   input = "cam1/%04d.png"           # required: image directory, printf pattern or video
//   first_index = 0                   # printf pattern: number of the file of frame 0
//   background = "bg/cam1.png"        # optional image of the empty scene
//   digitised = "start/cam1.csv"      # optional `name,u,v` joint centres of the first frame
//   [initial]
//   pose = "start.csv"                # pose CSV (frame,time,DoF...,score) ...
//   frame = 0                         # ... its row with this frame number; default its first row
//   # no pose: the cameras' `digitised` files (>= 2 views) are triangulated and fitted by IK
//   [lighting]
//   ambient = 0.25
//   [[lighting.light]]                # default: one point light (intensity 0.75) at the mean camera centre
//   position = [0, 0, 3]              # metres, world
//   direction = [0, 0, -1]            # spot axis
//   cone_half_angle = 180             # degrees; < 180 makes a spot light
//   penumbra = 0                      # degrees
//   intensity = 1.0
//   [score]
//   rgb = 1.0
//   norm = 1.0
//   background = true                 # default: true when every camera has a background
//   uncovered_cost = 0.5              # per mask pixel, without backgrounds (track/optimiser.h)
//   [prediction]                      # start of each frame (track/prediction.h)
//   max_change_m = 0.0                # cap on the extrapolated change per frame, metres; 0 = none
//   max_change_deg = 0.0              # same for angles, degrees
//   hold = ["l_hip_rotation", ...]    # DoF / joints started at the last result, not
//                                     # extrapolated; default none (docs/track.md, session 21)
//   [track]                           # the stage schedule (track/schedule.h)
//   [output]
//   folder = "out"                    # default "ellitrack_out"
//   images = "0:1"                    # frames (range) that get per-view PNGs; default none
//   montage = true                    # montage video per view
//   montage_scale = 0.5               # size factor of the montage video
//
// Relative paths are relative to the session file's directory. Errors are
// InputError "<session file>: <key>: <reason>", one line.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "body/model.h"
#include "camera/calibration_io.h"
#include "engine/types.h"
#include "io/fields.h"
#include "track/optimiser.h"
#include "track/prediction.h"
#include "track/refine.h"
#include "track/schedule.h"

namespace ellitrack::track {

struct SessionCamera {
  std::string name;        // calibration camera name; empty: by position
  std::string input;       // resolved path / pattern
  int first_index = 0;
  std::string background;  // resolved path; empty: none
  std::string digitised;   // resolved path; empty: none
};

struct InitialPoseSpec {
  std::string pose_csv;        // resolved path; empty: use the digitised points
  std::optional<int> frame;    // row with this frame number; nullopt: the first row
};

struct OutputSpec {
  std::string folder;          // resolved path
  std::string images;          // frame range text ("" = none)
  bool montage = true;
  double montage_scale = 0.5;
  bool sensitivity = true;     // sensitivity.csv (track/sensitivity.h; ±1 cm, ±1°)
};

struct Session {
  std::string file;            // the session file, as given
  std::string dir;             // its directory (relative paths start here)
  std::string calibration;     // resolved path
  std::optional<camera::CalibFormat> calibration_format;  // nullopt: from the extension
  std::string model_file;      // resolved path
  body::BodyModel model;
  std::string frames = ":";    // frame range text (io::ParseFrameRange)
  std::optional<double> fps;   // nullopt: from the video, else 25
  std::optional<io::FieldOrder> fields;
  std::vector<SessionCamera> cameras;
  InitialPoseSpec initial;
  engine::Lighting lighting;
  bool default_lights = true;  // no [[lighting.light]]: one light at the mean camera centre
  ScoreOptions score;
  PredictionOptions prediction;
  std::optional<bool> background;  // score.background; nullopt: when every camera has one
  Schedule schedule;
  std::string schedule_text;   // FormatSchedule(schedule), for the summary
  OutputSpec output;
  RefineOptions refine;        // [refine]: `ellitrack refine` (track/refine.h)
};

// Reads and checks a session file. `default_model` is the model used when
// the file has no `model` key (the installed assets/models/adult.toml).
// Throws InputError "<file>: <key>: <reason>".
Session LoadSession(const std::string& path, const std::string& default_model);
// Same from text; `path` names the file and sets the directory for relative paths.
Session ParseSession(const std::string& toml_text, const std::string& path, const std::string& default_model);

}  // namespace ellitrack::track
