// The tracker's two per-frame result files, on top of frame_csv.h.
//
// pose.csv:   frame,time,<DoF names...>,score
//   The first `translation_count` DoF (root_x, root_y, root_z) are metres,
//   written with 5 decimals (0.01 mm); the rest are degrees, with 3 decimals
//   (0.001 deg, which moves a point 1 m from the joint by 0.017 mm: the same
//   order as the translation's resolution). Both are two orders of magnitude
//   below the finest search steps, so rounding never matters to the result.
//   score is written exactly (shortest text that reads back to the same
//   double): its scale depends on the image size and weights.
// joints.csv: frame,time,<joint>_x,<joint>_y,<joint>_z,...
//   Joint centres in world coordinates, metres, 5 decimals.
// NaN (e.g. a joint not computed) is an empty field; see frame_csv.h.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "io/frame_csv.h"

namespace ellitrack::io {

inline constexpr int kMetreDecimals = 5;
inline constexpr int kDegreeDecimals = 3;

// Value columns of pose.csv: the DoF names then "score".
std::vector<CsvColumn> PoseCsvColumns(const std::vector<std::string>& dof_names, int translation_count = 3);
// Value columns of joints.csv: "<name>_x", "<name>_y", "<name>_z" per joint.
std::vector<CsvColumn> JointsCsvColumns(const std::vector<std::string>& joint_names);

struct PoseRow {
  int frame = 0;
  double time = 0.0;        // seconds
  std::vector<double> dof;  // metres / degrees, as named
  double score = 0.0;
};
struct PoseTable {
  std::vector<std::string> dof_names;
  std::vector<PoseRow> rows;
};

struct JointsRow {
  int frame = 0;
  double time = 0.0;                  // seconds
  std::vector<glm::dvec3> centres;    // metres, one per joint name
};
struct JointsTable {
  std::vector<std::string> joint_names;
  std::vector<JointsRow> rows;
};

// Writes pose.csv row by row (flushed after each; see FrameCsvWriter).
class PoseCsvWriter {
 public:
  PoseCsvWriter(const std::string& path, const std::vector<std::string>& dof_names,
                FrameCsvWriter::Mode mode = FrameCsvWriter::Mode::kCreate, int translation_count = 3);
  // `dof` has one value per DoF name. Throws as FrameCsvWriter::Write.
  void Write(int frame, double time, const std::vector<double>& dof, double score);
  // `dof` rounded as written (continue from these when resuming).
  std::vector<double> Rounded(const std::vector<double>& dof) const;

 private:
  FrameCsvWriter writer_;
};

// Writes joints.csv row by row.
class JointsCsvWriter {
 public:
  JointsCsvWriter(const std::string& path, const std::vector<std::string>& joint_names,
                  FrameCsvWriter::Mode mode = FrameCsvWriter::Mode::kCreate);
  // `centres` has one entry per joint name (metres).
  void Write(int frame, double time, const std::vector<glm::dvec3>& centres);

 private:
  FrameCsvWriter writer_;
};

// Reads pose.csv: the last column must be "score". Errors as ReadFrameCsv,
// plus InputError(path, "line 1", ...) for a missing score column.
PoseTable ReadPoseCsv(const std::string& path);
// Throws InputError "<path>: line 1: column <n>: ..." naming the first DoF
// column of a pose CSV that differs from `model_dof_names` (missing, extra,
// or another name), so a pose is never read into the wrong DoF.
void RequireDofColumns(const std::string& path, const std::vector<std::string>& dof_names,
                       const std::vector<std::string>& model_dof_names);
// Reads joints.csv: value columns must come in <name>_x, _y, _z triples.
JointsTable ReadJointsCsv(const std::string& path);

// InspectFrameCsvResume for pose.csv / joints.csv with this run's names:
// the rows a resumed run keeps, nothing changed yet (CutForResume(path,
// cut_to) cuts the file to them); `last_frame` as in ResumePoint.
struct PoseResume {
  PoseTable table;
  std::optional<int> last_frame;
  bool dropped_partial_line = false;
  std::optional<std::uintmax_t> cut_to;
};
PoseResume InspectPoseCsvResume(const std::string& path, const std::vector<std::string>& dof_names,
                                std::optional<int> keep_through = std::nullopt, int translation_count = 3);
struct JointsResume {
  JointsTable table;
  std::optional<int> last_frame;
  bool dropped_partial_line = false;
  std::optional<std::uintmax_t> cut_to;
};
JointsResume InspectJointsCsvResume(const std::string& path, const std::vector<std::string>& joint_names,
                                    std::optional<int> keep_through = std::nullopt);

}  // namespace ellitrack::io
