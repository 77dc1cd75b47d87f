#include "synth/motion.h"

#include <fstream>

#include <catch2/catch.hpp>

#include "body/model.h"
#include "core/error.h"
#include "io/result_csv.h"
#include "common/temp_dir.h"
#include "synth_test_util.h"

namespace ellitrack::synth {
namespace {

using Catch::Matchers::Contains;

std::string Error(const std::string& path) {
  try {
    LoadMotion(path, testing::Adult());
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST_CASE("a motion is a pose CSV with the model's DoF and its rate comes from the time column") {
  test_support::TempDir dir;
  const std::string path = dir.File("m.csv");
  testing::WriteTestMotion(path, 4, 30.0);
  const Motion m = LoadMotion(path, testing::Adult());
  REQUIRE(m.poses.size() == 4);
  CHECK(m.fps == 30.0);  // 1/30 s written with 6 decimals, rounded back
  CHECK(m.frames == std::vector<int>{0, 1, 2, 3});
  CHECK(m.poses[2].dof[2] == Approx(1.03));

  testing::WriteTestMotion(path, 1);
  CHECK(LoadMotion(path, testing::Adult()).fps == 25.0);
  // 240 fps, three rows: 1/240 s reads 0.004167 with 6 decimals; the rate is still whole.
  testing::WriteTestMotion(path, 3, 240.0);
  CHECK(LoadMotion(path, testing::Adult()).fps == 240.0);
  testing::WriteTestMotion(path, 5, 29.97);  // NTSC: to 0.001
  CHECK(LoadMotion(path, testing::Adult()).fps == Approx(29.97).margin(1e-9));
}

TEST_CASE("a motion's rows must be evenly spaced in time") {
  test_support::TempDir dir;
  const std::string path = dir.File("m.csv");
  {
    io::PoseCsvWriter w(path, body::DofNames(testing::Adult()));
    for (double t : {0.0, 0.04, 0.1}) w.Write(static_cast<int>(t * 25.0 + 0.5), t, testing::TestPose(0).dof, 0.0);
  }
  CHECK_THAT(Error(path), Contains("m.csv: frame 1: time") && Contains("evenly spaced"));
  {  // Milliseconds for seconds: 0.025 frames/s.
    io::PoseCsvWriter w(path, body::DofNames(testing::Adult()));
    for (int f = 0; f < 3; ++f) w.Write(f, 40.0 * f, testing::TestPose(0).dof, 0.0);
  }
  CHECK_THAT(Error(path), Contains("m.csv: frame 1: time") && Contains("times are seconds (milliseconds given?)"));
}

TEST_CASE("motion errors name the file and the column") {
  test_support::TempDir dir;
  const std::string path = dir.File("m.csv");
  testing::WriteTestMotion(path, 3);
  const std::string text = Slurp(path);
  std::string bad = text;
  bad.replace(bad.find("l_knee_flexion"), 14, "l_knee_flex");
  Write(path, bad);
  CHECK_THAT(Error(path), Contains("m.csv: line 1: column") && Contains("'l_knee_flex' where the model has 'l_knee_flexion'"));
  // NaN (an empty field) in a DoF.
  bad = text;
  const std::size_t line2 = bad.find('\n') + 1;
  const std::size_t f3 = bad.find(',', bad.find(',', bad.find(',', line2) + 1) + 1);  // after root_x
  bad.replace(f3 + 1, bad.find(',', f3 + 1) - f3 - 1, "nan");
  Write(path, bad);
  CHECK_THAT(Error(path), Contains("m.csv: line 2 (frame 0) root_y: no finite value"));
  {  // A DoF beyond the model's limits: a truth the tracker could not reach.
    body::Pose p = testing::TestPose(1);
    p.dof[static_cast<std::size_t>(body::FindDof(testing::Adult(), "l_knee_flexion"))] = 1000.0;
    io::PoseCsvWriter(path, body::DofNames(testing::Adult())).Write(1, 0.02, p.dof, 0.0);
    CHECK_THAT(Error(path), Contains("m.csv: frame 1: l_knee_flexion: outside the model's limits"));
  }
  Write(path, text.substr(0, text.find('\n') + 1));
  CHECK_THAT(Error(path), Contains("no rows"));
  CHECK_THROWS_AS(LoadMotion(dir.File("none.csv"), testing::Adult()), InputError);
}

}  // namespace
}  // namespace ellitrack::synth
