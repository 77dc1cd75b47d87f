// io/opensim_files.h: the .trc and .mot texts line by line, the Y-up axes,
// missing joints left empty, and the frame rate found from the rows.
#include "io/opensim_files.h"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/error.h"

namespace ellitrack::io {
namespace {

using Catch::Matchers::Contains;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (std::size_t tab; (tab = line.find('\t', begin)) != std::string::npos; begin = tab + 1)
    out.push_back(line.substr(begin, tab - begin));
  out.push_back(line.substr(begin));
  return out;
}

JointsTable TwoJoints() {
  JointsTable t;
  t.joint_names = {"root", "l_knee"};
  t.rows.push_back({4, 4 / 60.0, {{0.1, 0.2, 0.9}, {0.15, 0.25, 0.5}}});
  t.rows.push_back({5, 5 / 60.0, {{0.11, 0.19, 0.91}, {std::nan(""), std::nan(""), std::nan("")}}});
  return t;
}

TEST_CASE("trc: OpenSim's header, one marker per joint, frames from 1, metres") {
  const std::vector<std::string> l = Lines(TrcText(TwoJoints(), 60.0, TrcAxes::kWorld, "joints.trc"));
  REQUIRE(l.size() == 8);
  CHECK(l[0] == "PathFileType\t4\t(X/Y/Z)\tjoints.trc");
  CHECK(l[1] == "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames");
  CHECK(Fields(l[2]) == std::vector<std::string>{"60.000000", "60.000000", "2", "2", "m", "60.000000", "5", "2"});
  CHECK(Fields(l[3]) == std::vector<std::string>{"Frame#", "Time", "root", "", "", "l_knee", "", ""});
  CHECK(Fields(l[4]) == std::vector<std::string>{"", "", "X1", "Y1", "Z1", "X2", "Y2", "Z2"});
  CHECK(l[5].empty());
  CHECK(Fields(l[6]) ==
        std::vector<std::string>{"5", "0.066667", "0.10000", "0.20000", "0.90000", "0.15000", "0.25000", "0.50000"});
  // A joint not computed: NaN (an empty field at a row's end is dropped by OpenSim's tokenizer).
  CHECK(l[7] == "6\t0.083333\t0.11000\t0.19000\t0.91000\tNaN\tNaN\tNaN");
}

TEST_CASE("trc: Y up is a rotation of the world axes (X = x, Y = z, Z = -y)") {
  const std::vector<std::string> l = Lines(TrcText(TwoJoints(), 50.0, TrcAxes::kYUp, "a.trc"));
  REQUIRE(l.size() == 8);
  CHECK(Fields(l[2])[0] == "50.000000");
  CHECK(Fields(l[6]) ==
        std::vector<std::string>{"5", "0.066667", "0.10000", "0.90000", "-0.20000", "0.15000", "0.50000", "-0.25000"});
  CHECK_THROWS_AS(TrcText(JointsTable{}, 50.0, TrcAxes::kWorld, "a.trc"), InvalidArgument);
  CHECK_THROWS_AS(TrcText(TwoJoints(), 0.0, TrcAxes::kWorld, "a.trc"), InvalidArgument);
  CHECK_THROWS_AS(TrcText(TwoJoints(), std::nan(""), TrcAxes::kWorld, "a.trc"), InvalidArgument);
}

TEST_CASE("mot: OpenSim storage v1, in degrees, time then the DoF as pose.csv writes them") {
  PoseTable p;
  p.dof_names = {"root_x", "root_y", "root_z", "root_somersault"};
  p.rows.push_back({0, 0.0, {0.123456, -0.5, 1.0, 359.9996}, 12.0});
  p.rows.push_back({1, 0.02, {0.2, -0.5, 1.1, std::nan("")}, 11.0});
  const std::vector<std::string> l = Lines(MotText(p, "pose"));
  REQUIRE(l.size() == 9);
  CHECK(l[0] == "pose");
  CHECK(l[1] == "version=1");
  CHECK(l[2] == "nRows=2");
  CHECK(l[3] == "nColumns=5");
  CHECK(l[4] == "inDegrees=yes");
  CHECK(l[5] == "endheader");
  CHECK(Fields(l[6]) == std::vector<std::string>{"time", "root_x", "root_y", "root_z", "root_somersault"});
  CHECK(Fields(l[7]) == std::vector<std::string>{"0.000000", "0.12346", "-0.50000", "1.00000", "360.000"});
  CHECK(Fields(l[8]) == std::vector<std::string>{"0.020000", "0.20000", "-0.50000", "1.10000", "NaN"});
  CHECK_THROWS_AS(MotText(PoseTable{}, "pose"), InvalidArgument);
}

TEST_CASE("row rate: from the frame numbers and times, refused when the times are not one rate") {
  CHECK(RowRate("j.csv", {0, 1, 2}, {0.0, 0.02, 0.04}) == Approx(50.0));
  CHECK(RowRate("j.csv", {3, 5, 9}, {0.1, 0.1 + 2 / 60.0, 0.1 + 6 / 60.0}) == Approx(60.0));  // gaps
  CHECK_THROWS_WITH(RowRate("j.csv", {0}, {0.0}), Contains("j.csv: line 2: time") && Contains("--rate"));
  CHECK_THROWS_WITH(RowRate("j.csv", {0, 1}, {0.0, 0.0}), Contains("j.csv: line 3: time") && Contains("not after"));
  CHECK_THROWS_WITH(RowRate("j.csv", {0, 1, 2}, {0.0, 0.02, 0.01}), Contains("j.csv: line 4: time"));
  CHECK_THROWS_WITH(RequireIncreasingTimes("j.csv", {0.0, std::nan("")}), Contains("j.csv: line 3: time") &&
                                                                              Contains("not a finite number"));
  CHECK_NOTHROW(RequireIncreasingTimes("j.csv", {0.0, 0.5, 0.51}));
  CHECK_THROWS_WITH(RowRate("j.csv", {0, 1, 2}, {0.0, 0.03, 0.04}),
                    Contains("j.csv: line 3: time") && Contains("one frame rate"));
}

}  // namespace
}  // namespace ellitrack::io
