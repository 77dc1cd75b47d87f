#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "body/kinematics.h"
#include "core/error.h"
#include "core/folder.h"
#include "io/result_csv.h"
#include "io/summary_json.h"
#include "track/frame_tracker.h"
#include "track/refine.h"
#include "track/refine_journal.h"
#include "track/root_search.h"
#include "track/run.h"
#include "track/run_support.h"
#include "track/session_inputs.h"
#include "track/split.h"

namespace ellitrack::track {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;


// Starts of one pass: RefineStarts over each run of consecutive frames.
std::vector<body::Pose> PassStarts(const body::BodyModel& model, const std::vector<int>& frames,
                                   const std::vector<body::Pose>& poses, PredictionSpace space) {
  std::vector<body::Pose> starts;
  for (const auto& [begin, end] : ConsecutiveRuns(frames)) {
    const std::vector<body::Pose> run(poses.begin() + static_cast<std::ptrdiff_t>(begin),
                                      poses.begin() + static_cast<std::ptrdiff_t>(end));
    for (body::Pose& p : RefineStarts(model, run, space)) starts.push_back(std::move(p));
  }
  return starts;
}

// Writes `path` whole through a temporary file and a rename: a reader (or
// an interrupted run) sees the old file or the new one, never half of one.
template <typename WriteFn>
void ReplaceFile(const std::string& path, WriteFn write) {
  const std::string tmp = path + ".tmp";
  try {
    write(tmp);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw InputError(path, "", "cannot replace the file: " + ec.message());
}

// One refinement's estimates per row of pose.csv.
struct Estimates {
  std::vector<body::Pose> poses;
  std::vector<double> scores;  // the images' frame scores, once a pass has run
  std::vector<std::vector<double>> sensitivity;
};

// Per row, the index in `runs` of the lowest-scoring estimate (ties: the
// first; a NaN score loses to any other).
std::vector<int> PickLowest(const std::vector<const Estimates*>& runs) {
  std::vector<int> pick(runs.empty() ? 0 : runs[0]->poses.size(), 0);
  for (std::size_t i = 0; i < pick.size(); ++i)
    for (std::size_t k = 1; k < runs.size(); ++k) {
      const double best = runs[static_cast<std::size_t>(pick[i])]->scores[i], score = runs[k]->scores[i];
      if (score < best || (std::isnan(best) && !std::isnan(score))) pick[i] = static_cast<int>(k);  // NaN: worst
    }
  return pick;
}

// The rows a refinement starts from: pose.csv's frames, times and poses
// (run_support::PoseAsWritten), checked against the model, its limits and the
// session's frames.
struct SourceRows {
  std::vector<int> frames;
  std::vector<double> times;
  Estimates initial;  // scores 0, no sensitivity yet
};

SourceRows ReadSourceRows(const Session& s, const std::string& source, int frame_count) {
  const io::PoseTable table = io::ReadPoseCsv(source);
  io::RequireDofColumns(source, table.dof_names, body::DofNames(s.model));
  if (table.rows.empty()) throw InputError(source, "line 2", "no rows: nothing to refine (track the session first)");
  SourceRows out;
  const std::vector<body::Limits> limits = body::DofLimits(s.model);
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const io::PoseRow& row = table.rows[i];
    const std::string line = "line " + std::to_string(i + 2);
    if (row.frame < 0 || row.frame >= frame_count)
      throw InputError(source, line, "frame " + std::to_string(row.frame) + " is not among the session's " +
                                         std::to_string(frame_count) + " frames");
    body::Pose pose = run_support::PoseAsWritten(limits, row.dof);
    // As track, render and synth refuse them: a pose no search could reach.
    if (const std::vector<std::string> bad = body::LimitViolations(s.model, pose); !bad.empty())
      throw InputError(source, line + " (frame " + std::to_string(row.frame) + "): " + bad.front(),
                       "outside the model's limits (ellitrack model lists them)");
    out.frames.push_back(row.frame);
    out.times.push_back(row.time);
    out.initial.poses.push_back(std::move(pose));
  }
  out.initial.scores.assign(out.frames.size(), 0.0);
  out.initial.sensitivity.assign(out.frames.size(), {});
  return out;
}

// What decides a refinement's results: a resumed run's journal must match it.
// The images themselves are not digested (reading every frame again would
// cost a pass); their paths, the calibration file and the lights are.
nlohmann::json JournalHeader(const Session& s, const SessionInputs& in, const std::string& source, std::size_t rows,
                             int passes, const std::vector<double>& variants, bool skip_unchanged) {
  return {{"journal", kJournalFormat},
          {"calibration_digest", FileDigest(s.calibration)},
          {"cameras", run_support::CamerasJson(s, in)},
          {"fields", run_support::FieldsName(s)},
          {"lighting", run_support::LightingJson(SessionLighting(s, in.cameras()))},
          {"score", run_support::ScoreJson(s.score)},
          {"sensitivity", s.output.sensitivity},
          {"source_digest", FileDigest(source)},
          {"rows", rows},
          {"model_digest", FileDigest(s.model_file)},
          {"schedule", s.schedule_text},
          {"first_round", s.refine.first_round},
          {"passes", passes},
          {"smoothness", variants},
          {"prediction_space", s.prediction.space == PredictionSpace::kRotations ? "rotations" : "angles"},
          {"prediction_hold", run_support::DofNamesJson(s.model, s.prediction.hold)},
          {"skip_unchanged", skip_unchanged}};
}

// A pass's second start of each row, searched besides its first (the
// neighbours' mean or its own estimate), the lower-scoring estimate kept:
// the ends' extrapolations (refine.extrapolate_ends) and the interior rows'
// cubics (refine.cubic_starts; never the same rows); nullopt for the others.
std::vector<std::optional<body::Pose>> SecondStarts(const Session& s, const std::vector<int>& frames,
                                                    const std::vector<body::Pose>& poses) {
  std::vector<std::optional<body::Pose>> out(poses.size());
  if (s.refine.extrapolate_ends) out = EndStarts(s.model, frames, poses, s.prediction);
  if (s.refine.cubic_starts) {
    std::vector<std::optional<body::Pose>> cubic = CubicStarts(s.model, frames, poses);
    for (std::size_t i = 0; i < out.size(); ++i)
      if (cubic[i]) out[i] = std::move(cubic[i]);
  }
  return out;
}

// Whether row i of `frames` has both neighbours in its run of consecutive
// frames (RefineStarts starts it midway between them; the smoothness prior
// pulls it towards that start).
bool BetweenNeighbours(const std::vector<int>& frames, std::size_t i) {
  return i > 0 && i + 1 < frames.size() && frames[i - 1] + 1 == frames[i] && frames[i + 1] == frames[i] + 1;
}

// A sweep's history of row i, oldest first: the kept estimates of the two
// rows before it in the sweep's direction (for a backward sweep the two after
// it) within its run of consecutive frames, fewer at the run's start: what
// SequenceStart extrapolates from, with time reversed for a backward sweep.
std::vector<body::Pose> SweepHistory(const std::vector<int>& frames, const std::vector<body::Pose>& kept,
                                     std::size_t i, bool backward) {
  const long n = static_cast<long>(frames.size()), step = backward ? 1 : -1;  // towards the rows visited
  const auto adjacent = [&](long j, long from) {
    return j >= 0 && j < n && frames[static_cast<std::size_t>(j)] == frames[static_cast<std::size_t>(from)] + step;
  };
  const long j1 = static_cast<long>(i) + step, j2 = j1 + step;
  std::vector<body::Pose> history;
  if (adjacent(j1, static_cast<long>(i))) {
    if (adjacent(j2, j1)) history.push_back(kept[static_cast<std::size_t>(j2)]);
    history.push_back(kept[static_cast<std::size_t>(j1)]);
  }
  return history;
}

// The journal's entry `k`, which must be row `index` of pass `pass` of
// refinement `variant` (a resumed run replays the entries in run order).
const JournalEntry& ExpectedEntry(const RefineJournal& journal, const std::string& path, std::size_t k, int variant,
                                  int pass, int index) {
  const JournalEntry& e = journal.entries()[k];
  if (e.variant != variant || e.pass != pass || e.index != index)
    throw InputError(path, "line " + std::to_string(k + 2),
                     "refinement " + std::to_string(e.variant) + " pass " + std::to_string(e.pass) + " row " +
                         std::to_string(e.index) + " where refinement " + std::to_string(variant) + " pass " +
                         std::to_string(pass) + " row " + std::to_string(index) + " was expected");
  return e;
}

// [refine.split] by DoF name (summary.json settings).
nlohmann::json SplitJson(const Session& s) {
  const std::vector<std::string> names = body::DofNames(s.model);
  nlohmann::json turns = nlohmann::json::array(), zero = nlohmann::json::object();
  for (int d : s.refine.split.turns) turns.push_back(names.at(static_cast<std::size_t>(d)));
  for (const auto& [d, w] : s.refine.split.zero) zero[names.at(static_cast<std::size_t>(d))] = w;
  return {{"turns", turns}, {"zero", zero}, {"tolerance", s.refine.split.tolerance},
          {"range_deg", s.refine.split.range_deg}};
}

// One post-processing step of the written rows `e`, in place (the split,
// the root search): `improve` is given each row's objective (the images'
// score alone, level 0, every scheduled segment), pose and score (e.scores
// are those image scores, as a pass leaves them) and returns the row's new
// pose and score, whether it changed, and what summary.json records of it.
// A row that changed gets its sensitivity again (output.sensitivity). Stops
// early when `stop` says so. Returns per row `frame`, `score_before`,
// `score` and the step's own fields.
struct RowChange {
  body::Pose pose;
  double score = 0.0;
  bool changed = false;
  nlohmann::json record = nlohmann::json::object();
};
using RowStep = std::function<RowChange(Objective&, const body::Pose&, double, std::uint64_t)>;

nlohmann::json ImproveRows(engine::Engine& engine, const Session& s, SessionInputs& in, const std::vector<int>& frames,
                           Estimates& e, const std::function<bool()>& stop, const RowStep& improve) {
  ScoreOptions images_only = s.score;
  images_only.prior.reset();
  const std::uint64_t all_segments = s.schedule.RenderedSegments(s.schedule.rounds.size(), 0);
  nlohmann::json per_frame = nlohmann::json::array();
  run_support::FramePrefetcher prefetch(in, frames.back() + 1);
  const std::size_t rows = frames.size();
  for (std::size_t i = 0; i < rows && !stop(); ++i) {
    engine.SetImages(prefetch.Get(frames[i], i + 1 < rows ? frames[i + 1] : -1));
    EngineObjective objective(engine, s.model, images_only);
    const double before = e.scores[i];
    RowChange c = improve(objective, e.poses[i], before, all_segments);
    nlohmann::json record = {{"frame", frames[i]}, {"score_before", before}, {"score", c.score}};
    record.update(c.record);
    per_frame.push_back(std::move(record));
    if (!c.changed) continue;
    e.poses[i] = std::move(c.pose);
    e.scores[i] = c.score;
    if (s.output.sensitivity)
      e.sensitivity[i] = DofSensitivity(objective, e.poses[i], e.scores[i], all_segments, 0, s.schedule.FreeDofs(),
                                        SensitivityOptions{});
  }
  return per_frame;
}

// A row's long-axis split (track/split.h).
RowChange SplitRow(const Session& s, Objective& objective, const body::Pose& pose, double score,
                   std::uint64_t segments) {
  const SplitResult split = SplitLongAxis(objective, s.model, s.refine.split, s.schedule.free, pose, score, segments);
  return {split.pose, split.score, split.turns_kept > 0, {{"turns_kept", split.turns_kept}}};
}

// The root search (track/root_search.h) of a row: kept when it scores lower.
RowChange SearchRootRow(const Session& s, Objective& objective, const body::Pose& pose, double score,
                        std::uint64_t segments) {
  const RootSearchResult r = SearchRoot(objective, s.model, s.schedule.free, pose, score, segments, s.refine.root_search);
  return {r.pose, r.score, r.score < score, {{"evaluations", r.evaluations}}};
}

// An earlier run's results in `out` (refined/) moved into out/previous/
// with its journal, replacing what that held. Nothing moves when there are
// no results (a run stopped before its first pass left only a journal:
// previous/ keeps the last run that finished a pass).
void KeepEarlierRun(const fs::path& out) {
  static const std::set<std::string> kNames = {"pose.csv", "joints.csv", "sensitivity.csv", "summary.json",
                                               "journal.jsonl"};
  run_support::KeepEarlierResults(out.string(), {kNames.begin(), kNames.end()}, "earlier refinement",
                                  [](const std::string& name) { return kNames.count(name) > 0; });
}

}  // namespace

