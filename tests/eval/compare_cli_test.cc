// End to end: `ellitrack compare` prints the Table 1 figures as text and
// JSON, compares joints.csv files, and fails with one line and exit code 1.
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "common/cli_run.h"
#include <nlohmann/json.hpp>

#include "common/temp_dir.h"
#include "io/result_csv.h"

namespace ellitrack {
namespace {

using Catch::Matchers::Contains;
using test_support::RequireOneLineError;
using test_support::Slurp;
using test_support::Run;
using Result = test_support::CliResult;

// reference: root_z 1.0 -> 1.79 m, root_twist 359 / 10 / 20 deg, l_knee_flexion constant 5.
// tracked: root_z +8 mm on frame 1, root_twist 1 (wraps to +2), 10, 17 (-3).
void WriteTables(const test_support::TempDir& dir) {
  const std::vector<std::string> names = {"root_z", "root_twist", "l_knee_flexion"};
  io::PoseCsvWriter ref(dir.File("ref.csv"), names);
  ref.Write(0, 0.00, {1.0, 359.0, 5.0}, 0.0);
  ref.Write(1, 0.08, {1.79, 10.0, 5.0}, 0.0);
  ref.Write(2, 0.16, {1.2, 20.0, 5.0}, 0.0);
  io::PoseCsvWriter trk(dir.File("pose.csv"), names);
  trk.Write(0, 0.00, {1.0, 1.0, 5.0}, 12.5);
  trk.Write(1, 0.08, {1.798, 10.0, 5.0}, 13.5);
  trk.Write(2, 0.16, {1.2, 17.0, 5.0}, 11.0);
}

TEST_CASE("ellitrack compare prints the table and --json the same figures") {
  test_support::TempDir dir;
  WriteTables(dir);
  const Result text = Run(dir, "compare " + dir.File("pose.csv") + " " + dir.File("ref.csv"));
  INFO("stderr: " << text.err);
  REQUIRE(text.code == 0);
  CHECK(text.err.empty());
  CHECK_THAT(text.out, Contains("compared 3 frames (0..2)"));
  CHECK_THAT(text.out, Contains("pelvis vertical") && Contains("790 mm") && Contains("8.0 mm"));
  CHECK_THAT(text.out, Contains("root_twist") && Contains("3.00 deg"));
  CHECK_THAT(text.out, Contains("l_knee_flexion"));

  const Result json = Run(dir, "compare " + dir.File("pose.csv") + " " + dir.File("ref.csv") + " --json --varying");
  REQUIRE(json.code == 0);
  const nlohmann::json j = nlohmann::json::parse(json.out);
  CHECK(j["kind"] == "pose");
  CHECK(j["frames"].size() == 3);
  REQUIRE(j["variables"].size() == 2);  // --varying: l_knee_flexion is constant
  CHECK(j["variables"][0]["name"] == "root_z");
  CHECK(j["variables"][0]["unit"] == "mm");
  CHECK(j["variables"][0]["max_error"].get<double>() == Approx(8.0));
  CHECK(j["variables"][0]["range"].get<double>() == Approx(790.0));
  CHECK(j["variables"][1]["max_error"].get<double>() == Approx(3.0));
  CHECK(j["variables"][1]["rms_error"].get<double>() == Approx(std::sqrt(13.0 / 3.0)));

  const Result vars = Run(dir, "compare " + dir.File("pose.csv") + " " + dir.File("ref.csv") + " --json --vars root_twist");
  REQUIRE(vars.code == 0);
  CHECK(nlohmann::json::parse(vars.out)["variables"].size() == 1);
}

TEST_CASE("ellitrack compare compares joints.csv files") {
  test_support::TempDir dir;
  io::JointsCsvWriter ref(dir.File("ref_joints.csv"), {"l_hip", "r_hip"});
  ref.Write(0, 0.0, {glm::dvec3(0, 0.1, 1), glm::dvec3(0, -0.1, 1)});
  io::JointsCsvWriter trk(dir.File("joints.csv"), {"l_hip", "r_hip"});
  trk.Write(0, 0.0, {glm::dvec3(0.003, 0.104, 1), glm::dvec3(0, -0.1, 1)});
  const Result r = Run(dir, "compare " + dir.File("joints.csv") + " " + dir.File("ref_joints.csv") + " --json");
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["kind"] == "joints");
  CHECK(j["joints"][0]["max_mm"].get<double>() == Approx(5.0));
  const Result text = Run(dir, "compare " + dir.File("joints.csv") + " " + dir.File("ref_joints.csv"));
  CHECK_THAT(text.out, Contains("l_hip") && Contains("5.0 mm"));
}

TEST_CASE("ellitrack compare --orientations: per segment, free of the angle sequence") {
  test_support::TempDir dir;
  const std::vector<std::string> names = {"r_shoulder_flexion", "r_shoulder_abduction", "r_shoulder_rotation"};
  io::PoseCsvWriter ref(dir.File("ref.csv"), names);
  ref.Write(0, 0.0, {0.0, 130.0, 0.0}, 0.0);
  ref.Write(1, 0.1, {0.0, 120.0, 0.0}, 0.0);
  io::PoseCsvWriter trk(dir.File("pose.csv"), names);
  trk.Write(0, 0.0, {180.0, 50.0, 180.0}, 0.0);  // the same orientation
  trk.Write(1, 0.1, {0.0, 125.0, 0.0}, 0.0);     // 5 degrees off
  const Result r = Run(dir, "compare " + dir.File("pose.csv") + " " + dir.File("ref.csv") + " --orientations --varying --json");
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["kind"] == "orientations");
  REQUIRE(j["segments"].size() == 1);
  CHECK(j["segments"][0]["segment"] == "r_upper_arm");
  CHECK(j["segments"][0]["rotation_max_deg"].get<double>() == Approx(5.0));
  CHECK(j["segments"][0]["rotation_max_frame"].get<int>() == 1);
  CHECK(j["segments"][0]["direction_max_deg"].get<double>() == Approx(5.0));
  const Result text = Run(dir, "compare " + dir.File("pose.csv") + " " + dir.File("ref.csv") + " --orientations");
  CHECK_THAT(text.out, Contains("r_shoulder") && Contains("5.00 deg"));
  io::JointsCsvWriter(dir.File("joints.csv"), {"l_hip"}).Write(0, 0.0, {glm::dvec3(0.0)});
  RequireOneLineError(Run(dir, "compare " + dir.File("joints.csv") + " " + dir.File("ref.csv") + " --orientations"),
                      "joints.csv: line 1: --orientations compares pose tables");
  RequireOneLineError(Run(dir, "compare " + dir.File("pose.csv") + " " + dir.File("ref.csv") +
                                   " --orientations --model " + dir.File("nope.toml")),
                      "nope.toml");
  RequireOneLineError(Run(dir, "compare " + dir.File("pose.csv") + " " + dir.File("ref.csv") +
                                   " --orientations --vars r_wing"),
                      "adult.toml: --vars: no segment or joint 'r_wing'");
}

