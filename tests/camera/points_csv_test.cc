#include "camera/points_csv.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "core/error.h"
#include "temp_dir.h"

using namespace ellitrack;
using namespace ellitrack::camera;

namespace {
std::string Write(const testing::TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.File(name);
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST_CASE("Control and image point files round-trip, header optional") {
  testing::TempDir dir;
  const std::vector<ControlPoint> control = {{"a", {0.1, 0.2, 0.3}}, {"b", {-1.5, 2.25, 1e-3}}};
  WriteControlPoints(dir.File("c.csv"), control);
  const auto back = ReadControlPoints(dir.File("c.csv"));
  REQUIRE(back.size() == 2);
  CHECK(back[1].name == "b");
  CHECK(back[1].xyz.y == 2.25);
  const auto no_header = ReadImagePoints(Write(dir, "i.csv", "# digitised by hand\na, 10.5, 20\n\nb,30,40.25\n"));
  REQUIRE(no_header.size() == 2);
  CHECK(no_header[0].uv == cv::Point2d(10.5, 20.0));
}

TEST_CASE("Malformed point files give one-line errors naming file and line") {
  testing::TempDir dir;
  CHECK_THROWS_WITH(ReadImagePoints(Write(dir, "n.csv", "name,u,v\na,1,nan\n")),
                    Catch::Contains("n.csv: line 2 v") && Catch::Contains("not finite"));
  CHECK_THROWS_WITH(ReadImagePoints(Write(dir, "x.csv", "a,1,2\nb,3\n")), Catch::Contains("x.csv: line 2"));
  CHECK_THROWS_WITH(ReadImagePoints(Write(dir, "d.csv", "a,1,2\na,3,4\n")), Catch::Contains("appears twice"));
  CHECK_THROWS_WITH(ReadControlPoints(Write(dir, "t.csv", "a,1,2,zz\n")), Catch::Contains("not a number: 'zz'"));
  CHECK_THROWS_WITH(ReadControlPoints(Write(dir, "e.csv", "name,X,Y,Z\n")), Catch::Contains("no points"));
  CHECK_THROWS_WITH(ReadImagePoints(Write(dir, "s.csv", "name,v,u\na,1,2\n")),
                    Catch::Contains("s.csv: line 1 column 2: header 'v' where 'u' is expected (columns: name,u,v)"));
  CHECK(ReadControlPoints(Write(dir, "l.csv", "name,x,y,z\na,1,2,3\n")).size() == 1);  // any case
  CHECK(ReadImagePoints(Write(dir, "xy.csv", "# digitised\nname,x,y\na,1,2\n")).size() == 1);
  CHECK_THROWS_WITH(ReadImagePoints(Write(dir, "c.csv", "# digitised\nname,v,u\na,1,2\n")),
                    Catch::Contains("c.csv: line 2 column 2"));
  CHECK_THROWS_WITH(ReadImagePoints(Write(dir, "m.csv", "a,1.2x,3\n")), Catch::Contains("m.csv: line 1") &&
                                                                            !Catch::Contains("header"));
  CHECK_THROWS_AS(ReadControlPoints(dir.File("missing.csv")), InputError);
}

TEST_CASE("Match pairs by name and rejects unknown names") {
  const std::vector<ControlPoint> control = {{"a", {0, 0, 0}}, {"b", {1, 0, 0}}, {"c", {0, 1, 0}}};
  const auto m = Match(control, {{"c", {5, 6}}, {"a", {1, 2}}}, "cam1.csv");
  REQUIRE(m.names == std::vector<std::string>{"c", "a"});
  CHECK(m.world[0] == cv::Point3d(0, 1, 0));
  CHECK(m.pixels[1] == cv::Point2d(1, 2));
  CHECK_THROWS_WITH(Match(control, {{"A", {1, 2}}}, "cam1.csv"),
                    Catch::Contains("cam1.csv: A") && Catch::Contains("no control point"));
}
