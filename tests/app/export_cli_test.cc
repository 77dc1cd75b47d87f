// End to end: `ellitrack export` writes joints.csv as .trc and pose.csv as
// .mot, and refuses bad input with one line and exit code 1, leaving an
// existing output file as it was.
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>

#include "common/cli_run.h"
#include "common/temp_dir.h"
#include "io/result_csv.h"

namespace ellitrack {
namespace {

using Catch::Matchers::Contains;
using test_support::RequireOneLineError;
using test_support::Run;
using test_support::Slurp;

void WriteResults(const test_support::TempDir& dir) {
  io::JointsCsvWriter joints(dir.File("joints.csv"), {"root", "l_knee"});
  io::PoseCsvWriter pose(dir.File("pose.csv"), {"root_x", "root_y", "root_z", "l_knee_flexion"});
  for (int f = 0; f < 3; ++f) {
    joints.Write(f, f / 50.0, {{0.1 * f, 0.2, 0.9}, {0.1 * f, 0.25, 0.5}});
    pose.Write(f, f / 50.0, {0.1 * f, 0.2, 0.9, 10.0 * f}, 100.0);
  }
  io::JointsCsvWriter one(dir.File("one.csv"), {"root"});
  one.Write(0, 0.0, {{0.1, 0.2, 0.9}});
  io::PoseCsvWriter same_time(dir.File("same_time.csv"), {"root_x"});
  for (int f = 0; f < 3; ++f) same_time.Write(f, f == 2 ? 0.02 : f / 50.0, {0.1}, 1.0);
  io::JointsCsvWriter uneven(dir.File("uneven.csv"), {"root"});
  for (double t : {0.0, 0.02, 0.05}) uneven.Write(static_cast<int>(t * 50.0 + 0.5), t, {{0.1, 0.2, 0.9}});
}

TEST_CASE("export: joints.csv as .trc, pose.csv as .mot") {
  test_support::TempDir dir;
  WriteResults(dir);
  test_support::CliResult r = Run(dir, "export " + dir.File("joints.csv") + " " + dir.File("joints.trc") + " --up y");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("3 frames of 2 joint centres (m) at 50 fps"));
  const std::string trc = Slurp(dir.File("joints.trc"));
  CHECK_THAT(trc, Contains("PathFileType\t4\t(X/Y/Z)\tjoints.trc\n"));
  CHECK_THAT(trc, Contains("\n50.000000\t50.000000\t3\t2\tm\t50.000000\t1\t3\n"));
  CHECK_THAT(trc, Contains("\n3\t0.040000\t0.20000\t0.90000\t-0.20000\t0.20000\t0.50000\t-0.25000\n"));  // Y up

  r = Run(dir, "export " + dir.File("pose.csv") + " " + dir.File("pose.mot"));
  REQUIRE(r.code == 0);
  const std::string mot = Slurp(dir.File("pose.mot"));
  CHECK_THAT(mot, Contains("ellitrack pose\nversion=1\nnRows=3\nnColumns=5\ninDegrees=yes\nendheader\n"));
  CHECK_THAT(mot, Contains("\n0.040000\t0.20000\t0.20000\t0.90000\t20.000\n"));

  r = Run(dir, "export " + dir.File("one.csv") + " " + dir.File("one.trc") + " --rate 25");  // one row: the rate given
  CHECK(r.code == 0);
  CHECK_THAT(Slurp(dir.File("one.trc")), Contains("\n25.000000\t25.000000\t1\t1\tm\t"));
  // A rate given: the Time column follows it (the rows are 50 fps; written at 100).
  r = Run(dir, "export " + dir.File("joints.csv") + " " + dir.File("fast.trc") + " --rate 100");
  REQUIRE(r.code == 0);
  const std::string fast = Slurp(dir.File("fast.trc"));
  CHECK_THAT(fast, Contains("\n100.000000\t100.000000\t3\t2\tm\t100.000000\t1\t3\n"));
  CHECK_THAT(fast, Contains("\n3\t0.020000\t"));
  CHECK_THAT(fast, !Contains("\t0.040000\t"));
}

TEST_CASE("export: bad input is one line naming the file, and an existing output stays") {
  test_support::TempDir dir;
  WriteResults(dir);
  { std::ofstream(dir.File("kept.trc")) << "earlier\n"; }
  RequireOneLineError(Run(dir, "export " + dir.File("uneven.csv") + " " + dir.File("kept.trc")),
                      dir.File("uneven.csv") + ": line 3: time");
  CHECK(Slurp(dir.File("kept.trc")) == "earlier\n");
  RequireOneLineError(Run(dir, "export " + dir.File("one.csv") + " " + dir.File("kept.trc")), "--rate");
  RequireOneLineError(Run(dir, "export " + dir.File("same_time.csv") + " " + dir.File("x.mot")),
                      dir.File("same_time.csv") + ": line 4: time");
  RequireOneLineError(Run(dir, "export " + dir.File("pose.csv") + " " + dir.File("kept.trc")),
                      dir.File("pose.csv") + ": line 1");
  RequireOneLineError(Run(dir, "export " + dir.File("joints.csv") + " " + dir.File("x.mot")),
                      dir.File("joints.csv") + ": line 1");
  CHECK(Slurp(dir.File("kept.trc")) == "earlier\n");
  RequireOneLineError(Run(dir, "export " + dir.File("pose.csv") + " " + dir.File("x.mot") + " --up y"), "--up");
  RequireOneLineError(Run(dir, "export " + dir.File("pose.csv") + " " + dir.File("x.mot") + " --rate 50"), "--rate");
  RequireOneLineError(Run(dir, "export " + dir.File("joints.csv") + " " + dir.File("x.txt")), "x.txt: output");
  RequireOneLineError(Run(dir, "export " + dir.File("missing.csv") + " " + dir.File("x.trc")), "missing.csv");
  RequireOneLineError(Run(dir, "export " + dir.File("joints.csv") + " " + dir.File("no/such/x.trc")),
                      "does not exist");
  RequireOneLineError(Run(dir, "export " + dir.File("joints.csv") + " " + dir.File("x.trc") + " --up x"), "--up");
  RequireOneLineError(Run(dir, "export " + dir.File("joints.csv") + " " + dir.File("x.trc") + " --rate nan"), "--rate");
  CHECK_FALSE(std::filesystem::exists(dir.File("x.trc")));
  CHECK_FALSE(std::filesystem::exists(dir.File("x.mot")));
}

}  // namespace
}  // namespace ellitrack
