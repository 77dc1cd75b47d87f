#include "track/run.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/image_file.h"
#include "io/result_csv.h"
#include "io/summary_json.h"
#include "session_fixture.h"

namespace ellitrack::track {
namespace {

namespace fs = std::filesystem;
const std::string kDefaultModel = std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml";

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

RunSummary Run(const Session& s, const std::string& out, const std::string& frames, bool resume = false,
               std::vector<std::string>* warnings = nullptr) {
  RunOptions o;
  o.out_dir = out;
  o.frames = frames;
  o.resume = resume;
  if (warnings) o.warn = [warnings](const std::string& w) { warnings->push_back(w); };
  return RunTrack(s, o);
}

// A copy of a finished run's result files `names` (from `from`) in a new folder `to`.
void CopyResults(const std::string& from, const std::string& to, std::initializer_list<const char*> names) {
  fs::create_directories(to);
  for (const char* name : names) fs::copy_file(from + "/" + name, to + "/" + name);
}

TEST_CASE("a synthetic sequence is tracked, written frame by frame, and resumed to the same pose.csv") {
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(dir.path(), {.frames = 3, .output = "images = \"1:2\"\n"});
  const Session s = LoadSession(path, kDefaultModel);
  const body::BodyModel& model = s.model;

  const std::string full = dir.File("full");
  std::vector<Progress> progress;
  RunOptions o;
  o.out_dir = full;
  o.frames = "0:2";
  o.progress = [&](const Progress& p) { progress.push_back(p); };
  const RunSummary r = RunTrack(s, o);
  CHECK(r.frames == 2);
  CHECK(r.validation_messages.empty());
  REQUIRE(progress.size() == 2);
  CHECK(progress[1].done == 2);
  CHECK(progress[1].total == 2);

  const io::PoseTable poses = io::ReadPoseCsv(full + "/pose.csv");
  REQUIRE(poses.rows.size() == 2);
  CHECK(poses.rows[1].frame == 1);
  CHECK(poses.rows[1].time == Approx(1.0 / 25.0));
  // The reduced schedule gets the root within 2 cm (measured 3 and 13 mm) of the truth from the perturbed start.
  for (int f = 0; f < 2; ++f)
    for (int d = 0; d < 3; ++d)
      CHECK(std::abs(poses.rows[static_cast<std::size_t>(f)].dof[static_cast<std::size_t>(d)] -
                     testing::TruePose(model, f).dof[static_cast<std::size_t>(d)]) < 0.02);
  CHECK(io::ReadJointsCsv(full + "/joints.csv").rows.size() == 2);
  const nlohmann::json summary = nlohmann::json::parse(ReadAll(full + "/summary.json"));
  CHECK(summary["frames"].size() == 2);
  CHECK(summary["frames"][0]["evaluations"].get<long>() > 0);
  CHECK(summary["frames"][0]["stage_s"].contains("root"));
  {  // every stage run, in order; their evaluations add up to the stage totals
    const nlohmann::json& f0 = summary["frames"][0];
    REQUIRE(!f0["stages"].empty());  // stages without free DoF do not run
    CHECK(f0["stages"].size() <= s.schedule.rounds.size() * s.schedule.stages.size() + 1);
    CHECK(f0["stages"].back()["stage"].get<std::string>() == "sensitivity");  // after the last round
    CHECK(f0["stages"][f0["stages"].size() - 2]["round"].get<std::size_t>() == s.schedule.rounds.size() - 1);
    CHECK(f0["stages"][0]["stage"].get<std::string>() == s.schedule.stages[0].name);
    CHECK(f0["stages"][0]["level"].get<int>() == s.schedule.rounds[0].level);
    long root = 0;
    for (const auto& run : f0["stages"])
      if (run["stage"].get<std::string>() == "root") root += run["evaluations"].get<long>();
    CHECK(root == f0["stage_evaluations"]["root"].get<long>());
    CHECK(root > 0);
  }
  {  // sensitivity.csv: a row per frame, the free DoF probed, the held ones empty
    const io::FrameTable sens = io::ReadFrameCsv(full + "/sensitivity.csv");
    CHECK(sens.names == body::DofNames(model));
    REQUIRE(sens.rows.size() == 2);
    CHECK(sens.rows[1].frame == 1);
    for (std::size_t d = 0; d < sens.names.size(); ++d) {
      INFO(sens.names[d]);
      CHECK(std::isnan(sens.rows[0].values[d]) == !s.schedule.free[d]);
    }
  }
  CHECK(summary["settings"]["schedule"].get<std::string>() == s.schedule_text);
  CHECK(summary["device"].get<std::string>() == r.device);
  CHECK(fs::exists(full + "/images/side/000001_model.png"));
  CHECK(fs::exists(full + "/images/side/000001_target.png"));
  CHECK_FALSE(fs::exists(full + "/images/side/000000_model.png"));
  CHECK(io::ReadImageRgb8(full + "/images/top/000001_model.png").size() == cv::Size(96, 72));
  for (const std::string& cam : testing::CameraNames()) CHECK(fs::exists(full + "/montage_" + cam + ".avi"));

  SECTION("an interrupted run resumed gives the same pose.csv") {
    const std::string part = dir.File("part");
    CHECK(Run(s, part, "0:1").frames == 1);
    // A write cut short: half a line after the last complete row.
    std::ofstream(part + "/pose.csv", std::ios::app) << "1,0.04,0.1";
    const RunSummary resumed = Run(s, part, "0:2", true);
    CHECK(resumed.first_frame == 1);
    CHECK(resumed.frames == 1);
    CHECK(ReadAll(part + "/pose.csv") == ReadAll(full + "/pose.csv"));
    CHECK(ReadAll(part + "/joints.csv") == ReadAll(full + "/joints.csv"));
    CHECK(ReadAll(part + "/sensitivity.csv") == ReadAll(full + "/sensitivity.csv"));
    CHECK(nlohmann::json::parse(ReadAll(part + "/summary.json"))["frames"].size() == 2);
    CHECK(fs::exists(part + "/montage_front_from1.avi"));
    // Nothing left to do.
    CHECK(Run(s, part, "0:2", true).frames == 0);
  }
  SECTION("resuming files that disagree: both cut to the frames they share, the rest tracked again") {
    const std::string part = dir.File("part");
    CopyResults(full, part, {"pose.csv", "joints.csv", "sensitivity.csv", "summary.json"});
    const std::string header = ReadAll(full + "/pose.csv").substr(0, ReadAll(full + "/pose.csv").find('\n') + 1);
    std::ofstream(part + "/pose.csv", std::ios::trunc) << header;  // no rows, joints.csv both
    std::vector<std::string> warnings;
    const RunSummary resumed = Run(s, part, "0:2", true, &warnings);
    CHECK(resumed.first_frame == 0);
    REQUIRE(warnings.size() == 1);
    CHECK_THAT(warnings[0], Catch::Matchers::Contains("joints.csv: 2 complete row(s) after frame none dropped") &&
                                Catch::Matchers::Contains("pose.csv lacks them"));
    CHECK(ReadAll(part + "/pose.csv") == ReadAll(full + "/pose.csv"));
    CHECK(ReadAll(part + "/joints.csv") == ReadAll(full + "/joints.csv"));
    CHECK(ReadAll(part + "/sensitivity.csv") == ReadAll(full + "/sensitivity.csv"));
  }
  SECTION("a frame whose record did not reach summary.json (written last) is tracked again") {
    const std::string part = dir.File("part");
    CopyResults(full, part, {"pose.csv", "joints.csv", "sensitivity.csv", "summary.json"});
    io::SummaryJson::Load(part + "/summary.json", 0).Write();  // frame 1's record lost in a crash
    std::vector<std::string> warnings;
    CHECK(Run(s, part, "0:2", true, &warnings).first_frame == 1);
    REQUIRE(warnings.size() == 1);
    CHECK_THAT(warnings[0], Catch::Matchers::Contains("summary.json lacks them"));
    CHECK(ReadAll(part + "/pose.csv") == ReadAll(full + "/pose.csv"));
    CHECK(nlohmann::json::parse(ReadAll(part + "/summary.json"))["frames"].size() == 2);
  }
  SECTION("a missing summary.json holds no frame: everything is tracked again") {
    const std::string part = dir.File("part");
    CopyResults(full, part, {"pose.csv", "joints.csv", "sensitivity.csv"});
    std::vector<std::string> warnings;
    CHECK(Run(s, part, "0:2", true, &warnings).first_frame == 0);
    REQUIRE(warnings.size() == 1);
    CHECK_THAT(warnings[0], Catch::Matchers::Contains("summary.json (missing) lacks them"));
    CHECK(ReadAll(part + "/pose.csv") == ReadAll(full + "/pose.csv"));
    CHECK(nlohmann::json::parse(ReadAll(part + "/summary.json"))["frames"].size() == 2);
  }
  SECTION("a malformed file to resume is refused before any file is cut") {
    const std::string part = dir.File("part");
    CopyResults(full, part, {"pose.csv", "joints.csv", "sensitivity.csv"});
    const std::string pose = ReadAll(full + "/pose.csv");
    std::ofstream(part + "/pose.csv", std::ios::trunc) << pose.substr(0, pose.rfind('\n', pose.size() - 2) + 1);
    std::ofstream(part + "/summary.json") << "{garbage";
    CHECK_THROWS_WITH(Run(s, part, "0:2", true), Catch::Matchers::Contains("summary.json"));
    CHECK(ReadAll(part + "/joints.csv") == ReadAll(full + "/joints.csv"));
    CHECK(ReadAll(part + "/sensitivity.csv") == ReadAll(full + "/sensitivity.csv"));
  }
  SECTION("a fresh run into a finished track's folder keeps the earlier one in previous/") {
    const std::string again = dir.File("again");
    fs::copy(full, again, fs::copy_options::recursive);
    fs::create_directories(again + "/refined");
    std::ofstream(again + "/refined/pose.csv") << "its refinement\n";
    std::ofstream(again + "/notes.txt") << "the user's\n";
    std::ofstream(again + "/images/side/input.png") << "not the track's\n";
    std::vector<std::string> earlier;  // the finished track's files, relative to its folder
    for (const auto& e : fs::recursive_directory_iterator(full))
      if (e.is_regular_file()) earlier.push_back(fs::relative(e.path(), full).string());
    REQUIRE(earlier.size() > 6);
    CHECK(Run(s, again, "0:1").frames == 1);
    for (const std::string& f : earlier) {
      INFO(f);
      CHECK(ReadAll(again + "/previous/" + f) == ReadAll(full + "/" + f));
    }
    CHECK(ReadAll(again + "/previous/refined/pose.csv") == "its refinement\n");
    CHECK_FALSE(fs::exists(again + "/refined"));
    CHECK(ReadAll(again + "/notes.txt") == "the user's\n");  // not the track's: left in place
    CHECK(ReadAll(again + "/images/side/input.png") == "not the track's\n");
    CHECK_FALSE(fs::exists(again + "/images/side/000001_model.png"));  // moved; this 0:1 run writes no PNGs (images 1:2)
    CHECK(io::ReadPoseCsv(again + "/pose.csv").rows.size() == 1);
    // Another fresh run replaces previous/ with the run before it.
    CHECK(Run(s, again, "0:1").frames == 1);
    CHECK(io::ReadPoseCsv(again + "/previous/pose.csv").rows.size() == 1);
    CHECK_FALSE(fs::exists(again + "/previous/refined"));
    // A resumed run moves nothing.
    CHECK(Run(s, again, "0:2", true).frames == 1);
    CHECK(io::ReadPoseCsv(again + "/previous/pose.csv").rows.size() == 1);
    CHECK(ReadAll(again + "/pose.csv") == ReadAll(full + "/pose.csv"));
    // A fresh run that fails before its first frame leaves a header-only
    // pose.csv; the next fresh run must not push previous/ out for it.
    const std::string kept = ReadAll(again + "/previous/pose.csv");
    { io::PoseCsvWriter header_only(again + "/pose.csv", body::DofNames(model)); }  // what such a run leaves
    CHECK(Run(s, again, "0:1").frames == 1);
    CHECK(ReadAll(again + "/previous/pose.csv") == kept);
    // previous/ that is not ours is refused, not deleted.
    fs::remove_all(again + "/previous");
    std::ofstream(again + "/previous") << "a file of the user's\n";
    CHECK_THROWS_WITH(Run(s, again, "0:1"), Catch::Matchers::Contains(again + "/previous: is not a folder: move it away"));
    CHECK(ReadAll(again + "/previous") == "a file of the user's\n");
    fs::remove(again + "/previous");
    fs::create_directories(again + "/previous/thesis");
    CHECK_THROWS_WITH(Run(s, again, "0:1"), Catch::Matchers::Contains("holds thesis, which no run put there"));
    CHECK(fs::is_directory(again + "/previous/thesis"));
  }
  SECTION("output.sensitivity = false: no sensitivity.csv, the same track") {
    Session plain = s;
    plain.output.sensitivity = false;
    plain.output.montage = false;
    const std::string out = dir.File("nosens_out");
    fs::create_directories(out);
    fs::copy_file(full + "/sensitivity.csv", out + "/sensitivity.csv");  // an earlier run's
    CHECK(Run(plain, out, "0:2").frames == 2);
    CHECK_FALSE(fs::exists(out + "/sensitivity.csv"));
    CHECK(ReadAll(out + "/pose.csv") == ReadAll(full + "/pose.csv"));
  }
  SECTION("a stop request ends the run cleanly after the current frame") {
    std::atomic<bool> stop{false};
    RunOptions o2;
    o2.out_dir = dir.File("stopped");
    o2.frames = "0:3";
    o2.stop = &stop;
    o2.progress = [&](const Progress&) { stop = true; };
    const RunSummary stopped = RunTrack(s, o2);
    CHECK(stopped.interrupted);
    CHECK(stopped.frames == 1);
    CHECK(io::ReadPoseCsv(o2.out_dir + "/pose.csv").rows.size() == 1);
  }
  SECTION("render draws the poses of a pose CSV") {
    const std::string out = dir.File("render");
    CHECK(RunRender(s, full + "/pose.csv", out, "1:2", "", {}) == 1);
    for (const char* kind : {"model", "segment", "target"})
      CHECK(fs::exists(out + "/front/000001_" + std::string(kind) + ".png"));
    CHECK_FALSE(fs::exists(out + "/front/000000_model.png"));
    // The poses again with the tracker's frame score: the track's own score
    // (of the unrounded pose; pose.csv rounds to 0.01 mm / 0.001 deg).
    const io::PoseTable scored = io::ReadPoseCsv(out + "/pose.csv");
    const io::PoseTable tracked = io::ReadPoseCsv(full + "/pose.csv");
    REQUIRE(scored.rows.size() == 1);
    CHECK(scored.rows[0].frame == 1);
    CHECK(scored.rows[0].dof == tracked.rows[1].dof);
    CHECK(scored.rows[0].score == Approx(tracked.rows[1].score).epsilon(1e-3));
    CHECK(scored.rows[0].score != Approx(tracked.rows[0].score).epsilon(1e-3));  // frame 1's images, not frame 0's
    // And their joint centres, as the track wrote them (from the unrounded
    // pose: within the 0.01 mm the files are written to, plus the rounding).
    const io::JointsTable joints = io::ReadJointsCsv(out + "/joints.csv");
    const io::JointsTable tracked_joints = io::ReadJointsCsv(full + "/joints.csv");
    REQUIRE(joints.rows.size() == 1);
    CHECK(joints.joint_names == tracked_joints.joint_names);
    CHECK(joints.rows[0].frame == 1);
    REQUIRE(joints.rows[0].centres.size() == tracked_joints.rows[1].centres.size());
    for (std::size_t k = 0; k < joints.rows[0].centres.size(); ++k)
      CHECK(glm::distance(joints.rows[0].centres[k], tracked_joints.rows[1].centres[k]) < 1e-4);
  }
  SECTION("render and track refuse a folder whose results they would replace") {
    using Catch::Matchers::Contains;
    using Catch::Matchers::StartsWith;
    const std::string before = ReadAll(full + "/pose.csv");
    CHECK_THROWS_WITH(RunRender(s, full + "/pose.csv", full, "1:2", "", {}),
                      StartsWith(full + "/summary.json: --out: the folder holds a track's results"));
    CHECK(ReadAll(full + "/pose.csv") == before);
    const std::string out = dir.File("render_twice");
    CHECK(RunRender(s, full + "/pose.csv", out, "1:2", "", {}) == 1);
    CHECK(RunRender(s, full + "/pose.csv", out, "0:1", "", {}) == 1);  // its own folder again: fine
    CHECK_THROWS_WITH(RunRender(s, out + "/pose.csv", out, "", "", {}), Contains("would replace its own input"));
    CHECK(io::ReadPoseCsv(out + "/pose.csv").rows.size() == 1);
    const std::string synth = dir.File("synth_like");
    fs::create_directories(synth);
    testing::WriteText(synth + "/truth.csv", "the truth\n");
    testing::WriteText(synth + "/joints.csv", "its joints\n");
    CHECK_THROWS_WITH(Run(s, synth, "0:1"), StartsWith(synth + "/truth.csv: --out: the folder holds a synthetic truth"));
    CHECK_THROWS_WITH(RunRender(s, full + "/pose.csv", synth, "1:2", "", {}), Contains("holds a synthetic truth"));
    CHECK(ReadAll(synth + "/joints.csv") == "its joints\n");
    CHECK_FALSE(fs::exists(synth + "/pose.csv"));
  }
}

TEST_CASE("run errors: a missing frame, an unreadable frame, a resume gap") {
  using Catch::Matchers::Contains;
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(dir.path(), {.frames = 3});
  const Session s = LoadSession(path, kDefaultModel);
  SECTION("a range beyond the frames, before any output is touched") {
    CHECK(Run(s, dir.File("o"), "0:1").frames == 1);
    const std::string before = ReadAll(dir.File("o/pose.csv"));
    CHECK_THROWS_WITH(Run(s, dir.File("o"), "0:5"), Contains("--frames: ") && Contains("0:5"));
    Session bad = s;
    bad.output.images = "2:9";
    CHECK_THROWS_WITH(Run(bad, dir.File("o"), ""), Contains("session.toml: output.images: ") && Contains("2:9"));
    CHECK_THROWS_WITH(Run(bad, dir.File("o"), "", true), Contains("output.images"));
    CHECK(ReadAll(dir.File("o/pose.csv")) == before);
  }
  SECTION("an unreadable frame names the file and the frame") {
    testing::WriteText(dir.File("side/0001.png"), "not a png");
    CHECK_THROWS_WITH(Run(s, dir.File("o"), "0:2"), Contains("side/0001.png") && Contains("frame 1"));
    // The finished frame is kept.
    CHECK(io::ReadPoseCsv(dir.File("o/pose.csv")).rows.size() == 1);
  }
  SECTION("resuming a pose.csv that ends before the range") {
    CHECK(Run(s, dir.File("o"), "0:1").frames == 1);
    CHECK_THROWS_WITH(Run(s, dir.File("o"), "2:3", true), Contains("cannot resume"));
  }
}

// The benchmark through the whole run loop: 3 views at 768x576, the
// default schedule (all 57 DoF free), 3 frames; prints seconds per frame
// split by stage, reading and writing. Hidden: run it by its tag,
//   build/tests/track/test_track_run "[.bench]"
TEST_CASE("benchmark: 3 views at 768x576, default schedule", "[.bench]") {
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(
      dir.path(), {.frames = 3, .width = 768, .height = 576, .output = "montage = false\n", .reduced_schedule = false});
  const RunSummary r = Run(LoadSession(path, kDefaultModel), dir.File("out"), "0:3");
  const nlohmann::json summary = nlohmann::json::parse(ReadAll(dir.File("out/summary.json")));
  std::printf("device %s, %d frames, %.2f s in all\n", r.device.c_str(), r.frames, r.wall_s);
  for (const auto& f : summary["frames"]) {
    std::printf("frame %d: search %.3f s (%ld evaluations), read %.3f s, write %.3f s; stages:", f["frame"].get<int>(),
                f["wall_s"].get<double>(), f["evaluations"].get<long>(), f["read_s"].get<double>(),
                f["write_s"].get<double>());
    for (const auto& [stage, s] : f["stage_s"].items()) std::printf(" %s %.3f", stage.c_str(), s.get<double>());
    std::printf("\n  by round and stage (s / evaluations):");
    for (const auto& st : f["stages"])
      std::printf(" %d.%s %.3f/%ld", st["round"].get<int>(), st["stage"].get<std::string>().c_str(),
                  st["wall_s"].get<double>(), st["evaluations"].get<long>());
    std::printf("\n");
  }
  CHECK(r.frames == 3);
}

}  // namespace
}  // namespace ellitrack::track
