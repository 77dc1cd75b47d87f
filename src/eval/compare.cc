#include "eval/compare.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <utility>

#include "body/rotation.h"
#include "core/error.h"
#include "io/frame_csv.h"

namespace ellitrack::eval {
namespace {

constexpr const char* kFormat = "ellitrack-compare";
constexpr int kVersion = 1;

// Pairs of (tracked row, reference row) with equal frame numbers, in frame order.
struct FrameMatch {
  std::vector<std::pair<std::size_t, std::size_t>> rows;
  std::vector<int> frames;
  int tracked_only = 0;
  int reference_only = 0;
};

template <typename Row>
FrameMatch MatchFrames(const std::vector<Row>& tracked, const std::vector<Row>& reference,
                       const std::string& tracked_file, const std::string& reference_file) {
  std::map<int, std::size_t> ref_index;
  for (std::size_t i = 0; i < reference.size(); ++i)
    if (!ref_index.emplace(reference[i].frame, i).second)
      throw InputError(reference_file, "frame", "frame " + std::to_string(reference[i].frame) + " appears twice");
  std::set<int> tracked_frames;
  for (const Row& r : tracked)
    if (!tracked_frames.insert(r.frame).second)
      throw InputError(tracked_file, "frame", "frame " + std::to_string(r.frame) + " appears twice");
  FrameMatch m;
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    const auto it = ref_index.find(tracked[i].frame);
    if (it == ref_index.end()) {
      ++m.tracked_only;
      continue;
    }
    m.rows.emplace_back(i, it->second);
    m.frames.push_back(tracked[i].frame);
  }
  // Frame numbers are unique (checked above) and increasing in files; sort anyway for tables built in memory.
  std::vector<std::size_t> order(m.rows.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return m.frames[a] < m.frames[b]; });
  FrameMatch sorted{{}, {}, m.tracked_only, static_cast<int>(reference.size() - m.rows.size())};
  for (std::size_t i : order) sorted.rows.push_back(m.rows[i]), sorted.frames.push_back(m.frames[i]);
  if (sorted.rows.empty()) {
    // Frames are matched by number: say which numbers each file has.
    auto span = [](const std::vector<Row>& rows) {
      return rows.empty() ? std::string("none")
                          : "frames " + std::to_string(rows.front().frame) + ".." + std::to_string(rows.back().frame);
    };
    throw InputError(tracked_file, "",
                     "no frame in common with '" + reference_file + "' (" + std::to_string(tracked.size()) + " rows, " +
                         span(tracked) + ", and " + std::to_string(reference.size()) + " rows, " + span(reference) +
                         "; rows are matched by their frame number)");
  }
  return sorted;
}

