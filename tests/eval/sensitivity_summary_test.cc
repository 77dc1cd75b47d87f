#include "eval/sensitivity_summary.h"

#include <limits>

#include <catch2/catch.hpp>

namespace ellitrack::eval {
namespace {

TEST_CASE("median sensitivity per DoF, least determined first, empty columns dropped") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  io::FrameTable t;
  t.names = {"root_x", "l_hip_rotation", "held", "neck_rotation"};
  t.rows = {{0, 0.0, {2000.0, 3.0, nan, 0.0}, 2},
            {1, 0.04, {2400.0, nan, nan, 0.0}, 3},
            {2, 0.08, {1800.0, 1.0, nan, 0.0}, 4},
            {3, 0.12, {2200.0, 8.0, nan, 0.0}, 5}};
  const std::vector<DofMedian> m = MedianSensitivity(t);
  REQUIRE(m.size() == 3);
  CHECK(m[0].name == "neck_rotation");
  CHECK(m[0].median == 0.0);
  CHECK(m[1].name == "l_hip_rotation");
  CHECK(m[1].median == 3.0);  // of 1, 3, 8 (frame 1 has no value)
  CHECK(m[2].name == "root_x");
  CHECK(m[2].median == 2100.0);  // even count: the mean of the middle two
  CHECK(MedianSensitivity(io::FrameTable{}).empty());
}

}  // namespace
}  // namespace ellitrack::eval
