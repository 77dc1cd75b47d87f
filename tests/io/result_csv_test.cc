#include "io/result_csv.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.h"
#include "io_test_util.h"

using namespace ellitrack;
using namespace ellitrack::io;

namespace {
const std::vector<std::string> kDof = {"root_x", "root_y", "root_z", "root_somersault", "root_tilt", "root_twist",
                                       "hip_flexion"};
std::vector<double> Pose(int k) { return {1.0 + 0.0123456 * k, -0.5, 0.987654321, 12.34567, -0.0004, 180.0, k * 1.5}; }
}  // namespace

TEST_CASE("pose.csv header, formats and round trip") {
  testing::TempDir dir;
  const std::string p = dir.File("pose.csv");
  {
    PoseCsvWriter w(p, kDof);
    for (int k = 0; k < 3; ++k) w.Write(k, k / 50.0, Pose(k), 1000.0 + k);
    CHECK(w.Rounded(Pose(1)) == std::vector<double>{1.01235, -0.5, 0.98765, 12.346, -0.0, 180.0, 1.5});
  }
  const std::string text = testing::ReadText(p);
  CHECK(text.rfind("frame,time,root_x,root_y,root_z,root_somersault,root_tilt,root_twist,hip_flexion,score\n"
                   "0,0.000000,1.00000,-0.50000,0.98765,12.346,0.000,180.000,0.000,1000\n",
                   0) == 0);
  const PoseTable table = ReadPoseCsv(p);
  CHECK(table.dof_names == kDof);
  REQUIRE(table.rows.size() == 3);
  CHECK(table.rows[2].frame == 2);
  CHECK(table.rows[2].time == 0.04);
  CHECK(table.rows[2].dof[0] == 1.02469);
  CHECK(table.rows[2].dof[6] == 3.0);
  CHECK(table.rows[2].score == 1002.0);
}

TEST_CASE("pose.csv without a score column is refused") {
  testing::TempDir dir;
  testing::WriteText(dir.File("p.csv"), "frame,time,root_x\n0,0,1\n");
  CHECK_THROWS_WITH(ReadPoseCsv(dir.File("p.csv")), dir.File("p.csv") + ": line 1: last column must be 'score'");
}

TEST_CASE("pose.csv with an empty or nan DoF cell is refused, naming the line, frame and DoF (a nan score is kept)") {
  testing::TempDir dir;
  testing::WriteText(dir.File("p.csv"), "frame,time,root_x,root_y,score\n0,0,1,2,5\n1,0.1,1,,6\n");
  CHECK_THROWS_WITH(ReadPoseCsv(dir.File("p.csv")),
                    Catch::Contains(dir.File("p.csv") + ": line 3 (frame 1) root_y: no finite value"));
  testing::WriteText(dir.File("q.csv"), "frame,time,root_x,root_y,score\n0,0,nan,2,5\n");
  CHECK_THROWS_WITH(ReadPoseCsv(dir.File("q.csv")), Catch::Contains("line 2 (frame 0) root_x"));
  testing::WriteText(dir.File("s.csv"), "frame,time,root_x,root_y,score\n0,0,1,2,\n");
  const PoseTable t = ReadPoseCsv(dir.File("s.csv"));
  REQUIRE(t.rows.size() == 1);
  CHECK(std::isnan(t.rows[0].score));
}

TEST_CASE("a pose CSV's DoF columns are checked against the model's, naming the first that differs") {
  const std::vector<std::string> model = {"root_x", "root_y", "hip_flexion"};
  CHECK_NOTHROW(RequireDofColumns("p.csv", model, model));
  CHECK_THROWS_WITH(RequireDofColumns("p.csv", {"root_x", "hip_flexion"}, model),
                    "p.csv: line 1: column 4: 'hip_flexion' where the model has 'root_y'");
  CHECK_THROWS_WITH(RequireDofColumns("p.csv", {"root_x", "root_y"}, model),
                    "p.csv: line 1: column 5: missing DoF 'hip_flexion' (the model has 3 DoF)");
  CHECK_THROWS_WITH(RequireDofColumns("p.csv", {"root_x", "root_y", "hip_flexion", "knee"}, model),
                    "p.csv: line 1: column 6: 'knee': the model has only 3 DoF");
}

TEST_CASE("a duplicated column is refused, naming both") {
  testing::TempDir dir;
  testing::WriteText(dir.File("d.csv"), "frame,time,root_x,root_x,score\n0,0,1,2,5\n");
  CHECK_THROWS_WITH(ReadPoseCsv(dir.File("d.csv")),
                    dir.File("d.csv") + ": line 1: column 4: duplicate column 'root_x' (also column 3)");
}

TEST_CASE("pose.csv resume after a crash mid-row") {
  testing::TempDir dir;
  const std::string p = dir.File("pose.csv");
  {
    PoseCsvWriter w(p, kDof);
    for (int k = 0; k < 4; ++k) w.Write(k, k / 50.0, Pose(k), 1.0);
  }
  const std::string text = testing::ReadText(p);
  testing::WriteText(p, text.substr(0, text.size() - 7));
  const PoseResume r = InspectPoseCsvResume(p, kDof);
  CHECK(r.dropped_partial_line);
  CHECK(r.last_frame == 2);
  CHECK(r.table.rows.back().dof[0] == 1.02469);
  CHECK(testing::ReadText(p) == text.substr(0, text.size() - 7));  // inspected, not cut
  CutForResume(p, r.cut_to);
  {
    PoseCsvWriter w(p, kDof, FrameCsvWriter::Mode::kAppend);
    w.Write(3, 3 / 50.0, Pose(3), 1.0);
  }
  CHECK(testing::ReadText(p) == text);
  // Another body model (other DoF names) cannot resume this file.
  CHECK_THROWS_WITH(InspectPoseCsvResume(p, {"a", "b"}), Catch::Contains("header does not match"));
}

TEST_CASE("joints.csv round trip, NaN and resume") {
  testing::TempDir dir;
  const std::string p = dir.File("joints.csv");
  const std::vector<std::string> names = {"hip_l", "knee_l"};
  {
    JointsCsvWriter w(p, names);
    w.Write(10, 0.2, {{0.1, 0.2, 0.3}, {1.234567, -2.0, 3.0}});
    w.Write(11, 0.22, {{0.1, 0.2, 0.3}, {std::nan(""), 0.0, 0.0}});
    CHECK_THROWS_AS(w.Write(12, 0.24, {{0.1, 0.2, 0.3}}), InvalidArgument);
  }
  CHECK(testing::ReadText(p).rfind("frame,time,hip_l_x,hip_l_y,hip_l_z,knee_l_x,knee_l_y,knee_l_z\n", 0) == 0);
  const JointsTable table = ReadJointsCsv(p);
  CHECK(table.joint_names == names);
  REQUIRE(table.rows.size() == 2);
  CHECK(table.rows[0].frame == 10);
  CHECK(table.rows[0].centres[1].x == 1.23457);
  CHECK(std::isnan(table.rows[1].centres[1].x));
  const JointsResume r = InspectJointsCsvResume(p, names, 10);
  CHECK(r.last_frame == 10);
  CHECK(ReadJointsCsv(p).rows.size() == 2);  // inspected, not cut
  CutForResume(p, r.cut_to);
  CHECK(ReadJointsCsv(p).rows.size() == 1);
  testing::WriteText(p, "frame,time,a_x,a_y,b_z\n");
  CHECK_THROWS_WITH(ReadJointsCsv(p), p + ": line 1 column 5: 'b_z' is not '<joint>_z'");
}
