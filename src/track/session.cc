#include "track/session.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "body/model_io.h"
#include "core/error.h"
#include "track/lighting_toml.h"
#include "track/toml_fields.h"

namespace ellitrack::track {

namespace {

namespace fs = std::filesystem;

// `p` relative to the session directory (absolute paths unchanged); empty stays empty.
std::string Resolve(const std::string& dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(dir) / p).lexically_normal().string();
}

void ParseCameras(const Fields& top, Session& s) {
  const toml::array* cams = top.Tables("camera");
  if (!cams) top.Fail("camera", "at least one [[camera]] with its input is required");
  for (std::size_t i = 0; i < cams->size(); ++i) {
    const Fields f(*cams->get(i)->as_table(), s.file, "camera[" + std::to_string(i) + "]");
    f.CheckKeys({"name", "input", "first_index", "background", "digitised"});
    SessionCamera c;
    c.name = f.String("name").value_or("");
    const auto input = f.String("input");
    if (!input || input->empty()) f.Fail("input", "required: image directory, printf pattern or video");
    c.input = Resolve(s.dir, *input);
    c.first_index = f.Integer("first_index").value_or(0);
    if (c.first_index < 0) f.Fail("first_index", "must be >= 0");
    c.background = Resolve(s.dir, f.Path("background"));
    c.digitised = Resolve(s.dir, f.Path("digitised"));
    for (std::size_t k = 0; k < s.cameras.size(); ++k)  // a name picks the calibration's camera
      if (!c.name.empty() && s.cameras[k].name == c.name)
        f.Fail("name", "camera '" + c.name + "' is already camera[" + std::to_string(k) + "]");
    s.cameras.push_back(c);
  }
}

void ParseInitial(const Fields& f, Session& s) {
  f.CheckKeys({"pose", "frame"});
  s.initial.pose_csv = Resolve(s.dir, f.Path("pose"));
  s.initial.frame = f.Integer("frame");
  if (s.initial.frame && s.initial.pose_csv.empty()) f.Fail("frame", "needs initial.pose");
  if (s.initial.pose_csv.empty()) {
    int views = 0;
    for (const SessionCamera& c : s.cameras) views += c.digitised.empty() ? 0 : 1;
    if (views < 2)
      f.Fail("pose", "no initial pose: give initial.pose or camera.digitised for >= 2 views (have " +
                         std::to_string(views) + ")");
  }
}

void ParseScore(const Fields& f, Session& s) {
  f.CheckKeys({"rgb", "norm", "background", "uncovered_cost"});
  // Weights are relative (the defaults 1); the bound keeps sums of a frame's
  // pixels (~1e5 units) far from overflowing a double into inf and NaN.
  constexpr double kMaxWeight = 1000.0;
  auto weight = [&](const std::string& key, double fallback) {
    const double v = f.NonNegative(key, fallback);
    if (v > kMaxWeight) f.Fail(key, "must be <= 1000 (weights are relative; the default is 1)");
    return v;
  };
  s.score.weights.rgb = weight("rgb", s.score.weights.rgb);
  s.score.weights.norm = weight("norm", s.score.weights.norm);
  if (s.score.weights.rgb == 0 && s.score.weights.norm == 0)
    f.Fail("rgb", "rgb and norm are both 0: the score would compare nothing");
  s.score.uncovered_cost = f.NonNegative("uncovered_cost", s.score.uncovered_cost);
  s.background = f.Bool("background");
  bool all = true;
  for (const SessionCamera& c : s.cameras) all = all && !c.background.empty();
  if (s.background.value_or(false) && !all) f.Fail("background", "true needs a background for every camera");
  s.score.weights.background = s.background.value_or(all);
  // A pixel's weighted difference is at most 3 rgb + 2 norm: a cost above
  // that (given, and used: no backgrounds) makes covering any pixel pay off
  // whatever its colour.
  const double largest = 3.0 * s.score.weights.rgb + 2.0 * s.score.weights.norm;
  if (f.Number("uncovered_cost") && !s.score.weights.background && s.score.uncovered_cost > largest)
    f.Fail("uncovered_cost", "must be <= 3 rgb + 2 norm (" + track::ShortestDouble(largest) +
                                 "), a pixel's largest weighted difference");
}

void ParsePrediction(const Fields& f, Session& s) {
  f.CheckKeys({"space", "max_change_m", "max_change_deg", "hold"});
  if (const auto space = f.String("space")) {
    if (*space == "rotations")
      s.prediction.space = PredictionSpace::kRotations;
    else if (*space == "angles")
      s.prediction.space = PredictionSpace::kAngles;
    else
      f.Fail("space", "must be \"rotations\" or \"angles\", not \"" + *space + "\"");
  }
  s.prediction.max_change_m = f.NonNegative("max_change_m", s.prediction.max_change_m);
  s.prediction.max_change_deg = f.NonNegative("max_change_deg", s.prediction.max_change_deg);
  // DoF or joint names held at the last result (the model is loaded by now); default none.
  if (const auto hold = f.Strings("hold")) s.prediction.hold = ResolveDofList(s.model, f, "hold", *hold);
}

// [refine.split] (docs/session.md) over `fallback`: each key given replaces its value.
LongAxisSplit ParseSplit(const Fields& f, const body::BodyModel& model, const LongAxisSplit& fallback) {
  f.CheckKeys({"turns", "zero", "tolerance", "range_deg"});
  LongAxisSplit split = fallback;
  if (const auto turns = f.Strings("turns")) {
    split.turns.clear();
    for (std::size_t i = 0; i < turns->size(); ++i) {
      const int d = body::FindDof(model, (*turns)[i]);
      if (d < body::kRootDofCount)
        f.Fail("turns[" + std::to_string(i) + "]", "not a joint angle of the model: '" + (*turns)[i] + "'");
      split.turns.push_back(d);
    }
  }
  if (f.table().contains("zero")) {
    const toml::table* zero = f.table().get("zero")->as_table();
    if (!zero) f.Fail("zero", "must be a table of DoF name = weight, e.g. { l_elbow_abduction = 1.0 }");
    split.zero.clear();
    const Fields z(*zero, f.file(), f.Key("zero"));
    for (const auto& [key, value] : *zero) {
      const std::string name(key.str());
      const int d = body::FindDof(model, name);
      if (d < body::kRootDofCount) z.Fail(name, "not a joint angle of the model");
      const double w = z.Positive(name, 1.0);
      split.zero.push_back({d, w});
    }
  }
  split.tolerance = f.NonNegative("tolerance", split.tolerance);
  split.range_deg = f.Positive("range_deg", split.range_deg);
  if (split.range_deg > 180) f.Fail("range_deg", "must be <= 180");
  return split;
}

// [refine.root_search] over the defaults (track/root_search.h).
RootSearchOptions ParseRootSearch(const Fields& f, RootSearchOptions o) {
  f.CheckKeys({"generations", "population", "sigma", "unit_m", "unit_deg"});
  if (const auto g = f.Integer("generations")) {
    if (*g < 0) f.Fail("generations", "must be >= 0");
    o.generations = static_cast<int>(*g);
  }
  if (const auto p = f.Integer("population")) {
    if (*p < 4) f.Fail("population", "must be >= 4");
    o.population = static_cast<int>(*p);
  }
  o.sigma = f.Positive("sigma", o.sigma);
  o.unit_m = f.Positive("unit_m", o.unit_m);
  o.unit_deg = f.Positive("unit_deg", o.unit_deg);
  return o;
}

// After the schedule: first_round must be one of its rounds.
void ParseRefine(const Fields& f, Session& s) {
  f.CheckKeys({"passes", "first_round", "smoothness", "sweeps", "split", "repeats", "root_search", "extrapolate_ends",
               "cubic_starts"});
  s.refine.extrapolate_ends = f.Bool("extrapolate_ends").value_or(s.refine.extrapolate_ends);
  s.refine.cubic_starts = f.Bool("cubic_starts").value_or(s.refine.cubic_starts);
  if (f.table().contains("root_search")) {
    if (!f.table().get("root_search")->is_table()) f.Fail("root_search", "must be a table ([refine.root_search])");
    const Fields rs(*f.table().get("root_search")->as_table(), f.file(), f.Key("root_search"));
    s.refine.root_search = ParseRootSearch(rs, s.refine.root_search);
  }
  if (const auto repeats = f.Integer("repeats")) {
    if (*repeats < 1) f.Fail("repeats", "must be >= 1");
    s.refine.repeats = *repeats;
  }
  s.refine.split = DefaultSplit(s.model);
  if (f.table().contains("split")) {
    if (!f.table().get("split")->is_table()) f.Fail("split", "must be a table ([refine.split])");
    const Fields split(*f.table().get("split")->as_table(), f.file(), f.Key("split"));
    s.refine.split = ParseSplit(split, s.model, s.refine.split);
  }
  if (const auto sweeps = f.Integer("sweeps")) {
    if (*sweeps < 0) f.Fail("sweeps", "must be >= 0");
    s.refine.sweeps = *sweeps;
  }
  if (const auto values = f.Numbers("smoothness")) {
    for (double v : *values)
      if (!(v >= 0) || !std::isfinite(v)) f.Fail("smoothness", "values must be finite and >= 0");
    s.refine.smoothness = *values;
  }
  if (const auto passes = f.Integer("passes")) {
    if (*passes < 0) f.Fail("passes", "must be >= 0");
    s.refine.passes = *passes;
  }
  if (s.schedule.rounds.empty()) {  // (ParseSchedule refuses an empty round list; kept for safety)
    s.refine.passes = 0;
    return;
  }
  // Default: the second round (after round 0's scans and hedges), the only one of a one-round schedule.
  s.refine.first_round = s.schedule.rounds.size() > 1 ? 1 : 0;
  if (const auto first = f.Integer("first_round")) s.refine.first_round = *first;
  if (s.refine.first_round < 0 || static_cast<std::size_t>(s.refine.first_round) >= s.schedule.rounds.size())
    f.Fail("first_round", "must be a round of the schedule (0.." + std::to_string(s.schedule.rounds.size() - 1) + ")");
}

void ParseOutput(const Fields& f, Session& s) {
  f.CheckKeys({"folder", "images", "montage", "montage_scale", "sensitivity"});
  const std::string folder = f.Path("folder");
  s.output.folder = Resolve(s.dir, folder.empty() ? "ellitrack_out" : folder);
  s.output.images = f.FrameRangeText("images").value_or("");
  if (f.FrameRangeText("images") && s.output.images.empty()) f.Fail("images", "must not be empty (leave the key out for none)");
  s.output.montage = f.Bool("montage").value_or(true);
  s.output.montage_scale = f.Positive("montage_scale", s.output.montage_scale);
  if (s.output.montage_scale > 1) f.Fail("montage_scale", "must be in (0, 1]");
  s.output.sensitivity = f.Bool("sensitivity").value_or(s.output.sensitivity);
}

// Model: the `model` key relative to the session, else assets/models/adult.toml
// next to the session, else `default_model`.
void LoadBodyModel(const Fields& top, const std::string& default_model, Session& s) {
  if (const std::string m = top.Path("model"); !m.empty()) {
    s.model_file = Resolve(s.dir, m);
    if (!fs::exists(s.model_file)) top.Fail("model", "no such file '" + s.model_file + "'");
  } else {
    const std::string local = Resolve(s.dir, "assets/models/adult.toml");
    s.model_file = fs::exists(local) ? local : default_model;
  }
  s.model = body::LoadModel(s.model_file);
}

}  // namespace