int IndexOf(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

// Column indices of `selected` in both name lists; the common names when `selected` is empty.
struct Selection {
  std::vector<std::string> names;
  std::vector<int> tracked, reference;
  std::vector<std::string> tracked_only, reference_only;  // without a selection: the names one file lacks
};

Selection Select(const std::vector<std::string>& tracked_names, const std::vector<std::string>& reference_names,
                 const std::vector<std::string>& selected, const std::string& what, const std::string& tracked_file,
                 const std::string& reference_file) {
  Selection s;
  if (selected.empty()) {
    for (const std::string& name : reference_names) {
      const int t = IndexOf(tracked_names, name);
      if (t < 0) continue;
      s.names.push_back(name);
      s.tracked.push_back(t);
      s.reference.push_back(IndexOf(reference_names, name));
    }
    if (s.names.empty())
      throw InputError(tracked_file, "line 1", "no " + what + " in common with '" + reference_file + "'");
    for (const std::string& name : tracked_names)
      if (IndexOf(reference_names, name) < 0) s.tracked_only.push_back(name);
    for (const std::string& name : reference_names)
      if (IndexOf(tracked_names, name) < 0) s.reference_only.push_back(name);
    return s;
  }
  for (const std::string& name : selected) {
    const int r = IndexOf(reference_names, name);
    if (r < 0) throw InputError(reference_file, "line 1", "no " + what + " '" + name + "'");
    const int t = IndexOf(tracked_names, name);
    if (t < 0) throw InputError(tracked_file, "line 1", "no " + what + " '" + name + "'");
    if (IndexOf(s.names, name) >= 0) throw InvalidArgument("--vars: " + what + " '" + name + "' requested twice");
    s.names.push_back(name);
    s.tracked.push_back(t);
    s.reference.push_back(r);
  }
  return s;
}

[[noreturn]] void ThrowNaN(const std::string& file, int frame, const std::string& column) {
  throw InputError(file, "frame " + std::to_string(frame) + " column " + column, "no value (NaN)");
}

std::string FormatNumber(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string s = buffer;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // no "-0.0"
  return s;
}

std::string FramesText(const std::vector<int>& frames) {
  std::string s = std::to_string(frames.size()) + (frames.size() == 1 ? " frame" : " frames");
  if (frames.size() == 1) return s + " (" + std::to_string(frames.front()) + ")";
  return s + " (" + std::to_string(frames.front()) + ".." + std::to_string(frames.back()) + ")";
}

std::string Header(const std::string& tracked, const std::string& reference, const std::vector<int>& frames,
                   int tracked_only, int reference_only, const std::vector<std::string>& tracked_columns = {},
                   const std::vector<std::string>& reference_columns = {}) {
  std::string s = "compared " + FramesText(frames) + " of " + tracked + " with " + reference;
  if (tracked_only > 0) s += "; " + std::to_string(tracked_only) + " tracked frames not in the reference";
  if (reference_only > 0) s += "; " + std::to_string(reference_only) + " reference frames not tracked";
  s += "\n";
  // Columns one file lacks are left out; say which.
  for (const auto& [columns, file] : {std::pair{&tracked_columns, &tracked}, std::pair{&reference_columns, &reference}}) {
    if (columns->empty()) continue;
    s += "not compared (only in " + *file + "):";
    for (std::size_t i = 0; i < columns->size(); ++i) s += (i == 0 ? " " : ", ") + (*columns)[i];
    s += "\n";
  }
  return s;
}

// Left-aligned first columns, right-aligned numbers, two spaces between columns.
std::string Layout(const std::vector<std::vector<std::string>>& rows, int left_columns) {
  std::vector<std::size_t> width;
  for (const auto& row : rows) {
    width.resize(std::max(width.size(), row.size()), 0);
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string pad(width[c] - row[c].size(), ' ');
      if (c > 0) line += "  ";
      line += static_cast<int>(c) < left_columns ? row[c] + pad : pad + row[c];
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

}  // namespace

const char* UnitName(Unit unit) { return unit == Unit::kMillimetre ? "mm" : "deg"; }

bool IsPositionVariable(const std::string& dof_name) {
  return dof_name == "root_x" || dof_name == "root_y" || dof_name == "root_z";
}

std::string PaperLabel(const std::string& dof_name) {
  static const std::map<std::string, std::string> labels = {
      {"root_x", "pelvis A-P"},
      {"root_y", "pelvis lateral"},
      {"root_z", "pelvis vertical"},
      {"root_somersault", "pelvis somersault"},
      {"root_tilt", "pelvis tilt"},
      {"root_twist", "pelvis twist"},
      {"l_shoulder_abduction", "L-arm abduction"},
      {"r_shoulder_abduction", "R-arm abduction"},
      {"l_shoulder_flexion", "L-arm elevation"},
      {"r_shoulder_flexion", "R-arm elevation"},
      {"l_hip_flexion", "L-thigh elevation"},
      {"r_hip_flexion", "R-thigh elevation"},
      {"l_hip_abduction", "L-thigh abduction"},
      {"r_hip_abduction", "R-thigh abduction"},
      {"l_elbow_flexion", "L-forearm elevation"},
      {"r_elbow_flexion", "R-forearm elevation"},
      {"l_knee_flexion", "L-calf elevation"},
      {"r_knee_flexion", "R-calf elevation"},
  };
  const auto it = labels.find(dof_name);
  return it == labels.end() ? std::string() : it->second;
}

double VariableDifference(const std::string& dof_name, double tracked, double reference) {
  const double d = tracked - reference;
  if (IsPositionVariable(dof_name)) return d;
  return d - 360.0 * std::floor((d + 180.0) / 360.0);
}

PoseComparison ComparePoses(const io::PoseTable& tracked, const io::PoseTable& reference,
                            const std::vector<std::string>& vars, const std::string& tracked_file,
                            const std::string& reference_file) {
  const Selection sel = Select(tracked.dof_names, reference.dof_names, vars, "variable", tracked_file, reference_file);
  const FrameMatch match = MatchFrames(tracked.rows, reference.rows, tracked_file, reference_file);
  PoseComparison out{tracked_file, reference_file, match.frames, match.tracked_only, match.reference_only, {},
                     sel.tracked_only, sel.reference_only};
  for (std::size_t v = 0; v < sel.names.size(); ++v) {
    const std::string& name = sel.names[v];
    const bool position = IsPositionVariable(name);
    const double scale = position ? 1000.0 : 1.0;
    VariableError e{name, position ? Unit::kMillimetre : Unit::kDegree, 0, 0, 0, 0, match.frames.front()};
    double lo = INFINITY, hi = -INFINITY, sum = 0.0, sum_sq = 0.0;
    for (std::size_t m = 0; m < match.rows.size(); ++m) {
      const io::PoseRow& t = tracked.rows[match.rows[m].first];
      const io::PoseRow& r = reference.rows[match.rows[m].second];
      const double tv = t.dof[static_cast<std::size_t>(sel.tracked[v])];
      const double rv = r.dof[static_cast<std::size_t>(sel.reference[v])];
      if (std::isnan(rv)) ThrowNaN(reference_file, r.frame, name);
      if (std::isnan(tv)) ThrowNaN(tracked_file, t.frame, name);
      lo = std::min(lo, rv * scale), hi = std::max(hi, rv * scale);
      const double d = VariableDifference(name, tv, rv) * scale;
      sum += d, sum_sq += d * d;
      if (std::abs(d) > e.max_error) e.max_error = std::abs(d), e.max_error_frame = t.frame;
    }
    const double n = static_cast<double>(match.rows.size());
    e.range = hi - lo;
    e.rms_error = std::sqrt(sum_sq / n);
    e.mean_error = sum / n;
    out.variables.push_back(e);
  }
  return out;
}

JointsComparison CompareJoints(const io::JointsTable& tracked, const io::JointsTable& reference,
                               const std::vector<std::string>& joints, const std::string& tracked_file,
                               const std::string& reference_file) {
  const Selection sel =
      Select(tracked.joint_names, reference.joint_names, joints, "joint", tracked_file, reference_file);
  const FrameMatch match = MatchFrames(tracked.rows, reference.rows, tracked_file, reference_file);
  JointsComparison out{tracked_file, reference_file, match.frames, match.tracked_only, match.reference_only, {},
                       0.0, 0.0, sel.tracked_only, sel.reference_only};
  double all_sq = 0.0;
  for (std::size_t j = 0; j < sel.names.size(); ++j) {
    JointError e{sel.names[j], 0, 0, 0, match.frames.front()};
    double sum = 0.0, sum_sq = 0.0;
    for (const auto& [ti, ri] : match.rows) {
      const io::JointsRow& t = tracked.rows[ti];
      const io::JointsRow& r = reference.rows[ri];
      const glm::dvec3 tc = t.centres[static_cast<std::size_t>(sel.tracked[j])];
      const glm::dvec3 rc = r.centres[static_cast<std::size_t>(sel.reference[j])];
      for (int a = 0; a < 3; ++a) {
        const std::string column = sel.names[j] + (a == 0 ? "_x" : a == 1 ? "_y" : "_z");
        if (std::isnan(rc[a])) ThrowNaN(reference_file, r.frame, column);
        if (std::isnan(tc[a])) ThrowNaN(tracked_file, t.frame, column);
      }
      const double d = glm::length(tc - rc) * 1000.0;
      sum += d, sum_sq += d * d;
      if (d > e.max_mm) e.max_mm = d, e.max_frame = t.frame;
    }
    const double n = static_cast<double>(match.rows.size());
    e.rms_mm = std::sqrt(sum_sq / n);
    e.mean_mm = sum / n;
    all_sq += sum_sq;
    out.max_mm = std::max(out.max_mm, e.max_mm);
    out.joints.push_back(e);
  }
  out.rms_mm = std::sqrt(all_sq / static_cast<double>(match.rows.size() * sel.names.size()));
  return out;
}

std::vector<std::string> VaryingVariables(const io::PoseTable& reference) {
  std::vector<std::string> out;
  for (std::size_t v = 0; v < reference.dof_names.size(); ++v) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& row : reference.rows) lo = std::min(lo, row.dof[v]), hi = std::max(hi, row.dof[v]);
    if (hi > lo) out.push_back(reference.dof_names[v]);
  }
  return out;
}

