#include "track/schedule.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>

#include "core/error.h"
#include "track/toml_fields.h"

namespace ellitrack::track {

namespace {

int SegmentOrThrow(const body::BodyModel& model, const std::string& name) {
  const int s = model.FindSegment(name);
  if (s < 0) throw InvalidArgument("default schedule: the model has no segment '" + name + "'");
  return s;
}

// Removes DoF that are not free, keeping order and dropping duplicates.
std::vector<int> FreeOnly(const std::vector<int>& dofs, const std::vector<bool>& free) {
  std::vector<int> out;
  for (int d : dofs)
    if (free[static_cast<std::size_t>(d)] && std::find(out.begin(), out.end(), d) == out.end()) out.push_back(d);
  return out;
}

Round ParseRound(const Fields& f, const Round& fallback) {
  Round r = fallback;
  f.CheckKeys({"level", "step_scale", "method", "min_step_scale", "shrink", "pattern_moves", "whole_body", "stages"});
  if (const auto stages = f.Strings("stages")) r.stages = *stages;
  r.whole_body = f.Bool("whole_body").value_or(r.whole_body);
  if (const auto level = f.Number("level")) {
    if (*level != static_cast<int>(*level) || *level < 0 || *level > 2) f.Fail("level", "must be 0, 1 or 2");
    r.level = static_cast<int>(*level);
  }
  r.step_scale = f.Positive("step_scale", r.step_scale);
  if (const auto m = f.String("method")) {
    if (*m == "pattern") r.method = Method::kPattern;
    else if (*m == "single") r.method = Method::kSingle;
    else f.Fail("method", "must be \"pattern\" or \"single\", not '" + *m + "'");
  }
  r.min_step_scale = f.Positive("min_step_scale", r.min_step_scale);
  if (r.min_step_scale > 1) f.Fail("min_step_scale", "must be in (0, 1]");
  r.shrink = f.Positive("shrink", r.shrink);
  if (r.shrink >= 1) f.Fail("shrink", "must be in (0, 1)");
  r.pattern_moves = f.Bool("pattern_moves").value_or(r.pattern_moves);
  return r;
}

// Stage with its DoF not yet filtered by `free`.
Stage ParseStage(const Fields& f, const body::BodyModel& model) {
  f.CheckKeys({"name", "dofs", "segments", "step_m", "step_deg", "pairs", "isolated", "aimed", "scan", "scan_rotation", "scan_step_deg",
               "scan_range_deg"});
  Stage s;
  s.name = f.String("name").value_or("");
  const auto dofs = f.Strings("dofs");  // may be empty: a stage that only adds segments
  if (!dofs) f.Fail("dofs", "missing (the DoF the stage optimises; [] for none)");
  s.dofs = ResolveDofList(model, f, "dofs", *dofs);
  const auto segments = f.Strings("segments").value_or(std::vector<std::string>{});
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const int seg = model.FindSegment(segments[i]);
    if (seg < 0) f.Fail("segments[" + std::to_string(i) + "]", "unknown segment '" + segments[i] + "'");
    s.segments.push_back(seg);
  }
  s.step_m = f.Positive("step_m", s.step_m);
  s.step_deg = f.Positive("step_deg", s.step_deg);
  s.pairs = f.Bool("pairs").value_or(false);
  s.isolated = f.Bool("isolated").value_or(false);
  s.aimed = f.Bool("aimed").value_or(false);
  const auto scan = f.Strings("scan").value_or(std::vector<std::string>{});
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const int seg = model.FindSegment(scan[i]);
    if (seg <= 0) f.Fail("scan[" + std::to_string(i) + "]", "unknown segment (or the root) '" + scan[i] + "'");
    s.scan.push_back(seg);
  }
  s.scan_rotation = f.Bool("scan_rotation").value_or(s.scan_rotation);
  s.scan_step_deg = f.Positive("scan_step_deg", s.scan_step_deg);
  if (s.scan_step_deg < 0.5) f.Fail("scan_step_deg", "must be >= 0.5 (the grid is one batch)");
  s.scan_range_deg = f.NonNegative("scan_range_deg", s.scan_range_deg);
  return s;
}

}  // namespace

bool Round::Runs(const std::string& stage_name) const {
  return stages.empty() || std::find(stages.begin(), stages.end(), stage_name) != stages.end();
}

std::uint64_t Schedule::RenderedSegments(std::size_t round, std::size_t k) const {
  std::uint64_t mask = 0;
  const bool all = round < rounds.size() ? rounds[round].whole_body : true;
  for (std::size_t i = 0; i < stages.size() && (all || i <= k); ++i)
    for (int s : stages[i].segments) mask |= std::uint64_t{1} << s;
  return mask;
}

std::vector<int> Schedule::FreeDofs() const {
  std::vector<int> out;
  for (std::size_t d = 0; d < free.size(); ++d)
    if (free[d]) out.push_back(static_cast<int>(d));
  return out;
}