RefineSummary RunRefine(const Session& s, const RefineRunOptions& options) {
  using namespace run_support;
  const auto start_time = Clock::now();
  const std::string dir = options.dir.empty() ? s.output.folder : options.dir;
  const std::string source = (fs::path(dir) / "pose.csv").string();
  if (!fs::exists(source)) throw InputError(source, "", "no such file: track the session first (ellitrack track)");
  const int passes = options.passes >= 0 ? options.passes : s.refine.passes;
  if (passes > 0 && s.schedule.rounds.empty())
    throw InputError(s.file, "track.round", "the schedule has no rounds to refine with");
  const Schedule schedule = passes > 0 ? RefineSchedule(s.schedule, s.refine.first_round) : s.schedule;
  const std::vector<double>& variants = options.smoothness.empty() ? s.refine.smoothness : options.smoothness;
  if (variants.empty()) throw InputError(s.file, "refine.smoothness", "needs at least one value");
  for (double v : variants)
    if (!(v >= 0) || !std::isfinite(v)) throw InvalidArgument("refine: smoothness values must be finite and >= 0");

  SessionInputs in(s);
  Warn(options.warn, in.warnings());
  const SourceRows source_rows = ReadSourceRows(s, source, in.frame_count());
  const std::vector<int>& frames = source_rows.frames;
  const std::vector<double>& times = source_rows.times;
  Estimates initial = source_rows.initial;  // each sweep replaces it with its kept estimates
  const int sweeps = options.sweeps >= 0 ? options.sweeps : s.refine.sweeps;
  if (passes == 0 && sweeps == 0)  // before anything is moved or written
    throw InputError(s.file, "refine", "passes and sweeps are both 0 (--passes, --sweeps or the session's refine.passes, "
                                       "refine.sweeps): nothing to refine");
  // The refinements (every smoothness value, the pick, the split) run
  // `repeats` times, each from the rows the one before wrote (split).
  const int repeats = passes <= 0 ? 1 : options.repeats >= 1 ? options.repeats : s.refine.repeats;
  const std::size_t rows = frames.size();
  RefineSummary summary;
  summary.out_dir = (fs::path(dir) / "refined").string();
  summary.frames = static_cast<int>(rows);
  EngineHolder engine = MakeEngine(options.device);
  engine.engine->SetScene(in.views(), SessionLighting(s, in.cameras()));
  summary.device = engine.engine->name();

  // A new run moves an earlier run's files, journal included, into
  // refined/previous/ (replacing what was there): refined/ then holds only
  // this run's results, and a run that fails or is stopped before its first
  // pass loses nothing. A resumed run continues the journal.
  const fs::path out = fs::path(dir) / "refined";
  CreateFolder(out.string(), "refined output folder");
  const std::string journal_path = (out / "journal.jsonl").string();
  nlohmann::json header = JournalHeader(s, in, source, rows, passes, variants, options.skip_unchanged);
  header["sweeps"] = sweeps;
  header["repeats"] = repeats;
  header["extrapolate_ends"] = s.refine.extrapolate_ends;
  // Only when on: a journal written before the key existed resumes as before.
  if (s.refine.cubic_starts) header["cubic_starts"] = true;
  const bool resume = options.resume && fs::exists(journal_path);
  if (options.resume && !resume) Warn(options.warn, {journal_path + ": no journal to resume; refining from the first pass"});
  if (!resume) KeepEarlierRun(out);
  RefineJournal journal = resume ? RefineJournal::Resume(journal_path, header, rows ? initial.poses[0].dof.size() : 0)
                                 : RefineJournal::Create(journal_path, header);
  std::size_t replayed = 0;  // journal entries used so far
  TrackOptions track;
  track.score = s.score;
  if (s.output.sensitivity) track.sensitivity = SensitivityOptions{};
  nlohmann::json json = {{"settings",
                          {{"source", source},
                           {"passes", passes},
                           {"first_round", s.refine.first_round},
                           {"smoothness", variants},
                           {"sweeps", sweeps},
                           {"repeats", repeats},
                           {"extrapolate_ends", s.refine.extrapolate_ends},
                           {"cubic_starts", s.refine.cubic_starts},
                           {"split", SplitJson(s)},
                           {"root_search", {{"generations", s.refine.root_search.generations},
                                            {"population", s.refine.root_search.population},
                                            {"sigma", s.refine.root_search.sigma},
                                            {"unit_m", s.refine.root_search.unit_m},
                                            {"unit_deg", s.refine.root_search.unit_deg}}},
                           {"schedule", s.schedule_text}}},
                         {"device", summary.device},
                         {"passes", nlohmann::json::array()}};

  // The files: per row the lowest-scoring estimate of the finished
  // refinements and the current one; each file replaced whole, summary.json
  // last (it names the passes the other files hold).
  std::vector<Estimates> finished;
  // The rows last written (each row's pick), which the long-axis split ends with.
  Estimates written;
  auto write_rows = [&](const Estimates& e) {
    ReplaceFile((out / "pose.csv").string(), [&](const std::string& path) {
      io::PoseCsvWriter w(path, body::DofNames(s.model));
      for (std::size_t i = 0; i < rows; ++i) w.Write(frames[i], times[i], e.poses[i].dof, e.scores[i]);
    });
    ReplaceFile((out / "joints.csv").string(), [&](const std::string& path) {
      io::JointsCsvWriter w(path, body::PointNames(s.model));
      for (std::size_t i = 0; i < rows; ++i) w.Write(frames[i], times[i], body::JointCentres(s.model, e.poses[i]));
    });
    if (s.output.sensitivity)
      ReplaceFile((out / "sensitivity.csv").string(), [&](const std::string& path) {
        io::FrameCsvWriter w(path, SensitivityColumns(s.model), io::FrameCsvWriter::Mode::kCreate);
        for (std::size_t i = 0; i < rows; ++i) w.Write(frames[i], times[i], e.sensitivity[i]);
      });
    io::WriteFileAtomically((out / "summary.json").string(), json.dump(2) + "\n");
  };
  auto write_files = [&](const Estimates& current) {
    std::vector<const Estimates*> runs;
    for (const Estimates& e : finished) runs.push_back(&e);
    runs.push_back(&current);
    summary.picked = PickLowest(runs);
    written = current;
    for (std::size_t i = 0; i < rows; ++i) {
      const Estimates& from = *runs[static_cast<std::size_t>(summary.picked[i])];
      written.poses[i] = from.poses[i];
      written.scores[i] = from.scores[i];
      written.sensitivity[i] = from.sensitivity[i];
    }
    json["picked"] = summary.picked;
    write_rows(written);
  };

  const int total_passes = sweeps + repeats * passes * static_cast<int>(variants.size());  // progress: the sweeps first
  // One pass's bookkeeping: the estimates it leaves, its records, the rows it improved.
  struct PassState {
    Estimates next;
    nlohmann::json per_frame = nlohmann::json::array();
    int improved = 0;
  };
  // Row i of pass `pass` of refinement `v` from the journal, when the
  // interrupted run had done it; false when it must be searched.
  auto replay = [&](int v, int pass, std::size_t i, PassState& st) {
    if (replayed >= journal.entries().size()) return false;
    const JournalEntry& e = ExpectedEntry(journal, journal_path, replayed, v, pass, static_cast<int>(i));
    st.next.poses[i] = body::Pose{e.pose};
    st.next.scores[i] = e.score;
    st.next.sensitivity[i] = e.sensitivity;
    st.improved += e.improved ? 1 : 0;
    st.per_frame.push_back(e.record);
    ++replayed;
    ++summary.resumed;
    return true;
  };
  // Row i's outcome `r` (searched or skipped): kept, recorded, journaled.
  auto record = [&](int v, int pass, std::size_t i, bool searched, const RefinedFrame& r, PassState& st) {
    st.next.poses[i] = r.result.pose;
    st.next.scores[i] = r.result.score;
    st.next.sensitivity[i] = r.result.sensitivity;
    st.improved += r.improved ? 1 : 0;
    const nlohmann::json rec = {{"frame", frames[i]},
                                {"searched", searched},
                                {"previous_score", r.previous_score},
                                {"score", r.result.score},
                                {"improved", r.improved},
                                {"evaluations", r.result.evaluations},
                                {"wall_s", r.result.wall_s}};
    journal.Append({v, pass, static_cast<int>(i), r.result.pose.dof, r.result.sensitivity, rec});
    st.per_frame.push_back(rec);
  };
  auto stop_requested = [&]() { return options.stop && options.stop->load(); };

  // The sweeps (journal: refinement 0, pass 0, each sweep's rows in its order).
  for (int sweep = 0; sweep < sweeps && rows > 0; ++sweep) {
    if (stop_requested()) {
      summary.interrupted = true;
      break;
    }
    const bool backward = sweep % 2 == 0;
    PassState st{initial};
    FramePrefetcher prefetch(in, frames.back() + 1);
    for (std::size_t n = 0; n < rows; ++n) {
      const std::size_t k = backward ? rows - 1 - n : n;
      if (replay(0, 0, k, st)) continue;
      // Started like a forward frame (with time reversed for a backward
      // sweep) from the kept estimates of the two rows visited before it (a
      // run's first: its own).
      const FrameStart start =
          SequenceStart(s.model, SweepHistory(frames, st.next.poses, k, backward), initial.poses[k], s.prediction, track);
      const int ahead = n + 1 < rows ? frames[backward ? k - 1 : k + 1] : -1;  // read ahead
      engine.engine->SetImages(prefetch.Get(frames[k], ahead));
      record(0, 0, k, true, RefineFrame(*engine.engine, s.model, s.schedule, start.pose, initial.poses[k], start.track), st);
      if (options.progress)
        options.progress({sweep + 1, total_passes, static_cast<int>(n) + 1, static_cast<int>(rows),
                          SecondsSince(start_time)});
      if (stop_requested() && n + 1 < rows) {
        summary.interrupted = true;
        break;
      }
    }
    if (summary.interrupted) break;
    initial = std::move(st.next);
    json["passes"].push_back({{"pass", 0},
                              {"sweep", sweep + 1},
                              {"direction", backward ? "backward" : "forward"},
                              {"improved", st.improved},
                              {"frames", st.per_frame}});
    write_files(initial);
    summary.sweep_improved.push_back(st.improved);
  }

  for (int repeat = 0; repeat < repeats && !summary.interrupted; ++repeat) {
    if (repeat > 0) {  // from the split rows of the repeat before
      initial = written;
      finished.clear();
    }
    for (std::size_t k = 0; k < variants.size() && !summary.interrupted; ++k) {
      const std::size_t v = static_cast<std::size_t>(repeat) * variants.size() + k;  // the journal's refinement index
      const double smoothness = variants[k];
      Estimates cur = initial;
      // The last pass's starts. A frame whose start is the same again (neither
      // neighbour's estimate changed; for the first and last frame, its own) is
      // not searched: the search is deterministic, so it would end where it
      // ended last time, which its estimate already is or beats.
      std::vector<body::Pose> previous_starts;
      // refine.extrapolate_ends and refine.cubic_starts: a second start for some rows.
      std::vector<std::optional<body::Pose>> previous_second_starts;
      for (int pass = 1; pass <= passes; ++pass) {
        if (stop_requested()) {
          summary.interrupted = true;
          break;
        }
        const int pass_number = static_cast<int>(v) * passes + pass;  // over all refinements, 1-based
        const std::vector<body::Pose> starts = PassStarts(s.model, frames, cur.poses, s.prediction.space);
        std::vector<bool> search(rows, true);
        if (options.skip_unchanged)
          for (std::size_t i = 0; i < previous_starts.size(); ++i) search[i] = starts[i].dof != previous_starts[i].dof;
        // The second starts, skipped likewise when the same again and so is
        // the objective (a smoothness prior is centred on the first start).
        const std::vector<std::optional<body::Pose>> second_starts = SecondStarts(s, frames, cur.poses);
        std::vector<bool> search_second(rows, false);
        for (std::size_t i = 0; i < rows; ++i) {
          const bool same = options.skip_unchanged && i < previous_second_starts.size() && previous_second_starts[i] &&
                            second_starts[i] && previous_second_starts[i]->dof == second_starts[i]->dof;
          const bool prior_moved = smoothness > 0 && BetweenNeighbours(frames, i) && search[i];
          search_second[i] = second_starts[i] && (!same || prior_moved);
        }
        PassState st{cur};
        FramePrefetcher prefetch(in, frames.empty() ? 0 : frames.back() + 1);
        for (std::size_t i = 0; i < rows; ++i) {
          if (replay(static_cast<int>(v), pass, i, st)) continue;  // done before the interruption
          // Skipped: the estimate and its sensitivity stay, as a search would leave them.
          RefinedFrame r;
          r.result.pose = cur.poses[i];
          r.result.score = r.previous_score = cur.scores[i];
          r.result.sensitivity = cur.sensitivity[i];
          if (search[i] || search_second[i]) {
            std::size_t later = i + 1;  // the next frame searched: read ahead
            while (later < rows && !search[later] && !search_second[later]) ++later;
            engine.engine->SetImages(prefetch.Get(frames[i], later < rows ? frames[later] : -1));
          }
          TrackOptions frame_track = track;
          if (smoothness > 0 && BetweenNeighbours(frames, i))  // pulled towards the neighbours' mean, its start
            frame_track.score.prior = SmoothnessPrior(s.model, starts[i], smoothness);
          if (search[i]) r = RefineFrame(*engine.engine, s.model, schedule, starts[i], cur.poses[i], frame_track);
          if (search_second[i]) {  // compared with the first on the same objective (the same prior, if any)
            RefinedFrame e = RefineFrame(*engine.engine, s.model, schedule, *second_starts[i], r.result.pose, frame_track);
            e.improved = e.improved || r.improved;
            e.previous_score = r.previous_score;
            if (search[i]) {
              e.result.evaluations += r.result.evaluations;
              e.result.wall_s += r.result.wall_s;
            }
            r = std::move(e);
          }
          record(static_cast<int>(v), pass, i, search[i] || search_second[i], r, st);
          if (options.progress)
            options.progress({sweeps + pass_number, total_passes, static_cast<int>(i) + 1, static_cast<int>(rows),
                              SecondsSince(start_time)});
          if (stop_requested() && i + 1 < rows) {  // a finished pass is still written
            summary.interrupted = true;
            break;
          }
        }
        if (summary.interrupted) break;
        previous_starts = starts;
        previous_second_starts = second_starts;
        cur = std::move(st.next);
        json["passes"].push_back({{"pass", pass_number},
                                  {"refinement", v},
                                  {"smoothness", smoothness},
                                  {"improved", st.improved},
                                  {"frames", st.per_frame}});
        write_files(cur);
        summary.improved.push_back(st.improved);
        ++summary.passes;
      }
      if (!summary.interrupted && passes > 0) finished.push_back(std::move(cur));
    }
    // The long-axis split of the rows written (track/split.h), after each
    // repeat: the searches never see it inside a pass (split poses fed to the
    // next frame's extrapolation sent an arm to the other side of its angle
    // sequence), but the next repeat starts from it (docs/track.md session
    // 12). Not journaled: a resumed run does it again (it is deterministic).
    if (!summary.interrupted && !written.poses.empty() && !s.refine.split.turns.empty()) {
      nlohmann::json per_frame = ImproveRows(*engine.engine, s, in, frames, written, stop_requested,
                                             [&s](Objective& o, const body::Pose& p, double f, std::uint64_t seg) {
                                               return SplitRow(s, o, p, f, seg);
                                             });
      if (!stop_requested()) {
        json["split"].push_back({{"repeat", repeat}, {"frames", per_frame}});
        write_rows(written);
      } else {
        summary.interrupted = true;
      }
    }
  }
  // The root search (track/root_search.h) of the rows written, once, after
  // the last repeat's split. Not journaled (deterministic, done again on
  // resume). Its rows are what the files hold; no search starts from them.
  if (!summary.interrupted && !written.poses.empty() && s.refine.root_search.generations > 0) {
    nlohmann::json per_frame = ImproveRows(*engine.engine, s, in, frames, written, stop_requested,
                                           [&s](Objective& o, const body::Pose& p, double f, std::uint64_t seg) {
                                             return SearchRootRow(s, o, p, f, seg);
                                           });
    if (!stop_requested()) {
      json["root_search"] = std::move(per_frame);
      write_rows(written);
    } else {
      summary.interrupted = true;
    }
  }
  if (!summary.interrupted && replayed < journal.entries().size())
    throw InputError(journal_path, "line " + std::to_string(replayed + 2),
                     "entries beyond this refinement's passes: refine without --resume to start again");
  if (engine.context) summary.validation_messages = engine.context->TakeValidationMessages();
  summary.wall_s = SecondsSince(start_time);
  return summary;
}

}  // namespace ellitrack::track