namespace {

// The three angle names of segment `seg` (the root: somersault, tilt, twist).
std::array<std::string, 3> AngleNames(const body::BodyModel& model, int seg) {
  if (seg == 0) return {body::kRootDofNames[3], body::kRootDofNames[4], body::kRootDofNames[5]};
  const std::string& joint = model.segments[static_cast<std::size_t>(seg)].joint.name;
  return {joint + "_" + body::kAngleNames[0], joint + "_" + body::kAngleNames[1], joint + "_" + body::kAngleNames[2]};
}

std::string JointName(const body::BodyModel& model, int seg) {
  return seg == 0 ? "root" : model.segments[static_cast<std::size_t>(seg)].joint.name;
}

// The segment's long axis in its own frame: towards its first child's joint
// centre, else its tip; nullopt when it has neither (or they coincide with
// the joint centre).
std::optional<glm::dvec3> LongAxis(const body::BodyModel& model, const std::vector<std::vector<int>>& children,
                                   int seg) {
  const body::Segment& s = model.segments[static_cast<std::size_t>(seg)];
  glm::dvec3 a(0.0);
  if (!children[static_cast<std::size_t>(seg)].empty())
    a = model.segments[static_cast<std::size_t>(children[static_cast<std::size_t>(seg)].front())].joint.offset;
  else if (s.tip)
    a = *s.tip;
  if (glm::length(a) < 1e-9) return std::nullopt;
  return glm::normalize(a);
}

// Rotation of segment `seg` in a pose row (parent_from_child; the root's world_from_pelvis).
glm::dmat3 SegmentRotation(const body::BodyModel& model, int seg, const io::PoseRow& row,
                           const std::array<int, 3>& columns, const std::string& file) {
  std::array<double, 3> q{};
  for (std::size_t a = 0; a < 3; ++a) {
    const double v = row.dof[static_cast<std::size_t>(columns[a])];
    if (std::isnan(v)) ThrowNaN(file, row.frame, AngleNames(model, seg)[a]);
    q[a] = body::Radians(v);
  }
  return seg == 0 ? body::RootRotation(q[0], q[1], q[2])
                  : body::JointRotation(model.segments[static_cast<std::size_t>(seg)].joint, q);
}

}  // namespace

