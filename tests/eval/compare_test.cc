// eval::ComparePoses / CompareJoints: figures computed by hand on tiny tables
// (mm conversion, the 359 vs 1 deg wrap), frame matching, the errors, the
// text table and JSON.
#include "eval/compare.h"

#include <cmath>
#include <fstream>
#include <limits>

#include <catch2/catch.hpp>

#include "body/model_io.h"
#include "common/temp_dir.h"
#include "core/error.h"

namespace ellitrack::eval {
namespace {

using Catch::Matchers::Contains;

io::PoseTable Table(std::vector<std::string> names, std::vector<std::pair<int, std::vector<double>>> rows) {
  io::PoseTable t{std::move(names), {}};
  for (auto& [frame, dof] : rows) t.rows.push_back({frame, frame * 0.02, std::move(dof), 0.0});
  return t;
}

const VariableError& Var(const PoseComparison& c, const std::string& name) {
  for (const auto& v : c.variables)
    if (v.name == name) return v;
  FAIL("no variable " << name);
  throw;
}

TEST_CASE("VariableDifference wraps angle differences into -180..180 and leaves positions alone") {
  CHECK(VariableDifference("root_twist", 1.0, 359.0) == Approx(2.0));
  CHECK(VariableDifference("root_twist", 359.0, 1.0) == Approx(-2.0));
  CHECK(VariableDifference("l_hip_flexion", 10.0, -350.0) == Approx(0.0).margin(1e-12));
  CHECK(VariableDifference("root_somersault", 0.0, 180.0) == Approx(-180.0));
  CHECK(VariableDifference("root_somersault", 180.0, 0.0) == Approx(-180.0));
  CHECK(VariableDifference("root_x", 359.0, 1.0) == Approx(358.0));
  CHECK(IsPositionVariable("root_z"));
  CHECK_FALSE(IsPositionVariable("root_twist"));
  CHECK(PaperLabel("root_z") == "pelvis vertical");
  CHECK(PaperLabel("l_hip_flexion") == "L-thigh elevation");
  CHECK(PaperLabel("neck_rotation").empty());
}

TEST_CASE("ComparePoses: range, max, RMS and mean error by hand") {
  // root_z (m): reference 1.0, 1.5, 1.2; tracked +3 mm, -4 mm, 0 mm.
  // root_twist (deg): reference 359, 10, 20; tracked 1 (+2 wrapped), 10, 17 (-3).
  const io::PoseTable ref = Table({"root_z", "root_twist"}, {{0, {1.0, 359.0}}, {1, {1.5, 10.0}}, {2, {1.2, 20.0}}});
  const io::PoseTable trk = Table({"root_z", "root_twist"}, {{0, {1.003, 1.0}}, {1, {1.496, 10.0}}, {2, {1.2, 17.0}}});
  const PoseComparison c = ComparePoses(trk, ref, {}, "t.csv", "r.csv");
  CHECK(c.frames == std::vector<int>{0, 1, 2});
  CHECK(c.tracked_only == 0);
  CHECK(c.reference_only == 0);
  REQUIRE(c.variables.size() == 2);
  const VariableError& z = Var(c, "root_z");
  CHECK(z.unit == Unit::kMillimetre);
  CHECK(z.range == Approx(500.0));
  CHECK(z.max_error == Approx(4.0));
  CHECK(z.max_error_frame == 1);
  CHECK(z.rms_error == Approx(std::sqrt((9.0 + 16.0) / 3.0)));
  CHECK(z.mean_error == Approx(-1.0 / 3.0));
  const VariableError& tw = Var(c, "root_twist");
  CHECK(tw.unit == Unit::kDegree);
  CHECK(tw.range == Approx(349.0));  // plain max - min of the reference
  CHECK(tw.max_error == Approx(3.0));
  CHECK(tw.max_error_frame == 2);
  CHECK(tw.rms_error == Approx(std::sqrt((4.0 + 9.0) / 3.0)));
  CHECK(tw.mean_error == Approx(-1.0 / 3.0));
}

TEST_CASE("ComparePoses: the 359 vs 1 degree case is a 2 degree error") {
  const PoseComparison c =
      ComparePoses(Table({"root_somersault"}, {{5, {1.0}}}), Table({"root_somersault"}, {{5, {359.0}}}));
  REQUIRE(c.variables.size() == 1);
  CHECK(c.variables[0].max_error == Approx(2.0));
  CHECK(c.variables[0].rms_error == Approx(2.0));
  CHECK(c.variables[0].mean_error == Approx(2.0));
  CHECK(c.variables[0].range == 0.0);
}

TEST_CASE("ComparePoses matches rows by frame number and selects variables") {
  const io::PoseTable ref =
      Table({"root_x", "root_y", "l_knee_flexion"}, {{0, {0.0, 0.0, 10.0}}, {1, {0.1, 0.0, 20.0}}, {2, {0.2, 0.0, 30.0}}});
  // Tracked: frames 1, 2, 3 (3 not in the reference), columns in another order, one extra.
  const io::PoseTable trk = Table({"l_knee_flexion", "root_x", "score2"},
                                  {{1, {21.0, 0.1, 0.0}}, {2, {30.0, 0.25, 0.0}}, {3, {0.0, 0.0, 0.0}}});
  SECTION("common columns in the reference's order") {
    const PoseComparison c = ComparePoses(trk, ref);
    CHECK(c.frames == std::vector<int>{1, 2});
    CHECK(c.tracked_only == 1);
    CHECK(c.reference_only == 1);
    REQUIRE(c.variables.size() == 2);
    CHECK(c.variables[0].name == "root_x");
    CHECK(c.variables[0].max_error == Approx(50.0));
    CHECK(c.variables[0].range == Approx(100.0));  // over the frames compared (1, 2)
    CHECK(c.variables[1].name == "l_knee_flexion");
    CHECK(c.variables[1].max_error == Approx(1.0));
    CHECK(c.variables[1].max_error_frame == 1);
    // The columns one file lacks are named, in the table and the JSON.
    CHECK(c.tracked_only_columns == std::vector<std::string>{"score2"});
    CHECK(c.reference_only_columns == std::vector<std::string>{"root_y"});
    CHECK_THAT(FormatTable(c), Contains("not compared (only in tracked): score2\n") &&
                                   Contains("not compared (only in reference): root_y\n"));
    CHECK(ToJson(c)["reference_only_columns"] == nlohmann::json::array({"root_y"}));
  }
  SECTION("--vars picks and orders") {
    const PoseComparison c = ComparePoses(trk, ref, {"l_knee_flexion"});
    REQUIRE(c.variables.size() == 1);
    CHECK(c.variables[0].name == "l_knee_flexion");
    CHECK(c.tracked_only_columns.empty());  // the rest left out by request
    CHECK(c.reference_only_columns.empty());
  }
  SECTION("unknown variable names the file that lacks it") {
    CHECK_THROWS_AS(ComparePoses(trk, ref, {"neck_flexion"}, "t.csv", "r.csv"), InputError);
    CHECK_THROWS_WITH(ComparePoses(trk, ref, {"neck_flexion"}, "t.csv", "r.csv"),
                      "r.csv: line 1: no variable 'neck_flexion'");
    CHECK_THROWS_WITH(ComparePoses(trk, ref, {"root_y"}, "t.csv", "r.csv"), "t.csv: line 1: no variable 'root_y'");
  }
  SECTION("VaryingVariables") { CHECK(VaryingVariables(ref) == std::vector<std::string>{"root_x", "l_knee_flexion"}); }
}

TEST_CASE("ComparePoses errors: no common frame, no common column, NaN") {
  const io::PoseTable ref = Table({"root_x"}, {{0, {0.0}}, {1, {0.1}}});
  CHECK_THROWS_WITH(ComparePoses(Table({"root_x"}, {{7, {0.0}}}), ref, {}, "t.csv", "r.csv"),
                    Contains("t.csv") && Contains("no frame in common with 'r.csv'") &&
                        Contains("(1 rows, frames 7..7, and 2 rows, frames 0..1; rows are matched by their frame number)"));
  CHECK_THROWS_WITH(ComparePoses(Table({"root_y"}, {{0, {0.0}}}), ref, {}, "t.csv", "r.csv"),
                    Contains("t.csv") && Contains("no variable in common with 'r.csv'"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(ComparePoses(Table({"root_x"}, {{0, {0.0}}, {1, {nan}}}), ref, {}, "t.csv", "r.csv"),
                    "t.csv: frame 1 column root_x: no value (NaN)");
  CHECK_THROWS_WITH(ComparePoses(ref, Table({"root_x"}, {{0, {nan}}}), {}, "t.csv", "r.csv"),
                    "r.csv: frame 0 column root_x: no value (NaN)");
  // Tables built in memory may repeat a frame (files cannot): refused.
  CHECK_THROWS_WITH(ComparePoses(ref, Table({"root_x"}, {{0, {0.0}}, {0, {0.1}}}), {}, "t.csv", "r.csv"),
                    "r.csv: frame: frame 0 appears twice");
  CHECK_THROWS_WITH(ComparePoses(Table({"root_x"}, {{1, {0.0}}, {1, {0.1}}}), ref, {}, "t.csv", "r.csv"),
                    "t.csv: frame: frame 1 appears twice");
}

TEST_CASE("CompareJoints: per-joint RMS and max 3-D distance in mm") {
  io::JointsTable ref{{"l_hip", "r_hip"}, {}};
  ref.rows.push_back({0, 0.0, {{0, 0, 1}, {0, -0.2, 1}}});
  ref.rows.push_back({1, 0.02, {{0, 0, 1}, {0, -0.2, 1}}});
  io::JointsTable trk = ref;
  trk.rows[0].centres[0] += glm::dvec3(0.003, 0.004, 0.0);  // 5 mm
  trk.rows[1].centres[1] += glm::dvec3(0.0, 0.0, -0.012);   // 12 mm
  const JointsComparison c = CompareJoints(trk, ref);
  CHECK(c.frames == std::vector<int>{0, 1});
  REQUIRE(c.joints.size() == 2);
  CHECK(c.joints[0].name == "l_hip");
  CHECK(c.joints[0].max_mm == Approx(5.0));
  CHECK(c.joints[0].max_frame == 0);
  CHECK(c.joints[0].rms_mm == Approx(std::sqrt(25.0 / 2.0)));
  CHECK(c.joints[0].mean_mm == Approx(2.5));
  CHECK(c.joints[1].max_mm == Approx(12.0));
  CHECK(c.joints[1].max_frame == 1);
  CHECK(c.rms_mm == Approx(std::sqrt((25.0 + 144.0) / 4.0)));
  CHECK(c.max_mm == Approx(12.0));
  CHECK_THROWS_WITH(CompareJoints(trk, ref, {"neck"}, "t.csv", "r.csv"), "r.csv: line 1: no joint 'neck'");
  trk.rows[1].centres[0].y = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(CompareJoints(trk, ref, {}, "t.csv", "r.csv"), "t.csv: frame 1 column l_hip_y: no value (NaN)");
}

TEST_CASE("FormatTable and ToJson carry the same figures with units") {
  const io::PoseTable ref = Table({"root_z", "root_twist"}, {{0, {1.0, 0.0}}, {1, {1.79, 175.0}}});
  const io::PoseTable trk = Table({"root_z", "root_twist"}, {{0, {1.008, 1.0}}, {1, {1.79, 175.0}}});
  const PoseComparison c = ComparePoses(trk, ref, {}, "t.csv", "r.csv");
  const std::string text = FormatTable(c);
  CHECK_THAT(text, Contains("compared 2 frames (0..1) of t.csv with r.csv"));
  CHECK_THAT(text, Contains("variable") && Contains("range") && Contains("max error") && Contains("RMS error"));
  CHECK_THAT(text, Contains("pelvis vertical") && Contains("790 mm") && Contains("8.0 mm"));
  CHECK_THAT(text, Contains("pelvis twist") && Contains("175.0 deg") && Contains("1.00 deg"));
  const nlohmann::json j = ToJson(c);
  CHECK(j["format"] == "ellitrack-compare");
  CHECK(j["kind"] == "pose");
  CHECK(j["frames"] == nlohmann::json::array({0, 1}));
  CHECK(j["variables"][0]["name"] == "root_z");
  CHECK(j["variables"][0]["unit"] == "mm");
  CHECK(j["variables"][0]["range"].get<double>() == Approx(790.0));
  CHECK(j["variables"][0]["max_error"].get<double>() == Approx(8.0));
  CHECK(j["variables"][1]["unit"] == "deg");
}

TEST_CASE("The file front ends detect the table kind and refuse a mix") {
  test_support::TempDir dir;
  io::PoseCsvWriter(dir.File("pose.csv"), {"root_x"}).Write(0, 0.0, {0.5}, 0.0);
  io::JointsCsvWriter(dir.File("joints.csv"), {"l_hip"}).Write(0, 0.0, {glm::dvec3(0.0)});
  CHECK(DetectTableKind(dir.File("pose.csv")) == TableKind::kPose);
  CHECK(DetectTableKind(dir.File("joints.csv")) == TableKind::kJoints);
  CHECK(ComparePoseFiles(dir.File("pose.csv"), dir.File("pose.csv")).variables.at(0).max_error == 0.0);
  CHECK_THROWS_WITH(ComparePoseFiles(dir.File("pose.csv"), dir.File("pose.csv"), {"root_x", "root_x"}),
                    Contains("--vars: variable 'root_x' requested twice"));
  CHECK(CompareJointsFiles(dir.File("joints.csv"), dir.File("joints.csv")).joints.at(0).max_mm == 0.0);
  CHECK_THROWS_WITH(ComparePoseFiles(dir.File("pose.csv"), dir.File("joints.csv")),
                    Contains("pose.csv: line 1: a pose table, but '") && Contains("is a joints table"));
  CHECK_THROWS_WITH(ComparePoseFiles(dir.File("nope.csv"), dir.File("pose.csv")),
                    Contains("nope.csv") && Contains("cannot open file"));
  std::ofstream(dir.File("bad.csv")) << "frame,time,a,b\n0,0,1,2\n";
  CHECK_THROWS_WITH(DetectTableKind(dir.File("bad.csv")),
                    Contains("bad.csv: line 1: neither a pose table (its last column is 'b', not 'score')"));
}

const body::BodyModel& Adult() {
  static const body::BodyModel model =
      body::LoadModel(std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml");
  return model;
}

const OrientationError& Seg(const OrientationComparison& c, const std::string& name) {
  for (const auto& e : c.segments)
    if (e.segment == name) return e;
  FAIL("no segment " << name);
  throw;
}

TEST_CASE("CompareOrientations: the other representation of an arm's direction is no direction error") {
  const std::vector<std::string> names = {"root_somersault", "root_tilt", "root_twist", "r_shoulder_flexion",
                                          "r_shoulder_abduction", "r_shoulder_rotation"};
  // Frame 0: the exact other representation of (0, 130, 0): (180, 50, 180).
  // Frame 1: the same direction with the rotation 90 off (the tracker's case,
  // its limits +-90); the root's somersault 10 degrees off.
  const io::PoseTable ref = Table(names, {{0, {30, 0, 0, 0, 130, 0}}, {1, {30, 0, 0, 0, 130, 0}}});
  const io::PoseTable trk = Table(names, {{0, {30, 0, 0, 180, 50, 180}}, {1, {40, 0, 0, 180, 50, 90}}});
  const PoseComparison angles = ComparePoses(trk, ref);
  CHECK(Var(angles, "r_shoulder_abduction").max_error == Approx(80.0));
  const OrientationComparison c = CompareOrientations(Adult(), trk, ref, {}, "t.csv", "r.csv");
  REQUIRE(c.segments.size() == 2);  // the segments whose three angles both tables have
  const OrientationError& arm = Seg(c, "r_upper_arm");
  CHECK(arm.joint == "r_shoulder");
  CHECK(arm.has_direction);
  CHECK(arm.direction_max_deg == Approx(0.0).margin(1e-6));
  CHECK(arm.rotation_max_deg == Approx(90.0));  // frame 1: about the arm's own axis only
  CHECK(arm.rotation_max_frame == 1);
  CHECK(arm.rotation_rms_deg == Approx(std::sqrt(90.0 * 90.0 / 2)).epsilon(1e-6));
  const OrientationError& pelvis = Seg(c, "pelvis");
  CHECK(pelvis.joint == "root");
  CHECK(pelvis.rotation_max_deg == Approx(10.0));
  CHECK(pelvis.direction_max_deg == Approx(10.0));  // the somersault tips the pelvis's long axis
  CHECK(pelvis.direction_max_frame == 1);

  // Selection by segment or joint name, in model order; --varying's segments.
  const OrientationComparison one = CompareOrientations(Adult(), trk, ref, {"r_shoulder", "root"});
  REQUIRE(one.segments.size() == 2);
  CHECK(one.segments[0].segment == "pelvis");
  CHECK(VaryingSegments(Adult(), ref).empty());
  const io::PoseTable moving = Table(names, {{0, {30, 0, 0, 0, 130, 0}}, {1, {30, 0, 0, 0, 120, 0}}});
  CHECK(VaryingSegments(Adult(), moving) == std::vector<std::string>{"r_upper_arm"});

  // Text and JSON carry the figures.
  CHECK_THAT(FormatTable(c), Contains("r_upper_arm") && Contains("90.00 deg"));
  const nlohmann::json j = ToJson(c);
  CHECK(j["kind"] == "orientations");
  CHECK(j["segments"][1]["rotation_max_deg"].get<double>() == Approx(90.0));
  CHECK(j["segments"][1]["direction_max_deg"].get<double>() == Approx(0.0).margin(1e-6));
}

TEST_CASE("CompareOrientations errors: unknown segment, missing angle, NaN, nothing in common") {
  const std::vector<std::string> names = {"r_shoulder_flexion", "r_shoulder_abduction", "r_shoulder_rotation"};
  const io::PoseTable ref = Table(names, {{0, {0, 10, 0}}});
  CHECK_THROWS_WITH(CompareOrientations(Adult(), ref, ref, {"r_wing"}, "t.csv", "r.csv", "adult.toml"),
                    Contains("adult.toml: --vars: no segment or joint 'r_wing'"));
  const io::PoseTable two = Table({"r_shoulder_flexion", "r_shoulder_abduction"}, {{0, {0, 10}}});
  CHECK_THROWS_WITH(CompareOrientations(Adult(), two, ref, {"r_upper_arm"}, "t.csv", "r.csv"),
                    Contains("t.csv: line 1: no variable 'r_shoulder_rotation'"));
  CHECK_THROWS_WITH(CompareOrientations(Adult(), two, ref, {}, "t.csv", "r.csv"),
                    Contains("t.csv: line 1: no segment's three angles in common"));
  const io::PoseTable nan = Table(names, {{0, {0, std::numeric_limits<double>::quiet_NaN(), 0}}});
  CHECK_THROWS_WITH(CompareOrientations(Adult(), nan, ref, {}, "t.csv", "r.csv"),
                    Contains("t.csv: frame 0 column r_shoulder_abduction: no value (NaN)"));
  CHECK_THROWS_WITH(CompareOrientations(Adult(), ref, ref, {"r_shoulder", "r_upper_arm"}),
                    Contains("--vars: segment 'r_upper_arm' requested twice"));
}

}  // namespace
}  // namespace ellitrack::eval
