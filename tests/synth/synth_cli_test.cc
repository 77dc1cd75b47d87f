// End-to-end: `ellitrack synth` writes a sequence that `ellitrack track`
// tracks as is; one-line errors.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "common/cli_run.h"

#include "common/temp_dir.h"
#include "camera/calib_toml.h"
#include "io/result_csv.h"
#include "synth_test_util.h"

namespace ellitrack::synth {
namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using test_support::RequireOneLineError;
using test_support::Slurp;
using test_support::Run;
using Result = test_support::CliResult;

TEST_CASE("ellitrack synth writes a 2-frame sequence that ellitrack track runs as is") {
  test_support::TempDir dir;
  testing::WriteTestMotion(dir.File("m.csv"), 2, 25.0);
  const Result r = Run(dir, "synth " + testing::PaperScenePath() + " --motion " + dir.File("m.csv") + " --out " +
                                dir.File("seq") + " --scale 0.125 --noise 1.5 --blur 0.4 --seed 3");
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("wrote 2 frames of 3 cameras at 25 frames/s"));
  CHECK(r.err.empty());
  for (const char* f : {"session.toml", "Calib.toml", "model.toml", "truth.csv", "joints.csv", "front/0001.png",
                        "background/top.png", "digitised/side.csv"})
    CHECK(fs::exists(dir.File("seq/") + f));
  const Result t = Run(dir, "track " + dir.File("seq/session.toml") + " --device cpu --quiet");
  INFO("track stderr: " << t.err);
  REQUIRE(t.code == 0);
  const io::PoseTable pose = io::ReadPoseCsv(dir.File("seq/track/pose.csv"));
  const io::PoseTable truth = io::ReadPoseCsv(dir.File("seq/truth.csv"));
  REQUIRE(pose.rows.size() == 2);
  CHECK(pose.dof_names == truth.dof_names);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(pose.rows[k].frame == truth.rows[k].frame);
    CHECK(pose.rows[k].time == Approx(truth.rows[k].time));
    // At 96 x 72 (about 4 cm per pixel) the pelvis is found within a few pixels.
    const glm::dvec3 d(pose.rows[k].dof[0] - truth.rows[k].dof[0], pose.rows[k].dof[1] - truth.rows[k].dof[1],
                       pose.rows[k].dof[2] - truth.rows[k].dof[2]);
    CHECK(glm::length(d) < 0.15);
  }
}

// Three wide-angle cameras (256 x 192, 45 degrees; the side one portrait,
// 192 x 256) 3.5 m from the body, aimed beside it so that it sits where their
// lenses bend most: barrel distortion (up to about 8 px), principal points off
// the centre, non-square pixels, roll.
const char* kLensScene = R"(
[[camera]]
name = "front"
position = [3.5, 0.3, 1.4]
look_at = [0.0, -0.8, 1.6]
width = 256
height = 192
hfov = 45
aspect = 1.01
principal_point = [132.0, 91.5]
roll = 4
distortion = [-0.25, 0.08, 0.001, -0.001, 0.0]

[[camera]]
name = "side"
position = [0.3, -3.5, 1.2]
look_at = [0.9, 0.0, 1.5]
width = 192
height = 256
hfov = 36
principal_point = [100.0, 123.5]
roll = -3
distortion = [-0.2, 0.05, -0.001, 0.0008, 0.0]

[[camera]]
name = "top"
position = [0.3, 0.2, 4.5]
look_at = [-0.5, 0.6, 1.0]
width = 256
height = 192
hfov = 45
aspect = 0.99
distortion = [-0.22, 0.06, 0.0, 0.0, 0.0]
)";