OrientationComparison CompareOrientations(const body::BodyModel& model, const io::PoseTable& tracked,
                                          const io::PoseTable& reference, const std::vector<std::string>& segments,
                                          const std::string& tracked_file, const std::string& reference_file,
                                          const std::string& model_file) {
  // The segments asked for (all with their angles in both tables when none).
  std::vector<int> chosen;
  auto has_angles = [&](const io::PoseTable& t, int seg) {
    for (const std::string& n : AngleNames(model, seg))
      if (IndexOf(t.dof_names, n) < 0) return false;
    return true;
  };
  if (segments.empty()) {
    for (int seg = 0; seg < model.SegmentCount(); ++seg)
      if (has_angles(tracked, seg) && has_angles(reference, seg)) chosen.push_back(seg);
    if (chosen.empty())
      throw InputError(tracked_file, "line 1", "no segment's three angles in common with '" + reference_file + "'");
  } else {
    std::vector<bool> wanted(static_cast<std::size_t>(model.SegmentCount()), false);
    for (const std::string& name : segments) {
      int seg = -1;
      for (int k = 0; k < model.SegmentCount() && seg < 0; ++k)
        if (model.segments[static_cast<std::size_t>(k)].name == name || JointName(model, k) == name) seg = k;
      if (seg < 0) throw InputError(model_file, "--vars", "no segment or joint '" + name + "'");
      if (wanted[static_cast<std::size_t>(seg)])
        throw InputError(model_file, "--vars", "segment '" + name + "' requested twice");
      wanted[static_cast<std::size_t>(seg)] = true;
      for (const auto& [table, file] : {std::pair{&reference, &reference_file}, std::pair{&tracked, &tracked_file}})
        for (const std::string& n : AngleNames(model, seg))
          if (IndexOf(table->dof_names, n) < 0) throw InputError(*file, "line 1", "no variable '" + n + "'");
    }
    for (int seg = 0; seg < model.SegmentCount(); ++seg)
      if (wanted[static_cast<std::size_t>(seg)]) chosen.push_back(seg);
  }
  const FrameMatch match = MatchFrames(tracked.rows, reference.rows, tracked_file, reference_file);
  OrientationComparison out{tracked_file, reference_file, match.frames, match.tracked_only, match.reference_only, {}};
  const std::vector<std::vector<int>> children = body::ChildrenOf(model);
  for (int seg : chosen) {
    std::array<int, 3> tc{}, rc{};
    const std::array<std::string, 3> names = AngleNames(model, seg);
    for (std::size_t a = 0; a < 3; ++a) {
      tc[a] = IndexOf(tracked.dof_names, names[a]);
      rc[a] = IndexOf(reference.dof_names, names[a]);
    }
    const std::optional<glm::dvec3> axis = LongAxis(model, children, seg);
    OrientationError e;
    e.segment = model.segments[static_cast<std::size_t>(seg)].name;
    e.joint = JointName(model, seg);
    e.has_direction = axis.has_value();
    e.rotation_max_frame = e.direction_max_frame = match.frames.front();
    double rot_sq = 0.0, dir_sq = 0.0;
    for (std::size_t m = 0; m < match.rows.size(); ++m) {
      const io::PoseRow& t = tracked.rows[match.rows[m].first];
      const io::PoseRow& r = reference.rows[match.rows[m].second];
      const glm::dmat3 rt = SegmentRotation(model, seg, t, tc, tracked_file);
      const glm::dmat3 rr = SegmentRotation(model, seg, r, rc, reference_file);
      const double rot = body::Degrees(body::RotationDistance(rt, rr));
      rot_sq += rot * rot;
      if (rot > e.rotation_max_deg) e.rotation_max_deg = rot, e.rotation_max_frame = t.frame;
      if (axis) {
        const glm::dvec3 dt = rt * *axis, dr = rr * *axis;
        const double dir = body::Degrees(std::atan2(glm::length(glm::cross(dt, dr)), glm::dot(dt, dr)));
        dir_sq += dir * dir;
        if (dir > e.direction_max_deg) e.direction_max_deg = dir, e.direction_max_frame = t.frame;
      }
    }
    const double n = static_cast<double>(match.rows.size());
    e.rotation_rms_deg = std::sqrt(rot_sq / n);
    e.direction_rms_deg = std::sqrt(dir_sq / n);
    out.segments.push_back(e);
  }
  return out;
}

