#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/result_csv.h"
#include "session_fixture.h"
#include "track/run.h"

namespace ellitrack::track {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;

TEST_CASE("refine: every frame searched again, kept only when it scores better, written per pass") {
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(dir.path(), {.frames = 3, .output = "montage = false\n"});
  const Session s = LoadSession(path, std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml");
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
  ro.backward = false;    // the refinement passes alone (the backward pass: its own test below)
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
  const RefineSummary early = RunRefine(s, stopped);
  CHECK(early.interrupted);
  CHECK(early.passes == 0);
  CHECK_FALSE(fs::exists(three + "/refined/pose.csv"));  // the earlier run's files are gone, none written
  stop = false;
  stopped.progress = [&](const RefineProgress& p) { stop = p.done == 3; };
  const RefineSummary late = RunRefine(s, stopped);
  CHECK(late.interrupted);
  CHECK(late.passes == 1);
  CHECK(io::ReadPoseCsv(three + "/refined/pose.csv").rows.size() == 3);
  CHECK(nlohmann::json::parse(ReadFile(three + "/refined/summary.json"))["passes"].size() == 1);

  // No pose.csv to refine: one line naming the file.
  RefineRunOptions none;
  none.dir = dir.File("nothing_here");
  CHECK_THROWS_WITH(RunRefine(s, none), Catch::Matchers::Contains("nothing_here/pose.csv") &&
                                            Catch::Matchers::Contains("track the session first"));
}

TEST_CASE("refine with several smoothness values: per frame the lowest image score of the refinements") {
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(dir.path(), {.frames = 3, .output = "montage = false\n"});
  const Session s = LoadSession(path, std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml");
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
    ro.backward = false;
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

TEST_CASE("refine's backward pass: rows tracked again from the last, each from the two after it, and resumable") {
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(dir.path(), {.frames = 3, .output = "montage = false\n"});
  const Session s = LoadSession(path, std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml");
  REQUIRE(s.refine.backward);  // the default
  // A forward track that lost frame 0 (the pelvis 0.6 m away, the arms 40
  // degrees off) and holds the truth in frames 1 and 2. The motion is linear
  // in time, so extrapolating frames 2 and 1 backwards gives frame 0's truth.
  const body::Pose truth0 = testing::TruePose(s.model, 0);
  body::Pose lost = truth0;
  testing::Set(s.model, lost, "root_x", truth0.dof[0] + 0.6);
  for (const char* arm : {"l_shoulder_abduction", "r_shoulder_abduction"})
    testing::Set(s.model, lost, arm, truth0.dof[static_cast<std::size_t>(body::FindDof(s.model, arm))] + 40.0);
  const std::string fwd = dir.File("fwd");
  fs::create_directories(fwd);
  {
    io::PoseCsvWriter w(fwd + "/pose.csv", body::DofNames(s.model));
    w.Write(0, 0.0, lost.dof, 0.0);
    for (int f = 1; f < 3; ++f) w.Write(f, f / 25.0, testing::TruePose(s.model, f).dof, 0.0);
  }
  const std::string copy = dir.File("copy");
  fs::create_directories(copy);
  fs::copy_file(fwd + "/pose.csv", copy + "/pose.csv");
  auto root_x_error = [&](const std::string& d) {
    return std::abs(io::ReadPoseCsv(d + "/refined/pose.csv").rows[0].dof[0] - truth0.dof[0]);
  };

  // Control: a refinement pass alone starts the first row from its own estimate and stays lost.
  RefineRunOptions control;
  control.dir = copy;
  control.passes = 1;
  control.smoothness = {0.0};
  control.backward = false;
  RunRefine(s, control);
  CHECK(root_x_error(copy) > 0.3);

  RefineRunOptions ro;
  ro.dir = fwd;
  ro.passes = 0;  // the backward pass alone
  std::vector<RefineProgress> seen;
  ro.progress = [&](const RefineProgress& p) { seen.push_back(p); };
  const RefineSummary rs = RunRefine(s, ro);
  CHECK_FALSE(rs.interrupted);
  CHECK(rs.passes == 0);
  CHECK(rs.backward_improved >= 1);
  CHECK(rs.validation_messages.empty());
  REQUIRE(seen.size() == 3);
  CHECK(seen.back().pass == 1);
  CHECK(seen.back().passes == 1);
  CHECK(seen.back().done == 3);
  CHECK(root_x_error(fwd) < 0.01);
  const io::PoseTable kept = io::ReadPoseCsv(fwd + "/refined/pose.csv");
  REQUIRE(kept.rows.size() == 3);
  const nlohmann::json rj = nlohmann::json::parse(ReadFile(fwd + "/refined/summary.json"));
  CHECK(rj["settings"]["backward"].get<bool>());
  REQUIRE(rj["passes"].size() == 1);
  const nlohmann::json& pass = rj["passes"][0];
  CHECK(pass["pass"].get<int>() == 0);
  CHECK(pass["backward"].get<bool>());
  CHECK(pass["improved"].get<int>() == rs.backward_improved);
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
  const std::vector<std::string> whole = {ReadFile(fwd + "/refined/pose.csv"), ReadFile(fwd + "/refined/joints.csv")};

  // Stopped after two rows: no files, the journal holds both; resumed: the same files.
  std::atomic<bool> stop{false};
  RefineRunOptions stopped = ro;
  stopped.stop = &stop;
  stopped.progress = [&](const RefineProgress& p) { stop = p.pass == 1 && p.done == 2; };
  const RefineSummary cut = RunRefine(s, stopped);
  CHECK(cut.interrupted);
  CHECK(cut.backward_improved == -1);
  CHECK_FALSE(fs::exists(fwd + "/refined/pose.csv"));
  std::size_t lines = 0;
  for (char c : ReadFile(fwd + "/refined/journal.jsonl")) lines += c == '\n' ? 1 : 0;
  CHECK(lines == 1 + 2);
  RefineRunOptions again = ro;
  again.progress = {};
  again.resume = true;
  again.backward = false;  // a journal of a run with the backward pass, resumed without it
  CHECK_THROWS_WITH(RunRefine(s, again), Catch::Matchers::Contains("journal.jsonl: line 1: backward"));
  again.backward.reset();
  const RefineSummary resumed = RunRefine(s, again);
  CHECK(resumed.resumed == 2);
  CHECK(resumed.backward_improved == rs.backward_improved);
  CHECK(std::vector<std::string>{ReadFile(fwd + "/refined/pose.csv"), ReadFile(fwd + "/refined/joints.csv")} == whole);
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
  ro.backward = false;         // (the backward pass's resume: its own test)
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
  std::atomic<bool> stop{false};
  RefineRunOptions stopped = ro;
  stopped.stop = &stop;
  stopped.progress = [&](const RefineProgress& p) { stop = p.pass == 3 && p.done == 2; };
  const RefineSummary first = RunRefine(s, stopped);
  REQUIRE(first.interrupted);
  CHECK(first.passes == 2);
  const std::string journal = cut + "/refined/journal.jsonl";
  std::size_t lines = 0;
  for (char c : ReadFile(journal)) lines += c == '\n' ? 1 : 0;
  CHECK(lines == 1 + 8);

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
