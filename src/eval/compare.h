// Comparing a tracked result with the truth (issue 6): pose.csv against a
// reference pose CSV (per variable: range, max / RMS / mean error, as the
// paper's Table 1), or joints.csv against a reference joints.csv (per joint:
// RMS / max 3-D distance). Behind `ellitrack compare` and `ellitrack demo`.
//
// Units: positions (root_x, root_y, root_z, the pose CSV's translation
// columns, io::PoseCsvColumns) are metres in the files and millimetres in
// every figure here; angles are degrees. An angle error is tracked − reference
// wrapped into [−180, 180) (so 1° tracked against 359° true is +2°); ranges
// are the reference's plain max − min (a 282° somersault has range 282°).
//
// Rows are matched by frame number; only frames present in both tables are
// compared. Errors (InputError, one line naming the file and the field): no
// frame in common, no variable in common, a requested variable missing from
// a file, a NaN (empty field) in a compared value, a pose table against a
// joints table; the readers' own errors for missing or malformed files.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "body/model.h"
#include "io/result_csv.h"

namespace ellitrack::eval {

enum class Unit { kMillimetre, kDegree };
// "mm" or "deg".
const char* UnitName(Unit unit);

// True for root_x, root_y, root_z (metres in files, millimetres in figures).
bool IsPositionVariable(const std::string& dof_name);
// The paper's Table 1 name of a DoF ("pelvis vertical" for root_z,
// "L-arm abduction" for l_shoulder_abduction, "L-thigh elevation" for
// l_hip_flexion, ...); "" for a DoF the paper does not name.
std::string PaperLabel(const std::string& dof_name);

struct VariableError {
  std::string name;        // DoF name
  Unit unit = Unit::kDegree;
  double range = 0.0;      // reference max − min (mm / deg)
  double max_error = 0.0;  // max |error| (mm / deg)
  double rms_error = 0.0;  // sqrt(mean error²)
  double mean_error = 0.0; // mean error (bias, tracked − reference)
  int max_error_frame = 0; // frame of max_error (the first, on ties)
};

struct PoseComparison {
  std::string tracked_file, reference_file;  // as given (for messages and output)
  std::vector<int> frames;                   // frames compared, increasing
  int tracked_only = 0;                      // tracked rows whose frame the reference lacks
  int reference_only = 0;                    // and the other way round
  std::vector<VariableError> variables;      // in the order requested / of the reference
  // Without a selection: the DoF columns only one file has (not compared; in
  // that file's order). Empty with one (the others are left out by request).
  std::vector<std::string> tracked_only_columns, reference_only_columns;
};

struct JointError {
  std::string name;        // joint (point) name, e.g. "l_hip"
  double rms_mm = 0.0;     // sqrt(mean |tracked − reference|²) over the frames
  double max_mm = 0.0;     // max 3-D distance
  double mean_mm = 0.0;    // mean 3-D distance
  int max_frame = 0;       // frame of max_mm
};

struct JointsComparison {
  std::string tracked_file, reference_file;
  std::vector<int> frames;
  int tracked_only = 0;
  int reference_only = 0;
  std::vector<JointError> joints;
  double rms_mm = 0.0;     // over every joint and frame
  double max_mm = 0.0;
  std::vector<std::string> tracked_only_columns, reference_only_columns;  // joints, as PoseComparison's
};

// Tracked − reference for a variable: plain for positions, wrapped into
// [−180, 180) for angles. Same units as the inputs.
double VariableDifference(const std::string& dof_name, double tracked, double reference);

// `vars` empty: every DoF of the reference that the tracked table also has,
// in the reference's order (error if there is none). Otherwise exactly
// `vars`, in that order; a name missing from either table is an error naming
// that file. `tracked_file` / `reference_file` name the tables in messages.
PoseComparison ComparePoses(const io::PoseTable& tracked, const io::PoseTable& reference,
                            const std::vector<std::string>& vars = {},
                            const std::string& tracked_file = "tracked",
                            const std::string& reference_file = "reference");
// The same for joints tables (`joints` selects joint names).
JointsComparison CompareJoints(const io::JointsTable& tracked, const io::JointsTable& reference,
                               const std::vector<std::string>& joints = {},
                               const std::string& tracked_file = "tracked",
                               const std::string& reference_file = "reference");

// Segment orientations compared without an angle sequence (free of gimbal
// lock and of the sequence's two representations of one orientation):
// per segment, the angle of the rotation between the tracked and the
// reference joint rotation (parent_from_child; the pelvis: world_from_pelvis,
// from the root angles), and the angle between the segment's long axis in
// the parent frame, tracked against reference (the axis from the segment's
// joint centre to its first child's, else to its tip). An arm whose angles
// are off by 90 degrees because it was tracked on the other representation
// of its direction (flexion + 180, 180 - abduction) shows a small direction
// error and a rotation error that is the error about the arm's own axis.
struct OrientationError {
  std::string segment;                // e.g. "r_upper_arm"; the root: "pelvis"
  std::string joint;                  // e.g. "r_shoulder"; the root: "root"
  double rotation_rms_deg = 0.0;      // sqrt(mean angle²) of the relative rotation
  double rotation_max_deg = 0.0;
  int rotation_max_frame = 0;
  bool has_direction = false;         // false: no child and no tip
  double direction_rms_deg = 0.0;     // long-axis direction, same statistics
  double direction_max_deg = 0.0;
  int direction_max_frame = 0;
};

struct OrientationComparison {
  std::string tracked_file, reference_file;
  std::vector<int> frames;
  int tracked_only = 0;
  int reference_only = 0;
  std::vector<OrientationError> segments;  // in model order
};

// `segments` empty: every segment of `model` whose three angles both tables
// have (error if none); else these segments (segment or joint names, e.g.
// "r_upper_arm" or "r_shoulder"; "pelvis" or "root" for the root), in model
// order, each needing its three angles in both tables (error naming the
// file); a name the model lacks is an InputError naming `model_file` and
// "--vars". Angles in the tables are degrees; errors are degrees.
OrientationComparison CompareOrientations(const body::BodyModel& model, const io::PoseTable& tracked,
                                          const io::PoseTable& reference,
                                          const std::vector<std::string>& segments = {},
                                          const std::string& tracked_file = "tracked",
                                          const std::string& reference_file = "reference",
                                          const std::string& model_file = "model");
// The segments (names) with an angle among VaryingVariables(reference).
std::vector<std::string> VaryingSegments(const body::BodyModel& model, const io::PoseTable& reference);

// The DoF of `reference` whose range is not zero, in its order (the
// variables a synthetic movement moves: the paper's ten for
// assets/motions/half_twisting_somersault.csv).
std::vector<std::string> VaryingVariables(const io::PoseTable& reference);

enum class TableKind { kPose, kJoints };
// pose.csv (last column "score") or joints.csv (<name>_x,_y,_z triples),
// from the header; throws the reader's errors for a missing or malformed file.
TableKind DetectTableKind(const std::string& path);

// Reads both files and compares them; throws InputError when one is a pose
// table and the other a joints table.
PoseComparison ComparePoseFiles(const std::string& tracked, const std::string& reference,
                                const std::vector<std::string>& vars = {});
JointsComparison CompareJointsFiles(const std::string& tracked, const std::string& reference,
                                    const std::vector<std::string>& joints = {});

// A text table like the paper's Table 1 (variable, label, range, max error,
// RMS error, mean error, with units), preceded by one line naming the files
// and frames; '\n' line ends.
std::string FormatTable(const PoseComparison& comparison);
std::string FormatTable(const JointsComparison& comparison);
std::string FormatTable(const OrientationComparison& comparison);

// The same figures as JSON:
//   {"format": "ellitrack-compare", "version": 1, "kind": "pose",
//    "tracked": ..., "reference": ..., "frames": [...], "tracked_only": n,
//    "reference_only": n, "variables": [{"name", "label", "unit", "range",
//    "max_error", "rms_error", "mean_error", "max_error_frame"}, ...]}
//   kind "joints": "joints": [{"name", "rms_mm", "max_mm", "mean_mm",
//    "max_frame"}, ...], "rms_mm", "max_mm".
//   kind "orientations": "segments": [{"segment", "joint", "rotation_rms_deg",
//    "rotation_max_deg", "rotation_max_frame", and where the segment has a
//    long axis "direction_rms_deg", "direction_max_deg",
//    "direction_max_frame"}, ...].
nlohmann::json ToJson(const PoseComparison& comparison);
nlohmann::json ToJson(const JointsComparison& comparison);
nlohmann::json ToJson(const OrientationComparison& comparison);

}  // namespace ellitrack::eval
