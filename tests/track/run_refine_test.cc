#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/result_csv.h"
#include "session_fixture.h"
#include "track/moves.h"
#include "track/run.h"
#include "track/split.h"

namespace ellitrack::track {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;

// RunRefine with a stop requested once pass `pass` has finished `done` rows
// (RefineProgress numbering), as an interrupted run would be.
RefineSummary RunStoppedAt(const Session& s, RefineRunOptions options, int pass, int done) {
  std::atomic<bool> stop{false};
  options.stop = &stop;
  options.progress = [&](const RefineProgress& p) { stop = p.pass == pass && p.done == done; };
  return RunRefine(s, options);
}

std::size_t LineCount(const std::string& path) {
  std::size_t lines = 0;
  for (char c : ReadFile(path)) lines += c == '\n' ? 1 : 0;
  return lines;
}

// One short full-resolution round with every DoF free (the aimed moves apply).
constexpr const char* kShortRound =
    "[track]\nmax_evaluations = 100\n[[track.round]]\nlevel = 0\nmethod = \"single\"\nstep_scale = 0.25\n"
    "whole_body = true\n";

// dir/on/pose.csv and dir/off/pose.csv: the rows of `tracked`, each moved by
// the aimed moves (DoF, delta) in turn (one that would leave the limits is
// skipped), for two refinements to start from.
void WriteMovedCopies(const test_support::TempDir& dir, const io::PoseTable& tracked, const body::BodyModel& model,
                      const std::vector<std::pair<int, double>>& moves) {
  const AimedMoves aimed(model);
  for (const char* d : {"on", "off"}) {
    fs::create_directories(dir.File(d));
    io::PoseCsvWriter w(dir.File(std::string(d) + "/pose.csv"), tracked.dof_names);
    for (const io::PoseRow& row : tracked.rows) {
      body::Pose p{row.dof};
      for (const auto& [dof, delta] : moves)
        if (const auto moved = aimed.Move(p, dof, delta)) p = *moved;
      w.Write(row.frame, row.time, p.dof, row.score);
    }
  }
}

TEST_CASE("refine: every frame searched again, kept only when it scores better, written per pass") {
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(dir.path(), {.frames = 3, .output = "montage = false\n"});
  Session s = LoadSession(path, std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml");
  s.refine.extrapolate_ends = false;  // the ends from their own estimate (the option: the sweeps test below)
  // Three frames: the middle one starts between its neighbours.
  const std::string three = dir.File("three");
  RunOptions track;
  track.out_dir = three;
  track.frames = "0:3";
  CHECK(RunTrack(s, track).frames == 3);
  const io::PoseTable tracked = io::ReadPoseCsv(three + "/pose.csv");
  RefineRunOptions ro;
  ro.dir = three;
  ro.passes = 2;
  ro.smoothness = {0.0};  // one refinement
  ro.sweeps = 0;          // the refinement passes alone (the sweeps: their own test below)
  std::vector<RefineProgress> seen;
  ro.progress = [&](const RefineProgress& p) { seen.push_back(p); };
  const RefineSummary rs = RunRefine(s, ro);
  CHECK(rs.frames == 3);
  CHECK(rs.passes == 2);
  CHECK(rs.validation_messages.empty());
  REQUIRE(seen.size() == 6);
  CHECK(seen.back().pass == 2);
  CHECK(seen.back().done == 3);
  const io::PoseTable refined = io::ReadPoseCsv(three + "/refined/pose.csv");
  REQUIRE(refined.rows.size() == 3);
  for (std::size_t f = 0; f < 3; ++f) {
    CHECK(refined.rows[f].frame == tracked.rows[f].frame);
    CHECK(refined.rows[f].score <= tracked.rows[f].score + 1e-6 * std::abs(tracked.rows[f].score));
  }
  CHECK(io::ReadJointsCsv(three + "/refined/joints.csv").rows.size() == 3);
  CHECK(io::ReadFrameCsv(three + "/refined/sensitivity.csv").rows.size() == 3);
  const nlohmann::json rj = nlohmann::json::parse(ReadFile(three + "/refined/summary.json"));
  REQUIRE(rj["passes"].size() == 2);
  CHECK(rj["passes"][1]["frames"].size() == 3);
  CHECK(rj["passes"][0]["improved"].get<int>() == rs.improved[0]);
  // Pass 2 searches a frame again only when its start changed: when a
  // neighbour's estimate changed in pass 1 (the first and last frame: their own).
  for (std::size_t f = 0; f < 3; ++f) CHECK(rj["passes"][0]["frames"][f]["searched"].get<bool>());
  auto changed = [&](std::size_t f) { return rj["passes"][0]["frames"][f]["improved"].get<bool>(); };
  const bool start_changed[3] = {changed(0), changed(0) || changed(2), changed(2)};
  for (std::size_t f = 0; f < 3; ++f) {
    const nlohmann::json& fr = rj["passes"][1]["frames"][f];
    INFO("pass 2, frame " << f);
    CHECK(fr["searched"].get<bool>() == start_changed[f]);
    if (!start_changed[f]) {
      CHECK(fr["evaluations"].get<long>() == 0);
      CHECK_FALSE(fr["improved"].get<bool>());
      CHECK(fr["score"].get<double>() == rj["passes"][0]["frames"][f]["score"].get<double>());
    }
  }
  CHECK_FALSE(fs::exists(three + "/refined/pose.csv.tmp"));

  {  // Three passes: frames with unchanged starts are skipped, and the files are those of searching every frame.
    RefineRunOptions three_passes = ro;
    three_passes.passes = 3;
    three_passes.progress = {};
    RunRefine(s, three_passes);
    const nlohmann::json sj = nlohmann::json::parse(ReadFile(three + "/refined/summary.json"));
    const std::string pose_skipped = ReadFile(three + "/refined/pose.csv");
    const std::string sensitivity_skipped = ReadFile(three + "/refined/sensitivity.csv");
    int skipped = 0;
    for (const auto& pass : sj["passes"])
      for (const auto& fr : pass["frames"]) skipped += fr["searched"].get<bool>() ? 0 : 1;
    REQUIRE(skipped > 0);  // else this part tests nothing
    three_passes.skip_unchanged = false;
    RunRefine(s, three_passes);
    const nlohmann::json all = nlohmann::json::parse(ReadFile(three + "/refined/summary.json"));
    for (const auto& pass : all["passes"])
      for (const auto& fr : pass["frames"]) CHECK(fr["searched"].get<bool>());
    CHECK(ReadFile(three + "/refined/pose.csv") == pose_skipped);
    CHECK(ReadFile(three + "/refined/sensitivity.csv") == sensitivity_skipped);
  }

  // A stop during a pass drops it; a stop during a pass's last frame keeps that pass.
  std::atomic<bool> stop{false};
  RefineRunOptions stopped = ro;
  stopped.stop = &stop;
  stopped.progress = [&](const RefineProgress& p) { stop = p.done == 1; };
  const std::string earlier = ReadFile(three + "/refined/pose.csv");
  const std::string earlier_summary = ReadFile(three + "/refined/summary.json");
  const RefineSummary early = RunRefine(s, stopped);
  CHECK(early.interrupted);
  CHECK(early.passes == 0);
  // None written; the earlier run's files, journal included, moved to refined/previous/.
  CHECK_FALSE(fs::exists(three + "/refined/pose.csv"));
  CHECK_FALSE(fs::exists(three + "/refined/summary.json"));
  CHECK(ReadFile(three + "/refined/previous/pose.csv") == earlier);
  CHECK(ReadFile(three + "/refined/previous/summary.json") == earlier_summary);
  CHECK(fs::exists(three + "/refined/previous/journal.jsonl"));
  stop = false;
  stopped.progress = [&](const RefineProgress& p) { stop = p.done == 3; };
  const RefineSummary late = RunRefine(s, stopped);
  CHECK(late.interrupted);
  CHECK(late.passes == 1);
  CHECK(io::ReadPoseCsv(three + "/refined/pose.csv").rows.size() == 3);
  CHECK(nlohmann::json::parse(ReadFile(three + "/refined/summary.json"))["passes"].size() == 1);
  CHECK(ReadFile(three + "/refined/previous/pose.csv") == earlier);  // the stopped run had no results to keep

  // No passes and no sweeps: refused, nothing moved.
  RefineRunOptions idle = ro;
  idle.passes = 0;
  idle.sweeps = 0;
  CHECK_THROWS_WITH(RunRefine(s, idle), Catch::Matchers::Contains("refine: passes and sweeps are both 0") &&
                                            Catch::Matchers::Contains("nothing to refine"));
  CHECK(io::ReadPoseCsv(three + "/refined/pose.csv").rows.size() == 3);
  CHECK(ReadFile(three + "/refined/previous/pose.csv") == earlier);

  // A row outside the model's limits (the knee bent 400 deg) is refused, not
  // clamped: one line naming the file, the row, the frame and the DoF.
  {
    std::string text = ReadFile(three + "/pose.csv");
    const std::string header = text.substr(0, text.find('\n'));
    std::size_t column = 0;
    for (std::size_t at = 0; at < header.find("l_knee_flexion"); ++at) column += header[at] == ',';
    const std::size_t row = text.find('\n', text.find('\n') + 1) + 1;  // frame 1's line
    std::size_t begin = row;
    for (std::size_t c = 0; c < column; ++c) begin = text.find(',', begin) + 1;
    text.replace(begin, text.find(',', begin) - begin, "400");
    fs::create_directories(dir.File("bad"));
    std::ofstream(dir.File("bad/pose.csv")) << text;
    RefineRunOptions bad = ro;
    bad.dir = dir.File("bad");
    CHECK_THROWS_WITH(RunRefine(s, bad), Catch::Matchers::Contains("bad/pose.csv: line 3 (frame 1): l_knee_flexion") &&
                                             Catch::Matchers::Contains("outside the model's limits"));
    CHECK_FALSE(fs::exists(dir.File("bad/refined/pose.csv")));
  }

  // No pose.csv to refine: one line naming the file.
  RefineRunOptions none;
  none.dir = dir.File("nothing_here");
  CHECK_THROWS_WITH(RunRefine(s, none), Catch::Matchers::Contains("nothing_here/pose.csv") &&
                                            Catch::Matchers::Contains("track the session first"));
}

TEST_CASE("refine repeats end with the long-axis split: same images' score, the hinges' angles back near 0") {
  test_support::TempDir dir;
  // All 57 DoF free (the split's turns too), one short full-resolution round.
  const std::string path = testing::WriteSessionFixture(
      dir.path(), {.frames = 2,
                   .extra = kShortRound,
                   .output = "montage = false\n",
                   .refine = "repeats = 2\n",
                   .reduced_schedule = false});
  Session on = LoadSession(path, std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml");
  on.refine.root_search.generations = 0;  // the split alone (root search: its own test)
  Session off = on;
  off.refine.split.turns.clear();
  REQUIRE(on.refine.split.turns.size() == 8);
  RunOptions track;
  track.out_dir = dir.File("t");
  REQUIRE(RunTrack(on, track).frames == 2);
  // The tracked poses with the limbs' angles split otherwise: the same
  // picture (the model's limbs are round), a high SplitCost.
  const io::PoseTable tracked = io::ReadPoseCsv(dir.File("t/pose.csv"));
  const double turns[] = {25, -8, 20, 8, -22, 7, -18, -6};
  std::vector<std::pair<int, double>> moves;
  for (std::size_t i = 0; i < on.refine.split.turns.size(); ++i) moves.emplace_back(on.refine.split.turns[i], turns[i]);
  WriteMovedCopies(dir, tracked, on.model, moves);
  RefineRunOptions ro;
  ro.passes = 1;
  ro.smoothness = {0.0};
  ro.sweeps = 0;
  ro.dir = dir.File("on");
  const RefineSummary rs = RunRefine(on, ro);
  CHECK(rs.validation_messages.empty());
  CHECK(rs.passes == 2);  // one pass of one refinement, twice
  ro.dir = dir.File("off");
  RunRefine(off, ro);
  const io::PoseTable split = io::ReadPoseCsv(dir.File("on/refined/pose.csv"));
  const io::PoseTable plain = io::ReadPoseCsv(dir.File("off/refined/pose.csv"));
  REQUIRE(split.rows.size() == 2);
  REQUIRE(plain.rows.size() == 2);
  const nlohmann::json sj = nlohmann::json::parse(ReadFile(dir.File("on/refined/summary.json")));
  REQUIRE(sj["split"].size() == 2);  // after each repeat
  REQUIRE(sj["split"][1]["frames"].size() == 2);
  CHECK(sj["settings"]["repeats"].get<int>() == 2);
  REQUIRE(sj["passes"].size() == 2);
  CHECK(sj["passes"][1]["refinement"].get<int>() == 1);  // the journal's numbering goes on
  // The second repeat starts from the first one's split rows: its previous
  // estimates score what the first split left.
  for (std::size_t f = 0; f < 2; ++f)
    CHECK(sj["passes"][1]["frames"][f]["previous_score"].get<double>() ==
          Approx(sj["split"][0]["frames"][f]["score"].get<double>()).epsilon(1e-9));
  CHECK_FALSE(nlohmann::json::parse(ReadFile(dir.File("off/refined/summary.json"))).contains("split"));
  CHECK(sj["settings"]["split"]["turns"][0].get<std::string>() == "l_shoulder_rotation");
  CHECK(sj["settings"]["split"]["zero"]["l_knee_rotation"].get<double>() == 0.01);
  for (std::size_t f = 0; f < 2; ++f) {
    INFO("frame " << f);
    const body::Pose a{split.rows[f].dof}, b{plain.rows[f].dof};
    CHECK(SplitCost(on.refine.split, b) > 100.0);
    CHECK(SplitCost(on.refine.split, a) < 0.05 * SplitCost(on.refine.split, b));
    const int kept = sj["split"][0]["frames"][f]["turns_kept"].get<int>();
    CHECK(kept >= 1);
    // Scored against the off run's rows, which are the same searches unsplit
    // (the second repeat searched from split rows: within a few units).
    CHECK(split.rows[f].score <= plain.rows[f].score + 8 * 4 * on.refine.split.tolerance + 20.0);
  }
  // joints.csv holds the split poses' joint centres: the same points (the turns move none).
  const io::JointsTable ja = io::ReadJointsCsv(dir.File("on/refined/joints.csv"));
  const io::JointsTable jb = io::ReadJointsCsv(dir.File("off/refined/joints.csv"));
  REQUIRE(ja.rows.size() == 2);
  for (std::size_t f = 0; f < 2; ++f)
    for (std::size_t j = 0; j < ja.rows[f].centres.size(); ++j)
      CHECK(glm::length(ja.rows[f].centres[j] - jb.rows[f].centres[j]) < 5e-3);

  // Stopped in the second repeat's pass and resumed: the same files (the
  // split is not journaled; it is done again, the same).
  fs::create_directories(dir.File("cut"));
  fs::copy_file(dir.File("on/pose.csv"), dir.File("cut/pose.csv"));
  ro.dir = dir.File("cut");
  REQUIRE(RunStoppedAt(on, ro, 2, 1).interrupted);
  RefineRunOptions again = ro;
  again.resume = true;
  const RefineSummary resumed = RunRefine(on, again);
  CHECK_FALSE(resumed.interrupted);
  CHECK(resumed.resumed == 3);
  CHECK(ReadFile(dir.File("cut/refined/pose.csv")) == ReadFile(dir.File("on/refined/pose.csv")));
  CHECK(ReadFile(dir.File("cut/refined/sensitivity.csv")) == ReadFile(dir.File("on/refined/sensitivity.csv")));
}

TEST_CASE("refine ends with the root search: rows kept only when they score lower, recorded in summary.json") {
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(
      dir.path(), {.frames = 2,
                   .extra = kShortRound,
                   .output = "montage = false\n",
                   .refine = "repeats = 1\n[refine.root_search]\ngenerations = 30\npopulation = 8\n",
                   .reduced_schedule = false});  // all 57 DoF free: the root's aimed moves apply
  const Session on = LoadSession(path, std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml");
  REQUIRE(on.refine.root_search.generations == 30);
  REQUIRE(on.refine.root_search.population == 8);
  Session off = on;
  off.refine.root_search.generations = 0;
  RunOptions track;
  track.out_dir = dir.File("t");
  REQUIRE(RunTrack(on, track).frames == 2);
  // The pelvis moved off the track's estimate (root_x, root_z and the
  // somersault together), as the refinements leave it.
  const io::PoseTable tracked = io::ReadPoseCsv(dir.File("t/pose.csv"));
  WriteMovedCopies(dir, tracked, on.model, {{0, 0.01}, {2, -0.008}, {3, 3.0}});
  RefineRunOptions ro;
  ro.passes = 1;
  ro.smoothness = {0.0};
  ro.sweeps = 0;
  ro.dir = dir.File("on");
  const RefineSummary rs = RunRefine(on, ro);
  CHECK(rs.validation_messages.empty());
  ro.dir = dir.File("off");
  RunRefine(off, ro);
  const io::PoseTable searched = io::ReadPoseCsv(dir.File("on/refined/pose.csv"));
  const io::PoseTable plain = io::ReadPoseCsv(dir.File("off/refined/pose.csv"));
  REQUIRE(searched.rows.size() == 2);
  REQUIRE(plain.rows.size() == 2);
  const nlohmann::json sj = nlohmann::json::parse(ReadFile(dir.File("on/refined/summary.json")));
  CHECK(sj["settings"]["root_search"]["generations"].get<int>() == 30);
  REQUIRE(sj["root_search"].size() == 2);
  CHECK_FALSE(nlohmann::json::parse(ReadFile(dir.File("off/refined/summary.json"))).contains("root_search"));
  int lowered = 0;
  for (std::size_t f = 0; f < 2; ++f) {
    INFO("frame " << f);
    const nlohmann::json& r = sj["root_search"][f];
    CHECK(r["frame"].get<int>() == searched.rows[f].frame);
    CHECK(r["evaluations"].get<long>() == 30 * 8);
    CHECK(r["score_before"].get<double>() == Approx(plain.rows[f].score).epsilon(1e-9));
    CHECK(r["score"].get<double>() <= r["score_before"].get<double>());
    CHECK(searched.rows[f].score == Approx(r["score"].get<double>()).epsilon(1e-9));
    if (r["score"].get<double>() < r["score_before"].get<double>() - 1.0) ++lowered;
  }
  // The pelvis moved; aimed moves keep the limbs' distal points, so the
  // wrists stay (the knees too where no hip limit bites: not checked).
  const io::JointsTable ja = io::ReadJointsCsv(dir.File("on/refined/joints.csv"));
  const io::JointsTable jb = io::ReadJointsCsv(dir.File("off/refined/joints.csv"));
  REQUIRE(ja.rows.size() == 2);
  auto moved = [&](std::size_t f, const char* name) {
    const auto at = std::find(ja.joint_names.begin(), ja.joint_names.end(), name);
    REQUIRE(at != ja.joint_names.end());
    const std::size_t j = static_cast<std::size_t>(at - ja.joint_names.begin());
    return glm::length(ja.rows[f].centres[j] - jb.rows[f].centres[j]);
  };
  for (std::size_t f = 0; f < 2; ++f) {
    INFO("frame " << f);
    CHECK(moved(f, "root") > 2e-3);
    CHECK(moved(f, "l_wrist") < 1e-3);
    CHECK(moved(f, "r_wrist") < 1e-3);
  }
  CHECK(lowered == 2);  // the moved pelvis is worth searching in both frames
}

TEST_CASE("refine with several smoothness values: per frame the lowest image score of the refinements") {
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(dir.path(), {.frames = 3, .output = "montage = false\n"});
  Session s = LoadSession(path, std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml");
  s.refine.root_search.generations = 0;  // the pick's rows as written (the root search would move them after)
  RunOptions track;
  track.out_dir = dir.File("t");
  track.frames = "0:3";
  REQUIRE(RunTrack(s, track).frames == 3);
  // Each refinement alone, then both: the pick must take each frame from the lower-scoring one.
  const std::vector<std::vector<double>> sets = {{0.0}, {300.0}, {0.0, 300.0}};
  std::vector<io::PoseTable> results;
  RefineSummary both;
  const std::string dirs[] = {dir.File("r0"), dir.File("r1"), dir.File("r2")};
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const std::string& d = dirs[k];
    fs::create_directories(d);
    fs::copy_file(dir.File("t/pose.csv"), d + "/pose.csv");
    RefineRunOptions ro;
    ro.dir = d;
    ro.passes = 2;
    ro.smoothness = sets[k];
    ro.sweeps = 0;
    const RefineSummary r = RunRefine(s, ro);
    CHECK(r.passes == 2 * static_cast<int>(sets[k].size()));
    results.push_back(io::ReadPoseCsv(d + "/refined/pose.csv"));
    if (k == 2) both = r;
  }
  REQUIRE(both.picked.size() == 3);
  for (std::size_t f = 0; f < 3; ++f) {
    INFO("frame " << f);
    const int want = results[1].rows[f].score < results[0].rows[f].score ? 1 : 0;
    CHECK(both.picked[f] == want);
    CHECK(results[2].rows[f].dof == results[static_cast<std::size_t>(want)].rows[f].dof);
    CHECK(results[2].rows[f].score == results[static_cast<std::size_t>(want)].rows[f].score);
  }
  // The strong pull changed the middle frame's estimate (else the pick tests nothing).
  CHECK(results[1].rows[1].dof != results[0].rows[1].dof);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.File("r2/refined/summary.json")));
  REQUIRE(j["passes"].size() == 4);
  CHECK(j["passes"][2]["refinement"].get<int>() == 1);
  CHECK(j["passes"][2]["smoothness"].get<double>() == 300.0);
  CHECK(j["picked"].get<std::vector<int>>() == both.picked);
  CHECK(j["settings"]["smoothness"].get<std::vector<double>>() == sets[2]);
  RefineRunOptions bad;
  bad.dir = dir.File("r2");
  bad.smoothness = {-1.0};
  CHECK_THROWS_AS(RunRefine(s, bad), InvalidArgument);
}

TEST_CASE("refine's sweeps: rows tracked again, backward then forward, each from the two before it, and resumable") {
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(dir.path(), {.frames = 3, .output = "montage = false\n"});
  Session s = LoadSession(path, std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml");
  s.refine.extrapolate_ends = false;  // the ends from their own estimate (the option: its own part below)
  REQUIRE(s.refine.sweeps == 1);  // the default
  // Forward tracks that lost one frame (the pelvis 0.6 m away, the arms 40
  // degrees off) and hold the truth in the other two. The motion is linear in
  // time, so extrapolating two true frames gives the third's truth.
  auto lost_at = [&](int frame) {
    body::Pose p = testing::TruePose(s.model, frame);
    testing::Set(s.model, p, "root_x", p.dof[0] + 0.6);
    for (const char* arm : {"l_shoulder_abduction", "r_shoulder_abduction"})
      testing::Set(s.model, p, arm, p.dof[static_cast<std::size_t>(body::FindDof(s.model, arm))] + 40.0);
    return p;
  };
  auto track_losing = [&](const std::string& name, int lost_frame) {
    const std::string d = dir.File(name);
    fs::create_directories(d);
    io::PoseCsvWriter w(d + "/pose.csv", body::DofNames(s.model));
    for (int f = 0; f < 3; ++f)
      w.Write(f, f / 25.0, (f == lost_frame ? lost_at(f) : testing::TruePose(s.model, f)).dof, 0.0);
    return d;
  };
  auto root_x_error = [&](const std::string& d, int frame) {
    return std::abs(io::ReadPoseCsv(d + "/refined/pose.csv").rows[static_cast<std::size_t>(frame)].dof[0] -
                    testing::TruePose(s.model, frame).dof[0]);
  };
  RefineRunOptions ro;
  ro.passes = 0;  // the sweeps alone

  {  // Control: a refinement pass alone starts the first row from its own estimate and stays lost.
    RefineRunOptions control;
    control.dir = track_losing("control", 0);
    control.passes = 1;
    control.smoothness = {0.0};
    control.sweeps = 0;
    RunRefine(s, control);
    CHECK(root_x_error(control.dir, 0) > 0.3);
  }
  {  // Frame 0 lost: the first sweep, backward, starts it from frames 2 and 1.
    RefineRunOptions one = ro;
    one.dir = track_losing("first", 0);
    std::vector<RefineProgress> seen;
    one.progress = [&](const RefineProgress& p) { seen.push_back(p); };
    const RefineSummary rs = RunRefine(s, one);
    CHECK_FALSE(rs.interrupted);
    CHECK(rs.passes == 0);
    REQUIRE(rs.sweep_improved.size() == 1);
    CHECK(rs.sweep_improved[0] >= 1);
    CHECK(rs.validation_messages.empty());
    REQUIRE(seen.size() == 3);
    CHECK(seen.back().pass == 1);
    CHECK(seen.back().passes == 1);
    CHECK(seen.back().done == 3);
    CHECK(root_x_error(one.dir, 0) < 0.01);
    const io::PoseTable kept = io::ReadPoseCsv(one.dir + "/refined/pose.csv");
    REQUIRE(kept.rows.size() == 3);
    const nlohmann::json rj = nlohmann::json::parse(ReadFile(one.dir + "/refined/summary.json"));
    CHECK(rj["settings"]["sweeps"].get<int>() == 1);
    REQUIRE(rj["passes"].size() == 1);
    const nlohmann::json& pass = rj["passes"][0];
    CHECK(pass["pass"].get<int>() == 0);
    CHECK(pass["sweep"].get<int>() == 1);
    CHECK(pass["direction"].get<std::string>() == "backward");
    CHECK(pass["improved"].get<int>() == rs.sweep_improved[0]);
    REQUIRE(pass["frames"].size() == 3);
    for (int k = 0; k < 3; ++k) {  // visited last to first, each searched, kept only when it scores better
      const nlohmann::json& fr = pass["frames"][static_cast<std::size_t>(k)];
      INFO("visit " << k);
      CHECK(fr["frame"].get<int>() == 2 - k);
      CHECK(fr["searched"].get<bool>());
      CHECK(fr["score"].get<double>() <= fr["previous_score"].get<double>());
      CHECK(kept.rows[static_cast<std::size_t>(2 - k)].score == fr["score"].get<double>());
    }
    CHECK(pass["frames"][2]["improved"].get<bool>());  // frame 0 found again
  }
  {  // Frame 2 lost, no sweep: a refinement pass starts the last row from its
     // own estimate and leaves it lost; with refine.extrapolate_ends it also
     // searches it from frames 0 and 1 (2 p[1] - p[0]) and finds it.
    RefineRunOptions pass_only;
    pass_only.passes = 1;
    pass_only.smoothness = {0.0};
    pass_only.sweeps = 0;
    pass_only.dir = track_losing("ends_off", 2);
    RunRefine(s, pass_only);
    CHECK(root_x_error(pass_only.dir, 2) > 0.3);
    Session ends = s;
    ends.refine.extrapolate_ends = true;  // the default
    pass_only.dir = track_losing("ends_on", 2);
    const RefineSummary rs = RunRefine(ends, pass_only);
    CHECK(rs.improved.at(0) >= 1);
    CHECK(root_x_error(pass_only.dir, 2) < 0.01);
    const nlohmann::json ej = nlohmann::json::parse(ReadFile(pass_only.dir + "/refined/summary.json"));
    CHECK(ej["settings"]["extrapolate_ends"].get<bool>());
    const nlohmann::json& last = ej["passes"][0]["frames"][2];
    CHECK(last["searched"].get<bool>());
    CHECK(last["improved"].get<bool>());
    CHECK(last["score"].get<double>() < last["previous_score"].get<double>());
    // What decides the results is in the journal's header: a resume with
    // the option changed is refused.
    RefineRunOptions resume = pass_only;
    resume.resume = true;
    CHECK_THROWS_WITH(RunRefine(s, resume), Catch::Matchers::Contains("extrapolate_ends"));
  }
  // Frame 2 lost: the backward sweep starts there, from its own estimate, and
  // leaves it lost; the second sweep, forward, starts it from frames 0 and 1.
  RefineRunOptions one = ro;
  one.dir = track_losing("last1", 2);
  one.sweeps = 1;
  RunRefine(s, one);
  CHECK(root_x_error(one.dir, 2) > 0.3);
  RefineRunOptions two = ro;
  two.dir = track_losing("last2", 2);
  two.sweeps = 2;
  const RefineSummary both = RunRefine(s, two);
  REQUIRE(both.sweep_improved.size() == 2);
  CHECK(root_x_error(two.dir, 2) < 0.01);
  const nlohmann::json bj = nlohmann::json::parse(ReadFile(two.dir + "/refined/summary.json"));
  REQUIRE(bj["passes"].size() == 2);
  CHECK(bj["passes"][1]["sweep"].get<int>() == 2);
  CHECK(bj["passes"][1]["direction"].get<std::string>() == "forward");
  for (int k = 0; k < 3; ++k) CHECK(bj["passes"][1]["frames"][static_cast<std::size_t>(k)]["frame"].get<int>() == k);
  CHECK(bj["passes"][1]["frames"][2]["improved"].get<bool>());
  const std::vector<std::string> whole = {ReadFile(two.dir + "/refined/pose.csv"),
                                          ReadFile(two.dir + "/refined/joints.csv")};

  // Stopped after the first row of the second sweep: the files hold the
  // first sweep, the journal both sweeps' visits; resumed: the same files.
  const RefineSummary cut = RunStoppedAt(s, two, 2, 1);
  CHECK(cut.interrupted);
  CHECK(cut.sweep_improved.size() == 1);
  CHECK(nlohmann::json::parse(ReadFile(two.dir + "/refined/summary.json"))["passes"].size() == 1);
  CHECK(LineCount(two.dir + "/refined/journal.jsonl") == 1 + 4);
  RefineRunOptions again = two;
  again.resume = true;
  again.sweeps = 1;  // a journal of two sweeps, resumed with one
  CHECK_THROWS_WITH(RunRefine(s, again), Catch::Matchers::Contains("journal.jsonl: line 1: sweeps"));
  again.sweeps = 2;
  const RefineSummary resumed = RunRefine(s, again);
  CHECK(resumed.resumed == 4);
  CHECK(resumed.sweep_improved == both.sweep_improved);
  CHECK(std::vector<std::string>{ReadFile(two.dir + "/refined/pose.csv"), ReadFile(two.dir + "/refined/joints.csv")} ==
        whole);
}

TEST_CASE("refine.cubic_starts: a frame between neighbours also searched from the cubic of two on each side") {
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(dir.path(), {.frames = 5, .output = "montage = false\n"});
  Session s = LoadSession(path, std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml");
  s.refine.extrapolate_ends = false;  // the middle frame's two starts alone
  REQUIRE(s.refine.cubic_starts);      // the default
  s.refine.cubic_starts = false;
  // Rows whose somersault and twist are off by +90 degrees in frames 1 and 3
  // and by +360 (a full turn: the pictures of the truth) in frames 0 and 4;
  // frame 2 lost. The neighbours' mean starts frame 2 90 degrees off; the
  // cubic (-360 + 4 * 90 + 4 * 90 - 360) / 6 = 0 at the truth (the motion is
  // linear in time, which the cubic interpolates exactly).
  const double off[5] = {360.0, 90.0, 0.0, 90.0, 360.0};
  const std::string d = dir.File("rows");
  auto write_rows = [&](const std::string& folder) {
    fs::create_directories(folder);
    io::PoseCsvWriter w(folder + "/pose.csv", body::DofNames(s.model));
    for (int f = 0; f < 5; ++f) {
      body::Pose p = testing::TruePose(s.model, f);
      for (const char* dof : {"root_somersault", "root_twist"})
        testing::Set(s.model, p, dof, p.dof[static_cast<std::size_t>(body::FindDof(s.model, dof))] + off[f]);
      if (f == 2) testing::Set(s.model, p, "root_x", p.dof[0] + 0.6);
      w.Write(f, f / 25.0, p.dof, 0.0);
    }
  };
  // Frame 2's refined error in root_x (m) and root_twist (degrees).
  auto errors = [&](const std::string& folder) {
    const std::size_t twist = static_cast<std::size_t>(body::FindDof(s.model, "root_twist"));
    const io::PoseRow row = io::ReadPoseCsv(folder + "/refined/pose.csv").rows[2];
    const body::Pose truth = testing::TruePose(s.model, 2);
    return std::pair{std::abs(row.dof[0] - truth.dof[0]), std::abs(row.dof[twist] - truth.dof[twist])};
  };
  RefineRunOptions ro;
  ro.passes = 1;
  ro.smoothness = {0.0};
  ro.sweeps = 0;
  ro.dir = dir.File("off");
  write_rows(ro.dir);
  RunRefine(s, ro);
  const nlohmann::json off_json = nlohmann::json::parse(ReadFile(ro.dir + "/refined/summary.json"));
  CHECK_FALSE(off_json["settings"]["cubic_starts"].get<bool>());
  {  // lost: from the neighbours' mean the search ends worse than the row (its root_x 0.6 m off) or elsewhere
    const auto [x, twist] = errors(ro.dir);
    CHECK((x > 0.3 || twist > 10.0));
  }

  Session cubic = s;
  cubic.refine.cubic_starts = true;  // the default
  ro.dir = dir.File("on");
  write_rows(ro.dir);
  RunRefine(cubic, ro);
  {
    const auto [x, twist] = errors(ro.dir);
    CHECK(x < 0.05);  // at 96 x 72 px the images' minimum is a few cm and degrees from the truth
    CHECK(twist < 3.0);
  }
  const nlohmann::json on_json = nlohmann::json::parse(ReadFile(ro.dir + "/refined/summary.json"));
  CHECK(on_json["settings"]["cubic_starts"].get<bool>());
  const nlohmann::json& on_frames = on_json["passes"][0]["frames"];
  const nlohmann::json& off_frames = off_json["passes"][0]["frames"];
  CHECK(on_frames[2]["score"].get<double>() < off_frames[2]["score"].get<double>());
  // Both starts searched: more evaluations than the mean's search alone. The
  // other frames have no cubic start and are searched as without the option.
  CHECK(on_frames[2]["evaluations"].get<long>() > off_frames[2]["evaluations"].get<long>());
  for (std::size_t f : {0u, 1u, 3u, 4u}) CHECK(on_frames[f]["score"] == off_frames[f]["score"]);
  {  // Under a smoothness pull (both searches compared on it), two passes: found again, and pass 2
     // searches frame 2 again only when one of frames 0, 1, 3 and 4 (its starts' rows) changed in pass 1.
    RefineRunOptions pulled = ro;
    pulled.smoothness = {0.01};
    pulled.passes = 2;
    pulled.dir = dir.File("pulled");
    write_rows(pulled.dir);
    RunRefine(cubic, pulled);
    CHECK(errors(pulled.dir).first < 0.05);
    const nlohmann::json pj = nlohmann::json::parse(ReadFile(pulled.dir + "/refined/summary.json"));
    REQUIRE(pj["passes"].size() == 2);
    auto changed = [&](std::size_t f) { return pj["passes"][0]["frames"][f]["improved"].get<bool>(); };
    CHECK(pj["passes"][1]["frames"][2]["searched"].get<bool>() ==
          (changed(0) || changed(1) || changed(3) || changed(4)));
  }
  // The option is in the journal's header (only when on, so that journals
  // written before it existed resume with it off): a resume without it is refused.
  RefineRunOptions resume = ro;
  resume.resume = true;
  CHECK_THROWS_WITH(RunRefine(s, resume), Catch::Matchers::Contains("cubic_starts"));
}

TEST_CASE("refine --resume: an interrupted run continues from its journal and ends with the same files") {
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(dir.path(), {.frames = 3, .output = "montage = false\n"});
  const Session s = LoadSession(path, std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml");
  const std::string whole = dir.File("whole"), cut = dir.File("cut");
  RunOptions track;
  track.out_dir = whole;
  track.frames = "0:3";
  REQUIRE(RunTrack(s, track).frames == 3);
  fs::create_directories(cut);
  fs::copy_file(whole + "/pose.csv", cut + "/pose.csv");
  RefineRunOptions ro;
  ro.passes = 2;
  ro.smoothness = {0.0, 0.1};  // two refinements of two passes: 12 frame visits
  ro.sweeps = 0;               // (the sweeps' resume: their own test)
  ro.dir = whole;
  const RefineSummary reference = RunRefine(s, ro);
  REQUIRE(reference.passes == 4);
  CHECK(reference.resumed == 0);
  const auto files = [](const std::string& d) {
    return std::vector<std::string>{ReadFile(d + "/refined/pose.csv"), ReadFile(d + "/refined/joints.csv"),
                                    ReadFile(d + "/refined/sensitivity.csv")};
  };

  // Stopped after the second frame of the second refinement's first pass: the journal holds 8 frames.
  ro.dir = cut;
  const RefineSummary first = RunStoppedAt(s, ro, 3, 2);
  REQUIRE(first.interrupted);
  CHECK(first.passes == 2);
  const std::string journal = cut + "/refined/journal.jsonl";
  CHECK(LineCount(journal) == 1 + 8);

  SECTION("resumed: the same files as the uninterrupted run, the journal's frames not searched again") {
    // A line cut short by the interruption is dropped.
    { std::ofstream(journal, std::ios::app) << "{\"variant\": 1, \"pass\": 1, \"ind"; }
    RefineRunOptions again = ro;
    again.resume = true;
    std::vector<RefineProgress> seen;
    again.progress = [&](const RefineProgress& p) { seen.push_back(p); };
    const RefineSummary resumed = RunRefine(s, again);
    CHECK_FALSE(resumed.interrupted);
    CHECK(resumed.passes == 4);
    CHECK(resumed.resumed == 8);
    CHECK(seen.size() == 4);  // only the frames left: pass 3's last, pass 4's three
    CHECK(resumed.improved == reference.improved);
    CHECK(resumed.picked == reference.picked);
    CHECK(files(cut) == files(whole));
    const nlohmann::json rj = nlohmann::json::parse(ReadFile(cut + "/refined/summary.json"));
    CHECK(rj["passes"].size() == 4);
    // A finished journal resumes to the same files without a search.
    const RefineSummary idle = RunRefine(s, again);
    CHECK(idle.resumed == 12);
    CHECK(files(cut) == files(whole));
  }
  SECTION("a journal of another source pose.csv, or of other passes, is refused, naming the file and the field") {
    RefineRunOptions again = ro;
    again.resume = true;
    again.passes = 3;
    CHECK_THROWS_WITH(RunRefine(s, again),
                      Catch::Matchers::Contains("journal.jsonl: line 1: passes") && Catch::Matchers::Contains("without --resume"));
    std::string text = ReadFile(cut + "/pose.csv");  // the last score's last digit changed
    char& digit = text[text.size() - 2];
    digit = digit == '1' ? '2' : '1';
    { std::ofstream(cut + "/pose.csv", std::ios::trunc) << text; }
    again.passes = 2;
    CHECK_THROWS_WITH(RunRefine(s, again), Catch::Matchers::Contains("journal.jsonl") &&
                                               Catch::Matchers::Contains("line 1: source_digest") &&
                                               Catch::Matchers::Contains("without --resume"));
  }
  SECTION("a journal of other cameras or lights is refused, naming the field") {
    RefineRunOptions again = ro;
    again.resume = true;
    Session other_calibration = s;  // the same cameras, another file (a comment added)
    other_calibration.calibration = dir.File("Calib_commented.toml");
    { std::ofstream(other_calibration.calibration) << "# moved\n" << ReadFile(s.calibration); }
    CHECK_THROWS_WITH(RunRefine(other_calibration, again), Catch::Matchers::Contains("line 1: calibration_digest"));
    Session other_lights = s;
    other_lights.lighting.ambient += 0.05;
    CHECK_THROWS_WITH(RunRefine(other_lights, again), Catch::Matchers::Contains("line 1: lighting"));
    Session other_input = s;  // the same images under another path
    std::string& input = other_input.cameras[0].input;
    input.insert(input.rfind('/'), "/.");
    CHECK_THROWS_WITH(RunRefine(other_input, again), Catch::Matchers::Contains("line 1: cameras"));
    // The session as it was still resumes.
    CHECK(RunRefine(s, again).resumed == 8);
  }
  SECTION("a malformed entry is refused, naming its line") {
    std::string text = ReadFile(journal);
    const std::size_t second = text.find('\n') + 1;
    text.replace(second, text.find('\n', second) - second, "{\"variant\": 0, \"pass\": 1, \"index\": 0, \"pose\": [1, 2]}");
    { std::ofstream(journal, std::ios::trunc) << text; }
    RefineRunOptions again = ro;
    again.resume = true;
    CHECK_THROWS_WITH(RunRefine(s, again),
                      Catch::Matchers::Contains("journal.jsonl: line 2") && Catch::Matchers::Contains("malformed"));
  }
  SECTION("a non-finite pose value is refused, naming its line and index, before any file is rewritten") {
    const std::string before = ReadFile(cut + "/refined/pose.csv");
    std::string text = ReadFile(journal);
    const std::size_t pose = text.find("\"pose\":[", text.find('\n')) + 8;  // the first entry's first value
    text.replace(pose, text.find(',', pose) - pose, "\"nan\"");
    { std::ofstream(journal, std::ios::trunc) << text; }
    RefineRunOptions again = ro;
    again.resume = true;
    CHECK_THROWS_WITH(RunRefine(s, again), Catch::Matchers::Contains("journal.jsonl: line 2: pose[0]") &&
                                               Catch::Matchers::Contains("not a finite number"));
    CHECK(ReadFile(cut + "/refined/pose.csv") == before);
  }
  SECTION("entries out of order are refused, naming the line") {
    std::string text = ReadFile(journal);
    const std::size_t second = text.find('\n') + 1, third = text.find('\n', second) + 1;
    const std::string line2 = text.substr(second, third - second);
    text.erase(second, third - second);  // row 0 of pass 1 missing: row 1 comes first
    { std::ofstream(journal, std::ios::trunc) << text << line2; }
    RefineRunOptions again = ro;
    again.resume = true;
    CHECK_THROWS_WITH(RunRefine(s, again), Catch::Matchers::Contains("journal.jsonl: line 2") &&
                                               Catch::Matchers::Contains("row 0 was expected"));
  }
  SECTION("entries beyond the run's passes are refused") {
    RefineRunOptions again = ro;
    again.resume = true;
    RunRefine(s, again);  // completes the journal
    const std::string text = ReadFile(journal);
    const std::size_t last = text.rfind('\n', text.size() - 2) + 1;
    { std::ofstream(journal, std::ios::app) << text.substr(last); }  // the last entry twice
    CHECK_THROWS_WITH(RunRefine(s, again), Catch::Matchers::Contains("journal.jsonl: line 14") &&
                                               Catch::Matchers::Contains("entries beyond"));
  }
  SECTION("without a journal: a warning, and the whole refinement") {
    fs::remove(journal);
    RefineRunOptions again = ro;
    again.resume = true;
    std::vector<std::string> warnings;
    again.warn = [&](const std::string& w) { warnings.push_back(w); };
    const RefineSummary fresh = RunRefine(s, again);
    CHECK(fresh.resumed == 0);
    CHECK(fresh.passes == 4);
    REQUIRE(warnings.size() == 1);
    CHECK_THAT(warnings[0], Catch::Matchers::Contains("no journal"));
    CHECK(files(cut) == files(whole));
  }
}

}  // namespace
}  // namespace ellitrack::track