std::vector<int> ResolveDofs(const body::BodyModel& model, const std::string& name) {
  if (name == "root") return {0, 1, 2, 3, 4, 5};
  if (const int d = body::FindDof(model, name); d >= 0) return {d};
  for (int s = 1; s < model.SegmentCount(); ++s) {
    if (model.segments[static_cast<std::size_t>(s)].joint.name == name) {
      const int first = body::JointDofIndex(s);
      return {first, first + 1, first + 2};
    }
  }
  return {};
}

std::vector<int> ResolveDofList(const body::BodyModel& model, const Fields& f, const std::string& key,
                                const std::vector<std::string>& names) {
  std::vector<int> out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::vector<int> d = ResolveDofs(model, names[i]);
    if (d.empty()) f.Fail(key + "[" + std::to_string(i) + "]", "unknown DoF or joint '" + names[i] + "'");
    out.insert(out.end(), d.begin(), d.end());
  }
  return out;
}

Schedule DefaultSchedule(const body::BodyModel& model) {
  struct Def {
    const char* name;
    std::vector<const char*> segments;      // rendered from this stage on
    std::vector<const char*> dof_segments;  // segments whose joints it optimises
    bool root, pairs, all = false;
    std::vector<const char*> scan = {};  // segments whose joints the first round scans
  };
  const std::vector<Def> defs = {
      {"root", {"pelvis", "abdomen", "thorax"}, {}, true, true},
      {"spine", {}, {"abdomen", "thorax"}, false, false},
      {"arms", {"l_clavicle", "r_clavicle", "l_upper_arm", "r_upper_arm", "l_forearm", "r_forearm"},
       {"l_clavicle", "r_clavicle", "l_upper_arm", "r_upper_arm", "l_forearm", "r_forearm"}, false, false, false,
       {"l_upper_arm", "r_upper_arm", "l_forearm", "r_forearm"}},
      {"legs", {"l_thigh", "r_thigh", "l_shank", "r_shank"}, {"l_thigh", "r_thigh", "l_shank", "r_shank"}, false, false,
       false, {"l_thigh", "r_thigh", "l_shank", "r_shank"}},
      {"head", {"head"}, {"head"}, false, false, false, {"head"}},
      {"hands", {"l_hand", "r_hand"}, {"l_hand", "r_hand"}, false, false, false, {"l_hand", "r_hand"}},
      {"feet", {"l_foot", "r_foot"}, {"l_foot", "r_foot"}, false, false, false, {"l_foot", "r_foot"}},
      {"body", {}, {}, false, false, true},
  };
  Schedule sched;
  sched.free.assign(static_cast<std::size_t>(model.DofCount()), true);
  for (const Def& def : defs) {
    Stage st;
    st.name = def.name;
    st.pairs = def.pairs;
    st.isolated = def.all;
    st.aimed = def.all;
    for (const char* seg : def.scan) st.scan.push_back(SegmentOrThrow(model, seg));
    if (def.root) st.dofs = {0, 1, 2, 3, 4, 5};
    if (def.all)
      for (int d = 0; d < model.DofCount(); ++d) st.dofs.push_back(d);
    for (const char* seg : def.segments) st.segments.push_back(SegmentOrThrow(model, seg));
    for (const char* seg : def.dof_segments) {
      const int first = body::JointDofIndex(SegmentOrThrow(model, seg));
      for (int a = 0; a < body::kAnglesPerJoint; ++a) st.dofs.push_back(first + a);
    }
    sched.stages.push_back(std::move(st));
  }
  sched.rounds = {Round{2, 1.0, Method::kPattern, 0.25, 0.5, false, false}, Round{1, 0.5, Method::kPattern, 0.25, 0.5, false, false},
                  Round{0, 0.25, Method::kSingle, 0.25, 0.5, false, false}};
  return sched;
}