std::vector<std::string> VaryingSegments(const body::BodyModel& model, const io::PoseTable& reference) {
  const std::vector<std::string> varying = VaryingVariables(reference);
  std::vector<std::string> out;
  for (int seg = 0; seg < model.SegmentCount(); ++seg)
    for (const std::string& n : AngleNames(model, seg))
      if (std::find(varying.begin(), varying.end(), n) != varying.end()) {
        out.push_back(model.segments[static_cast<std::size_t>(seg)].name);
        break;
      }
  return out;
}

TableKind DetectTableKind(const std::string& path) {
  const io::FrameTable table = io::ReadFrameCsv(path);
  if (!table.names.empty() && table.names.back() == "score") return TableKind::kPose;
  try {
    io::ReadJointsCsv(path);
  } catch (const InputError&) {  // say what both kinds need, not only the joints table's rule
    throw InputError(path, "line 1",
                     "neither a pose table (its last column is '" + (table.names.empty() ? "" : table.names.back()) +
                         "', not 'score') nor a joints table (columns in <joint>_x,<joint>_y,<joint>_z triples)");
  }
  return TableKind::kJoints;
}

namespace {

const char* KindName(TableKind kind) { return kind == TableKind::kPose ? "pose" : "joints"; }

// Both files must be of kind `want`.
void RequireKinds(const std::string& tracked, const std::string& reference, TableKind want) {
  const TableKind t = DetectTableKind(tracked);
  const TableKind r = DetectTableKind(reference);
  if (t != r)
    throw InputError(tracked, "line 1",
                     std::string("a ") + KindName(t) + " table, but '" + reference + "' is a " + KindName(r) +
                         " table (compare pose.csv with pose.csv, joints.csv with joints.csv)");
  if (t != want) throw InputError(tracked, "line 1", std::string("a ") + KindName(t) + " table, not a " + KindName(want) + " table");
}

}  // namespace