TEST_CASE("ellitrack compare fails with one line and exit code 1") {
  test_support::TempDir dir;
  WriteTables(dir);
  SECTION("missing tracked file") {
    RequireOneLineError(Run(dir, "compare " + dir.File("nope.csv") + " " + dir.File("ref.csv")), "nope.csv");
  }
  SECTION("missing reference file") {
    RequireOneLineError(Run(dir, "compare " + dir.File("pose.csv") + " " + dir.File("nope.csv")), "nope.csv");
  }
  SECTION("unknown variable") {
    RequireOneLineError(Run(dir, "compare " + dir.File("pose.csv") + " " + dir.File("ref.csv") + " --vars root_x"),
                        "ref.csv: line 1: no variable 'root_x'");
  }
  SECTION("malformed value") {
    std::ofstream(dir.File("bad.csv")) << "frame,time,root_z,score\n0,0,abc,0\n";
    RequireOneLineError(Run(dir, "compare " + dir.File("bad.csv") + " " + dir.File("ref.csv")), "bad.csv: line 2");
  }
  SECTION("NaN in a row") {
    std::ofstream(dir.File("nan.csv")) << "frame,time,root_z,score\n0,0,,0\n";
    RequireOneLineError(Run(dir, "compare " + dir.File("nan.csv") + " " + dir.File("ref.csv")),
                        "nan.csv: line 2 (frame 0) root_z: no finite value");
  }
  SECTION("no frame in common") {
    io::PoseCsvWriter(dir.File("late.csv"), {"root_z"}).Write(9, 0.7, {1.0}, 0.0);
    RequireOneLineError(Run(dir, "compare " + dir.File("late.csv") + " " + dir.File("ref.csv")),
                        "no frame in common");
  }
  SECTION("a frame twice") {
    std::ofstream(dir.File("twice.csv")) << "frame,time,root_z,score\n0,0,1,0\n0,0,1,0\n";
    RequireOneLineError(Run(dir, "compare " + dir.File("twice.csv") + " " + dir.File("ref.csv")),
                        "twice.csv: line 3 column 1 (frame): frame 0 does not follow frame 0");
  }
  SECTION("--varying with --vars, on joints, or with nothing varying") {
    const Result both = Run(dir, "compare " + dir.File("pose.csv") + " " + dir.File("ref.csv") + " --varying --vars root_z");
    CHECK(both.code != 0);
    CHECK_THAT(both.err, Contains("excludes"));
    io::JointsCsvWriter(dir.File("joints.csv"), {"l_hip"}).Write(0, 0.0, {glm::dvec3(0.0)});
    RequireOneLineError(Run(dir, "compare " + dir.File("joints.csv") + " " + dir.File("joints.csv") + " --varying"),
                        "--varying: applies to pose tables");
    io::PoseCsvWriter(dir.File("still.csv"), {"root_z"}).Write(0, 0.0, {1.0}, 0.0);
    RequireOneLineError(Run(dir, "compare " + dir.File("still.csv") + " " + dir.File("still.csv") + " --varying"),
                        "--varying: no variable changes");
  }
  SECTION("pose against joints") {
    io::JointsCsvWriter(dir.File("joints.csv"), {"l_hip"}).Write(0, 0.0, {glm::dvec3(0.0)});
    RequireOneLineError(Run(dir, "compare " + dir.File("pose.csv") + " " + dir.File("joints.csv")),
                        "is a joints table");
  }
}

}  // namespace
}  // namespace ellitrack