Session ParseSession(const std::string& toml_text, const std::string& path, const std::string& default_model) {
  Session s;
  s.file = path;
  s.dir = fs::path(path).parent_path().string();
  toml::table doc;
  try {
    doc = toml::parse(toml_text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << "line " << e.source().begin.line;
    throw InputError(path, where.str(), std::string(e.description()));
  }
  const Fields top(doc, path, "");
  top.CheckKeys({"calibration", "calibration_format", "model", "frames", "fps", "fields", "camera", "initial",
                 "lighting", "score", "prediction", "track", "refine", "output"});
  const auto calib = top.String("calibration");
  if (!calib || calib->empty()) top.Fail("calibration", "required: the camera calibration file");
  s.calibration = Resolve(s.dir, *calib);
  if (const auto fmt = top.String("calibration_format"))
    s.calibration_format = camera::ParseCalibFormat(*fmt, path, "calibration_format");
  s.frames = top.FrameRangeText("frames").value_or(":");
  if (const auto fps = top.Number("fps")) {
    if (!(*fps >= 1e-3 && *fps <= 1e6)) top.Fail("fps", "must be 0.001 .. 1e6 frames per second");
    s.fps = *fps;
  }
  if (const auto fields = top.String("fields")) {
    try {
      s.fields = io::ParseFieldOrder(*fields);
    } catch (const InvalidArgument&) {
      top.Fail("fields", "must be \"top\" or \"bottom\", not '" + *fields + "'");
    }
  }
  ParseCameras(top, s);
  const toml::table empty;
  ParseInitial(Fields(top.SubTable("initial", empty), path, "initial"), s);
  s.default_lights = !ParseLighting(Fields(top.SubTable("lighting", empty), path, "lighting"), s.lighting);
  ParseScore(Fields(top.SubTable("score", empty), path, "score"), s);
  ParseOutput(Fields(top.SubTable("output", empty), path, "output"), s);
  LoadBodyModel(top, default_model, s);
  ParsePrediction(Fields(top.SubTable("prediction", empty), path, "prediction"), s);
  s.schedule = ParseSchedule(top.SubTable("track", empty), s.model, path, "track");
  s.schedule_text = FormatSchedule(s.schedule, s.model);
  ParseRefine(Fields(top.SubTable("refine", empty), path, "refine"), s);
  return s;
}

Session LoadSession(const std::string& path, const std::string& default_model) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "", "is a folder, not a session file (TOML)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read the session file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSession(text.str(), path, default_model);
}

}  // namespace ellitrack::track
