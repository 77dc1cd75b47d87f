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
