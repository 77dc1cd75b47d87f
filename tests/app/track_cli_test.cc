// End-to-end tests of `ellitrack track` / `ellitrack render`: exit codes,
// one-line errors, the files written, --resume.
#include <algorithm>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "common/cli_run.h"

#include "io/result_csv.h"
#include "session_fixture.h"

namespace ellitrack {
namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using test_support::RequireOneLineError;
using test_support::Slurp;
using test_support::Run;
using Result = test_support::CliResult;

TEST_CASE("ellitrack track writes every output, resumes, and render draws the poses") {
  test_support::TempDir dir;
  const std::string session = track::testing::WriteSessionFixture(dir.path(), {.frames = 2});
  const Result full = Run(dir, "track " + session + " --frames 0:2 --out " + dir.File("full"));
  INFO("stderr: " << full.err);
  REQUIRE(full.code == 0);
  CHECK_THAT(full.out, Contains("tracked 2 frames from 0"));
  CHECK(full.err.empty());  // not a terminal: no progress bar
  for (const char* f : {"pose.csv", "joints.csv", "summary.json", "montage_front.avi"})
    CHECK(fs::exists(dir.File("full/") + f));
  CHECK(io::ReadPoseCsv(dir.File("full/pose.csv")).rows.size() == 2);

  // Interrupted after frame 0 (the session's output folder), then resumed.
  REQUIRE(Run(dir, "track " + session + " --frames 0:1 --quiet").code == 0);
  const Result resumed = Run(dir, "track " + session + " --frames 0:2 --resume --quiet");
  REQUIRE(resumed.code == 0);
  CHECK(resumed.out.empty());
  CHECK(Slurp(dir.File("out/pose.csv")) == Slurp(dir.File("full/pose.csv")));

  // refine (two refinements of two passes: 8 frame visits), its journal cut
  // to 5 of them as an interruption leaves it, then --resume: the same files.
  const std::string refine = "refine " + session + " --passes 2 --smoothness 0,0.1";
  REQUIRE(Run(dir, refine + " --out " + dir.File("full") + " --quiet").code == 0);
  REQUIRE(Run(dir, refine + " --quiet").code == 0);
  const std::string journal = dir.File("out/refined/journal.jsonl");
  std::string text = Slurp(journal);
  std::size_t end = 0;
  for (int line = 0; line < 6; ++line) end = text.find('\n', end) + 1;  // the header and 5 entries
  { std::ofstream(journal, std::ios::trunc) << text.substr(0, end); }
  fs::remove(dir.File("out/refined/pose.csv"));
  const Result more = Run(dir, refine + " --resume");
  INFO("stderr: " << more.err);
  REQUIRE(more.code == 0);
  CHECK_THAT(more.out, Contains("refined 2 frames in 4 passes") && Contains("5 frame visits taken from the journal"));
  CHECK(Slurp(dir.File("out/refined/pose.csv")) == Slurp(dir.File("full/refined/pose.csv")));
  // The default sweep ran first (pass 0, backward); --sweeps 0 leaves it out.
  CHECK(nlohmann::json::parse(Slurp(dir.File("full/refined/summary.json")))["passes"][0]["direction"] == "backward");
  REQUIRE(Run(dir, "refine " + session + " --passes 1 --smoothness 0 --sweeps 0 --quiet").code == 0);
  const nlohmann::json nb = nlohmann::json::parse(Slurp(dir.File("out/refined/summary.json")));
  CHECK(nb["settings"]["sweeps"].get<int>() == 0);
  REQUIRE(nb["passes"].size() == 1);
  CHECK(nb["passes"][0]["pass"].get<int>() == 1);

  const Result render =
      Run(dir, "render " + session + " --pose " + dir.File("full/pose.csv") + " --out " + dir.File("r"));
  REQUIRE(render.code == 0);
  CHECK_THAT(render.out, Contains("rendered 2 poses"));
  CHECK(fs::exists(dir.File("r/side/000001_segment.png")));
}

TEST_CASE("ellitrack track fails with one line and exit code 1") {
  test_support::TempDir dir;
  const std::string session = track::testing::WriteSessionFixture(dir.path(), {.frames = 1});
  const std::string text = Slurp(session);
  SECTION("missing session file") { RequireOneLineError(Run(dir, "track " + dir.File("nope.toml")), "nope.toml"); }
  SECTION("unknown key") {
    track::testing::WriteText(session, "colour = 1\n" + text);
    RequireOneLineError(Run(dir, "track " + session), "session.toml: colour: unknown key");
  }
  SECTION("missing frame") { RequireOneLineError(Run(dir, "track " + session + " --frames 0:2"), "0:2"); }
  SECTION("unreadable frame") {
    track::testing::WriteText(dir.File("top/0000.png"), "garbage");
    RequireOneLineError(Run(dir, "track " + session), "top/0000.png");
  }
  SECTION("size mismatch between calibration and images") {
    camera::CameraSet cams = camera::ReadCalibToml(dir.File("Calib.toml"));
    cams[2].width = 128;
    camera::WriteCalibToml(dir.File("Calib.toml"), cams);
    RequireOneLineError(Run(dir, "track " + session), "camera top: images are 96x72 but the calibration is for 128x72");
  }
  SECTION("unreadable video") {
    std::string t = text;
    t.replace(t.find("front/%04d.png"), 14, "front.mp4");
    track::testing::WriteText(session, t);
    RequireOneLineError(Run(dir, "track " + session), "front.mp4");
  }
  SECTION("an empty video file: our line only, no FFmpeg log") {
    std::string t = text;
    t.replace(t.find("front/%04d.png"), 14, "front.mp4");
    track::testing::WriteText(session, t);
    track::testing::WriteText(dir.File("front.mp4"), "");
    RequireOneLineError(Run(dir, "track " + session), "front.mp4: unreadable video");
  }
  SECTION("a calibration folder without its files: our line only, no OpenCV log") {
    std::filesystem::create_directories(dir.File("calibdir"));
    std::string t = text;
    const std::size_t at = t.find("calibration = ");
    t.replace(at, t.find('\n', at) - at, "calibration = \"calibdir\"");
    track::testing::WriteText(session, t);
    RequireOneLineError(Run(dir, "track " + session), "intri.yml: cannot open file");
  }
  SECTION("initial pose outside the limits") {
    const body::BodyModel& model = track::testing::AdultModel();
    body::Pose bad = track::testing::PerturbedStart(model);
    bad.dof[static_cast<std::size_t>(body::FindDof(model, "r_elbow_flexion"))] = -90.0;
    io::PoseCsvWriter(dir.File("start.csv"), body::DofNames(model)).Write(0, 0.0, bad.dof, 0.0);
    RequireOneLineError(Run(dir, "track " + session), "initial pose outside the limits: r_elbow_flexion");
  }
  SECTION("an initial pose no camera sees (a calibration in other units, another set-up)") {
    const body::BodyModel& model = track::testing::AdultModel();
    body::Pose far = track::testing::PerturbedStart(model);
    far.dof[0] += 90.0;  // 90 m along x: within the root's limits, outside every image
    io::PoseCsvWriter(dir.File("start.csv"), body::DofNames(model)).Write(0, 0.0, far.dof, 0.0);
    RequireOneLineError(Run(dir, "track " + session), "is in no camera's image: check that the calibration");
    CHECK_FALSE(fs::exists(dir.File("out/pose.csv")));
  }
  SECTION("a file where the output folder should be") {
    track::testing::WriteText(dir.File("afile"), "x");
    RequireOneLineError(Run(dir, "track " + session + " --out " + dir.File("afile")),
                        dir.File("afile") + ": --out: cannot create the folder");
  }
  SECTION("an empty --out is refused, not taken for the session's folder") {
    RequireOneLineError(Run(dir, "track " + session + " --out ''"), "--out: must not be empty");
    RequireOneLineError(Run(dir, "refine " + session + " --out ''"), "--out: must not be empty");
    RequireOneLineError(Run(dir, "render " + session + " --pose x.csv --out ''"), "--out: must not be empty");
    CHECK(!fs::exists(dir.File("out")));
  }
  SECTION("inf in the session") {
    track::testing::WriteText(session, "fps = inf\n" + text);
    RequireOneLineError(Run(dir, "track " + session), "session.toml: fps: must be a finite number, not inf");
  }
  SECTION("render: a pose row without images, or no row to draw") {
    const body::BodyModel& model = track::testing::AdultModel();
    io::PoseCsvWriter(dir.File("p50.csv"), body::DofNames(model)).Write(50, 2.0, track::testing::PerturbedStart(model).dof, 0.0);
    RequireOneLineError(Run(dir, "render " + session + " --pose " + dir.File("p50.csv") + " --out " + dir.File("r")),
                        dir.File("p50.csv") + ": frame 50: not among the inputs' frames 0..0");
    {  // a pose outside the model's limits
      body::Pose bent = track::testing::PerturbedStart(model);
      const auto names = body::DofNames(model);
      const std::size_t d = static_cast<std::size_t>(std::find(names.begin(), names.end(), "l_elbow_abduction") - names.begin());
      REQUIRE(d < names.size());
      bent.dof[d] = 1000.0;
      io::PoseCsvWriter(dir.File("bent.csv"), names).Write(0, 0.0, bent.dof, 0.0);
      RequireOneLineError(Run(dir, "render " + session + " --pose " + dir.File("bent.csv") + " --out " + dir.File("r")),
                          dir.File("bent.csv") + ": frame 0: l_elbow_abduction: outside the model's limits");
      // Within the file's rounding (0.001 deg) of the limit: a tracked pose at the limit, drawn on it.
      bent.dof[d] = body::DofLimits(model)[d].max + 0.0004;
      io::PoseCsvWriter(dir.File("at_limit.csv"), names).Write(0, 0.0, bent.dof, 0.0);
      CHECK(Run(dir, "render " + session + " --pose " + dir.File("at_limit.csv") + " --out " + dir.File("r_limit")).code == 0);
      CHECK(io::ReadPoseCsv(dir.File("r_limit/pose.csv")).rows.at(0).dof[d] == body::DofLimits(model)[d].max);
    }
    io::PoseCsvWriter(dir.File("none.csv"), body::DofNames(model));
    RequireOneLineError(Run(dir, "render " + session + " --pose " + dir.File("none.csv") + " --out " + dir.File("r")),
                        dir.File("none.csv") + ": no row for the frames 0..0: nothing to draw");
    CHECK_FALSE(std::filesystem::exists(dir.File("r")));  // refused before writing anything
  }
  SECTION("render without --pose is a usage error: one line, exit 1") {
    RequireOneLineError(Run(dir, "render " + session + " --out " + dir.File("r")), "--pose");
  }
  SECTION("nan option values are refused (CLI11's ranges let nan through)") {
    RequireOneLineError(Run(dir, "refine " + session + " --smoothness 0,nan"),
                        "--smoothness: value nan is not a finite number in 0 .. 1e+09");
    // Lists are parsed item by item: an empty item is an error, not dropped.
    RequireOneLineError(Run(dir, "refine " + session + " --smoothness 1,,2"), "--smoothness: '1,,2' has an empty item");
    RequireOneLineError(Run(dir, "refine " + session + " --smoothness , --quiet"), "--smoothness: ',' has an empty item");
    RequireOneLineError(Run(dir, "bench --batches 1,,16"), "--batches: '1,,16' has an empty item");
    RequireOneLineError(Run(dir, "bench --batches 1.5"), "--batches: '1.5' is not a whole number");
    RequireOneLineError(Run(dir, "model " + std::string(ELLITRACK_DEFAULT_SOURCE_DIR) +
                                     "/assets/models/adult.toml --stature nan --out " + dir.File("m.toml")),
                        "--stature: value nan is not a finite number in 0.3 .. 3");
    CHECK_FALSE(std::filesystem::exists(dir.File("m.toml")));
  }
  SECTION("bad values of the other commands: one line naming the option, nothing written") {
    const std::string model = std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml";
    RequireOneLineError(Run(dir, "model " + model + " --preview " + dir.File("p.txt")), "--preview: must name a .png file");
    RequireOneLineError(Run(dir, "model " + model + " --preview " + dir.File("p.png") + " --set l_knee_flexion=1000"),
                        "--set l_knee_flexion=1000: outside the model's limits");
    CHECK_FALSE(fs::exists(dir.File("p.png")));
    RequireOneLineError(Run(dir, "model " + model + " --set l_knee_flexion=60"), "--set requires --preview");
    RequireOneLineError(Run(dir, "model " + model + " --preview " + dir.File("p.png") +
                                     " --set l_knee_flexion=60,l_knee_flexion=30"),
                        "--set l_knee_flexion=30: that DoF is set twice");
    {  // an output folder that does not exist: refused before the summary is printed
      const auto r = Run(dir, "model " + model + " --out " + dir.File("no_folder/m.toml"));
      RequireOneLineError(r, dir.File("no_folder/m.toml") + ": --out: its folder " + dir.File("no_folder") + " does not exist");
      CHECK(r.out.empty());
    }
    CHECK_FALSE(fs::exists(dir.File("p.png")));
    RequireOneLineError(Run(dir, "bench --width -5 --no-cpu"), "--width");
    RequireOneLineError(Run(dir, "bench --seconds nan --no-cpu"), "--seconds");
    RequireOneLineError(Run(dir, "frobnicate " + session), "unknown command 'frobnicate'");
    RequireOneLineError(Run(dir, "track " + session + " --frames ''"), "--frames: must not be empty");
    const body::BodyModel& m = track::testing::AdultModel();
    fs::create_directories(dir.File("empty_track"));
    io::PoseCsvWriter(dir.File("empty_track/pose.csv"), body::DofNames(m));
    RequireOneLineError(Run(dir, "refine " + session + " --out " + dir.File("empty_track")),
                        "empty_track/pose.csv: line 2: no rows");
    CHECK_FALSE(fs::exists(dir.File("empty_track/refined")));
  }
  SECTION("an unexpected argument is a usage error: one line, exit 1") {
    RequireOneLineError(Run(dir, "track " + session + " extra.toml"), "not expected: extra.toml (see --help)");
  }
}

}  // namespace
}  // namespace ellitrack