Schedule ParseSchedule(const toml::table& table, const body::BodyModel& model, const std::string& file,
                       const std::string& prefix) {
  const Fields top(table, file, prefix);
  top.CheckKeys({"fixed", "max_evaluations", "branch_check", "min_body_px", "round", "stage"});
  Schedule sched = DefaultSchedule(model);
  if (const auto fixed = top.Strings("fixed"))
    for (int d : ResolveDofList(model, top, "fixed", *fixed)) sched.free[static_cast<std::size_t>(d)] = false;
  if (const auto me = top.Number("max_evaluations")) {
    if (!(*me >= 1) || *me != std::floor(*me)) top.Fail("max_evaluations", "must be a whole number >= 1");
    sched.max_evaluations = static_cast<long>(*me);
  }
  sched.branch_check = top.Bool("branch_check").value_or(sched.branch_check);
  sched.min_body_px = top.NonNegative("min_body_px", sched.min_body_px);
  if (const toml::array* rounds = top.Tables("round")) {
    sched.rounds.clear();
    const Round fallback = DefaultSchedule(model).rounds.front();
    for (std::size_t i = 0; i < rounds->size(); ++i)
      sched.rounds.push_back(
          ParseRound(Fields(*rounds->get(i)->as_table(), file, top.Key("round[" + std::to_string(i) + "]")), fallback));
  }
  if (const toml::array* stages = top.Tables("stage")) {
    sched.stages.clear();
    for (std::size_t i = 0; i < stages->size(); ++i) {
      const Fields f(*stages->get(i)->as_table(), file, top.Key("stage[" + std::to_string(i) + "]"));
      Stage s = ParseStage(f, model);
      if (s.name.empty()) s.name = "stage" + std::to_string(i);
      for (std::size_t k = 0; k < sched.stages.size(); ++k)  // names are what round.stages refers to
        if (sched.stages[k].name == s.name)
          f.Fail("name", "'" + s.name + "' already names stage[" + std::to_string(k) + "]");
      sched.stages.push_back(std::move(s));
    }
  }
  // Each round's stage names, checked against the final stage list (the
  // [[stage]] tables may follow the rounds, or be the default ones).
  if (const toml::array* rounds = top.Tables("round"))
    for (std::size_t i = 0; i < rounds->size(); ++i) {
      const Fields f(*rounds->get(i)->as_table(), file, top.Key("round[" + std::to_string(i) + "]"));
      const std::vector<std::string>& names = sched.rounds[i].stages;
      if (f.Strings("stages") && names.empty()) f.Fail("stages", "must name at least one stage (omit the key for all)");
      for (std::size_t j = 0; j < names.size(); ++j)
        if (std::none_of(sched.stages.begin(), sched.stages.end(), [&](const Stage& st) { return st.name == names[j]; }))
          f.Fail("stages[" + std::to_string(j) + "]", "unknown stage '" + names[j] + "'");
    }
  for (Stage& s : sched.stages) s.dofs = FreeOnly(s.dofs, sched.free);
  return sched;
}

std::string FormatSchedule(const Schedule& schedule, const body::BodyModel& model) {
  const std::vector<std::string> dof_names = body::DofNames(model);
  toml::table out;
  toml::array fixed;
  for (std::size_t d = 0; d < schedule.free.size() && d < dof_names.size(); ++d)
    if (!schedule.free[d]) fixed.push_back(dof_names[d]);
  out.insert("fixed", fixed);
  out.insert("max_evaluations", static_cast<std::int64_t>(schedule.max_evaluations));
  out.insert("branch_check", schedule.branch_check);
  out.insert("min_body_px", schedule.min_body_px);
  toml::array rounds;
  for (const Round& r : schedule.rounds) {
    rounds.push_back(toml::table{{"level", r.level},
                                 {"step_scale", r.step_scale},
                                 {"method", r.method == Method::kPattern ? "pattern" : "single"},
                                 {"min_step_scale", r.min_step_scale},
                                 {"shrink", r.shrink},
                                 {"pattern_moves", r.pattern_moves},
                                 {"whole_body", r.whole_body}});
    if (!r.stages.empty()) {
      toml::array names;
      for (const std::string& n : r.stages) names.push_back(n);
      rounds.back().as_table()->insert("stages", names);
    }
  }
  out.insert("round", rounds);
  toml::array stages;
  for (const Stage& st : schedule.stages) {
    toml::array dofs, segments;
    for (int d : st.dofs) dofs.push_back(dof_names.at(static_cast<std::size_t>(d)));
    for (int seg : st.segments) segments.push_back(model.segments.at(static_cast<std::size_t>(seg)).name);
    toml::array scan;
    for (int seg : st.scan) scan.push_back(model.segments.at(static_cast<std::size_t>(seg)).name);
    stages.push_back(toml::table{{"name", st.name},
                                 {"dofs", dofs},
                                 {"segments", segments},
                                 {"step_m", st.step_m},
                                 {"step_deg", st.step_deg},
                                 {"pairs", st.pairs},
                                 {"isolated", st.isolated},
                                 {"aimed", st.aimed},
                                 {"scan", scan},
                                 {"scan_rotation", st.scan_rotation},
                                 {"scan_step_deg", st.scan_step_deg},
                                 {"scan_range_deg", st.scan_range_deg}});
  }
  out.insert("stage", stages);
  std::ostringstream os;
  os << out << "\n";
  return os.str();
}

Schedule ParseScheduleText(const std::string& toml_text, const body::BodyModel& model, const std::string& file) {
  toml::table table;
  try {
    table = toml::parse(toml_text, file);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << file << ":" << e.source().begin.line << ": " << e.description();
    throw InputError(os.str());
  }
  return ParseSchedule(table, model, file);
}

}  // namespace ellitrack::track
