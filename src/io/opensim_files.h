// The tracker's results in the text formats OpenSim (and most biomechanics
// software: Mokka, Visual3D's text import, Pose2Sim's utilities) reads:
//
// .trc (marker trajectories) from joints.csv: one marker per joint centre,
//   "Units" m, tab-separated, the five header lines OpenSim's TRCFileAdapter
//   reads (PathFileType 4; DataRate ... OrigNumFrames; the marker names; the
//   X1 Y1 Z1 ... labels), a blank line, then one row per frame:
//   Frame# (the CSV's 0-based frame number + 1: TRC frames count from 1),
//   Time (s), then X, Y, Z per joint, metres, 5 decimals; a joint not
//   computed is written NaN (as OpenSim's own writer does: an empty field,
//   which some TRC writers use, is dropped by OpenSim's tokenizer at a row's
//   end and the row then refused).
// .mot (OpenSim storage, version 1) from pose.csv: "inDegrees=yes", a
//   `time` column (s) then every DoF under its pose.csv name: root_x/y/z in
//   metres (5 decimals), angles in degrees (3 decimals), as pose.csv; the
//   score column is left out. These are ellitrack's DoF (README, "Degrees of
//   freedom"), not an OpenSim model's coordinates: the file is for plotting
//   and analysis in OpenSim and other tools, not for driving a model.
//
// Axes: the world frame of the calibration (x anterior-posterior, y lateral,
// z vertical in the demo scenes) unless `up` is kYUp, which writes OpenSim's
// ground convention (Y up): X = world x, Y = world z, Z = -world y (a
// rotation, so handedness is kept).
#pragma once

#include <string>

#include "io/result_csv.h"

namespace ellitrack::io {

enum class TrcAxes { kWorld, kYUp };

// Throws InputError naming `path` and the line (the CSV's line numbers:
// row i is line i + 2) of the first time that is not finite or not after
// the one before (OpenSim's tables need strictly increasing times).
void RequireIncreasingTimes(const std::string& path, const std::vector<double>& times);

// Frames per second of a table's rows from their frame numbers and times:
// (last frame - first frame) / (last time - first time). Throws InputError
// naming `path` and the line as RequireIncreasingTimes, for a single row,
// and for a row whose time is more than 1 ms off first time + (frame -
// first frame) / rate (a time column that is not frame / rate: give the rate).
double RowRate(const std::string& path, const std::vector<int>& frames, const std::vector<double>& times);

// The .trc text of `joints` at `rate` (frames per second, > 0 and finite;
// written as DataRate, CameraRate and OrigDataRate). `file_name` is written
// on the first line (PathFileType's last field). Throws InvalidArgument for
// an empty table or a bad rate.
std::string TrcText(const JointsTable& joints, double rate, TrcAxes axes, const std::string& file_name);

// The .mot text of `poses` (OpenSim storage v1); `name` is its first line
// (it should not start with a digit: OpenSim would take it for data).
// Throws InvalidArgument for an empty table.
std::string MotText(const PoseTable& poses, const std::string& name);

}  // namespace ellitrack::io