PoseComparison ComparePoseFiles(const std::string& tracked, const std::string& reference,
                                const std::vector<std::string>& vars) {
  RequireKinds(tracked, reference, TableKind::kPose);
  return ComparePoses(io::ReadPoseCsv(tracked), io::ReadPoseCsv(reference), vars, tracked, reference);
}

JointsComparison CompareJointsFiles(const std::string& tracked, const std::string& reference,
                                    const std::vector<std::string>& joints) {
  RequireKinds(tracked, reference, TableKind::kJoints);
  return CompareJoints(io::ReadJointsCsv(tracked), io::ReadJointsCsv(reference), joints, tracked, reference);
}

std::string FormatTable(const PoseComparison& c) {
  std::vector<std::vector<std::string>> rows = {
      {"variable", "paper", "range", "max error", "RMS error", "mean error", "at frame"}};
  for (const VariableError& e : c.variables) {
    const std::string unit = e.unit == Unit::kMillimetre ? " mm" : " deg";
    const int decimals = e.unit == Unit::kMillimetre ? 1 : 2;
    const std::string label = PaperLabel(e.name);
    rows.push_back({e.name, label.empty() ? "-" : label, FormatNumber(e.range, decimals - 1) + unit,
                    FormatNumber(e.max_error, decimals) + unit, FormatNumber(e.rms_error, decimals) + unit,
                    FormatNumber(e.mean_error, decimals) + unit, std::to_string(e.max_error_frame)});
  }
  return Header(c.tracked_file, c.reference_file, c.frames, c.tracked_only, c.reference_only, c.tracked_only_columns,
                c.reference_only_columns) +
         Layout(rows, 2);
}

std::string FormatTable(const JointsComparison& c) {
  std::vector<std::vector<std::string>> rows = {{"joint", "RMS distance", "max distance", "mean distance", "at frame"}};
  for (const JointError& e : c.joints)
    rows.push_back({e.name, FormatNumber(e.rms_mm, 1) + " mm", FormatNumber(e.max_mm, 1) + " mm",
                    FormatNumber(e.mean_mm, 1) + " mm", std::to_string(e.max_frame)});
  rows.push_back({"all", FormatNumber(c.rms_mm, 1) + " mm", FormatNumber(c.max_mm, 1) + " mm", "", ""});
  return Header(c.tracked_file, c.reference_file, c.frames, c.tracked_only, c.reference_only, c.tracked_only_columns,
                c.reference_only_columns) +
         Layout(rows, 1);
}