TEST_CASE("through lenses with distortion, synth's images and Calib.toml agree, and track finds the body") {
  test_support::TempDir dir;
  testing::WriteTestMotion(dir.File("m.csv"), 2, 25.0);
  std::ofstream(dir.File("lens.toml")) << kLensScene;
  const Result r = Run(dir, "synth " + dir.File("lens.toml") + " --motion " + dir.File("m.csv") + " --out " +
                                dir.File("seq") + " --noise 1 --blur 0.4 --seed 2 --frames 0:1");
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);
  const camera::CameraSet cams = camera::ReadCalibToml(dir.File("seq/Calib.toml"));
  REQUIRE(cams.size() == 3);
  CHECK(cams[0].distortion[0] == -0.25);
  CHECK(cams[1].cx == 100.0);
  CHECK(cams[1].height == 256);  // a portrait camera beside landscape ones
  CHECK(cams[0].fy == Approx(1.01 * cams[0].fx));

  const std::string session = dir.File("seq/session.toml");
  const Result t = Run(dir, "track " + session + " --device cpu --quiet");
  INFO("track stderr: " << t.err);
  REQUIRE(t.code == 0);
  const io::JointsTable tracked = io::ReadJointsCsv(dir.File("seq/track/joints.csv"));
  const io::JointsTable truth = io::ReadJointsCsv(dir.File("seq/joints.csv"));
  REQUIRE(tracked.rows.size() == 1);
  // The first frame (from the digitised points): the joint centres (not the
  // hand and foot tips: a foot's turn is barely seen at this resolution)
  // within about a pixel. (The frames after it are the forward pass's, which
  // may lose a leg at this size through a pinhole as well: docs/track.md.)
  for (std::size_t k = 0; k < 1; ++k) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t j = 0; j < truth.joint_names.size(); ++j) {
      if (truth.joint_names[j].ends_with("_tip")) continue;
      sum += std::pow(glm::length(tracked.rows[k].centres[j] - truth.rows[k].centres[j]), 2);
      ++n;
    }
    REQUIRE(n >= 10);
    const double rms = std::sqrt(sum / n);
    INFO("frame " << k << ": joint centres " << rms * 1000 << " mm RMS (about 11 mm per pixel)");
    CHECK(rms < 0.015);
  }

  // The truth scores better against the images with the lenses' distortion
  // than with the same cameras taken as pinholes.
  auto frame_scores = [&](const std::string& out) {
    const Result render = Run(dir, "render " + session + " --pose " + dir.File("seq/truth.csv") + " --out " +
                                       dir.File(out) + " --device cpu");
    INFO("render stderr: " << render.err);
    REQUIRE(render.code == 0);
    std::vector<double> scores;
    for (const io::PoseRow& row : io::ReadPoseCsv(dir.File(out + "/pose.csv")).rows) scores.push_back(row.score);
    return scores;
  };
  const std::vector<double> with_lenses = frame_scores("lens");
  camera::CameraSet pinholes = cams;
  for (camera::Camera& c : pinholes) c.distortion = {};
  camera::WriteCalibToml(dir.File("seq/Calib.toml"), pinholes);
  const std::vector<double> as_pinholes = frame_scores("pinhole");
  REQUIRE(with_lenses.size() == 1);
  REQUIRE(as_pinholes.size() == 1);
  for (std::size_t k = 0; k < 1; ++k) {
    INFO("frame " << k << ": truth scores " << with_lenses[k] << " with the lenses, " << as_pinholes[k]
                  << " as pinholes");
    CHECK(with_lenses[k] < as_pinholes[k]);
  }
}

TEST_CASE("ellitrack synth fails with one line and exit code 1") {
  test_support::TempDir dir;
  testing::WriteTestMotion(dir.File("m.csv"), 2);
  const std::string scene = testing::PaperScenePath(), motion = dir.File("m.csv"), out = " --out " + dir.File("o");
  SECTION("missing scene") {
    RequireOneLineError(Run(dir, "synth " + dir.File("no.toml") + " --motion " + motion + out), "no.toml");
  }
  SECTION("missing motion") {
    RequireOneLineError(Run(dir, "synth " + scene + " --motion " + dir.File("no.csv") + out), "no.csv");
  }
  SECTION("negative noise") {
    RequireOneLineError(Run(dir, "synth " + scene + " --motion " + motion + out + " --noise -1"), "--noise");
  }
  SECTION("NaN blur") {
    RequireOneLineError(Run(dir, "synth " + scene + " --motion " + motion + out + " --blur nan"), "--blur");
  }
  SECTION("NaN in the motion") {
    std::string text = Slurp(motion);
    const std::size_t row = text.find('\n') + 1;
    const std::size_t a = text.find(',', text.find(',', row) + 1);  // before root_x
    text.replace(a + 1, text.find(',', a + 1) - a - 1, "nan");
    std::ofstream(motion) << text;
    RequireOneLineError(Run(dir, "synth " + scene + " --motion " + motion + out), "line 2 (frame 0) root_x: no finite value");
  }
  SECTION("frames beyond the motion") {
    RequireOneLineError(Run(dir, "synth " + scene + " --motion " + motion + out + " --frames 0:9"), "0:9");
  }
}

}  // namespace
}  // namespace ellitrack::synth