std::string FormatTable(const OrientationComparison& c) {
  std::vector<std::vector<std::string>> rows = {{"segment", "joint", "rotation RMS", "rotation max", "at frame",
                                                 "long axis RMS", "long axis max", "at frame"}};
  for (const OrientationError& e : c.segments) {
    std::vector<std::string> row = {e.segment, e.joint, FormatNumber(e.rotation_rms_deg, 2) + " deg",
                                    FormatNumber(e.rotation_max_deg, 2) + " deg", std::to_string(e.rotation_max_frame)};
    if (e.has_direction)
      row.insert(row.end(), {FormatNumber(e.direction_rms_deg, 2) + " deg", FormatNumber(e.direction_max_deg, 2) + " deg",
                             std::to_string(e.direction_max_frame)});
    else
      row.insert(row.end(), {"-", "-", "-"});
    rows.push_back(std::move(row));
  }
  return Header(c.tracked_file, c.reference_file, c.frames, c.tracked_only, c.reference_only) + Layout(rows, 2);
}

nlohmann::json ToJson(const PoseComparison& c) {
  nlohmann::json vars = nlohmann::json::array();
  for (const VariableError& e : c.variables)
    vars.push_back({{"name", e.name},
                    {"label", PaperLabel(e.name)},
                    {"unit", UnitName(e.unit)},
                    {"range", e.range},
                    {"max_error", e.max_error},
                    {"rms_error", e.rms_error},
                    {"mean_error", e.mean_error},
                    {"max_error_frame", e.max_error_frame}});
  return {{"format", kFormat},        {"version", kVersion},
          {"kind", "pose"},           {"tracked", c.tracked_file},
          {"reference", c.reference_file}, {"frames", c.frames},
          {"tracked_only", c.tracked_only}, {"reference_only", c.reference_only},
          {"tracked_only_columns", c.tracked_only_columns}, {"reference_only_columns", c.reference_only_columns},
          {"variables", vars}};
}

nlohmann::json ToJson(const JointsComparison& c) {
  nlohmann::json joints = nlohmann::json::array();
  for (const JointError& e : c.joints)
    joints.push_back({{"name", e.name},
                      {"rms_mm", e.rms_mm},
                      {"max_mm", e.max_mm},
                      {"mean_mm", e.mean_mm},
                      {"max_frame", e.max_frame}});
  return {{"format", kFormat},        {"version", kVersion},
          {"kind", "joints"},         {"tracked", c.tracked_file},
          {"reference", c.reference_file}, {"frames", c.frames},
          {"tracked_only", c.tracked_only}, {"reference_only", c.reference_only},
          {"tracked_only_columns", c.tracked_only_columns}, {"reference_only_columns", c.reference_only_columns},
          {"joints", joints},         {"rms_mm", c.rms_mm},
          {"max_mm", c.max_mm}};
}

nlohmann::json ToJson(const OrientationComparison& c) {
  nlohmann::json segments = nlohmann::json::array();
  for (const OrientationError& e : c.segments) {
    nlohmann::json j = {{"segment", e.segment},
                        {"joint", e.joint},
                        {"rotation_rms_deg", e.rotation_rms_deg},
                        {"rotation_max_deg", e.rotation_max_deg},
                        {"rotation_max_frame", e.rotation_max_frame}};
    if (e.has_direction) {
      j["direction_rms_deg"] = e.direction_rms_deg;
      j["direction_max_deg"] = e.direction_max_deg;
      j["direction_max_frame"] = e.direction_max_frame;
    }
    segments.push_back(std::move(j));
  }
  return {{"format", kFormat},        {"version", kVersion},
          {"kind", "orientations"},   {"tracked", c.tracked_file},
          {"reference", c.reference_file}, {"frames", c.frames},
          {"tracked_only", c.tracked_only}, {"reference_only", c.reference_only},
          {"segments", segments}};
}

}  // namespace ellitrack::eval
