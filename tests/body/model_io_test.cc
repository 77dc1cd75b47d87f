#include "body/model_io.h"

#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "body/standard_model.h"
#include "core/error.h"
#include "test_util.h"

using namespace ellitrack::body;
using ellitrack::InputError;

namespace {

std::string TemplateText() {
  std::ifstream in(test::TemplatePath());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Replaces the first occurrence of `from` (which must exist) after `after`.
std::string Edit(std::string text, const std::string& from, const std::string& to, const std::string& after = "") {
  const auto start = after.empty() ? 0 : text.find(after);
  REQUIRE(start != std::string::npos);
  const auto pos = text.find(from, start);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseModel(text, "m.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("The shipped template loads: 18 segments, 33 solids, 57 DoF", "[body][model_io]") {
  const BodyModel m = LoadModel(test::TemplatePath());
  CHECK(m.SegmentCount() == 18);
  CHECK(m.SolidCount() == 33);
  CHECK(m.DofCount() == 57);
  CHECK(m.name == "adult");
  RequireStandardTopology(m, "adult.toml");
}

TEST_CASE("Root limits: the template allows ten turns and 10 km, a file without [root.limits] the defaults",
          "[body][model_io]") {
  const BodyModel m = LoadModel(test::TemplatePath());
  for (int a = 0; a < kRootDofCount; ++a) {
    CHECK(m.root_limits[a].min == kDefaultRootLimits[a].min);
    CHECK(m.root_limits[a].max == kDefaultRootLimits[a].max);
  }
  CHECK(m.root_limits[3].Contains(720.0));   // a double somersault, unwrapped
  CHECK(m.root_limits[5].Contains(-1080.0)); // three twists the other way
  CHECK(m.root_limits[0].Contains(2000.0));  // a calibration origin 2 km away
  const std::string text = TemplateText();
  const std::size_t from = text.find("[root.limits]"), to = text.find("[[segment]]");
  REQUIRE(from < to);
  const BodyModel bare = ParseModel(text.substr(0, from) + text.substr(to), "bare.toml");
  for (int a = 0; a < kRootDofCount; ++a) CHECK(bare.root_limits[a].max == kDefaultRootLimits[a].max);
  const BodyModel narrow = ParseModel(Edit(text, "somersault = [-3600, 3600]", "somersault = [-10, 10]"), "n.toml");
  CHECK(narrow.root_limits[3].max == 10.0);
}

TEST_CASE("Format and parse round-trip a model", "[body][model_io]") {
  const BodyModel m = LoadModel(test::TemplatePath());
  const BodyModel back = ParseModel(FormatModel(m), "again.toml");
  REQUIRE(back.SegmentCount() == m.SegmentCount());
  for (int s = 0; s < m.SegmentCount(); ++s) {
    const Segment& a = m.segments[s];
    const Segment& b = back.segments[s];
    CHECK(a.name == b.name);
    CHECK(a.parent == b.parent);
    CHECK(a.joint.name == b.joint.name);
    CHECK(a.joint.order == b.joint.order);
    CHECK(a.tip.has_value() == b.tip.has_value());
    for (int i = 0; i < 3; ++i) {
      CHECK(a.joint.axis[i].index == b.joint.axis[i].index);
      CHECK(a.joint.axis[i].sign == b.joint.axis[i].sign);
      CHECK(a.joint.limits[i].min == b.joint.limits[i].min);
      CHECK(a.joint.offset[i] == Approx(b.joint.offset[i]).margin(1e-6));
    }
    for (std::size_t k = 0; k < a.solids.size(); ++k) {
      for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) {
          CHECK(a.solids[k].segment_from_solid[c][r] == Approx(b.solids[k].segment_from_solid[c][r]).margin(1e-6));
        }
      }
      CHECK(a.solids[k].density == Approx(b.solids[k].density));
    }
  }
}

TEST_CASE("Orientation angles: Rz(c) Ry(b) Rx(a)", "[body][model_io]") {
  const glm::dvec3 angles(10.0, -35.0, 120.0);
  const glm::dvec3 back = OrientationAngles(OrientationMatrix(angles));
  for (int i = 0; i < 3; ++i) CHECK(back[i] == Approx(angles[i]));
  // 90 deg about z takes the solid's x axis to the segment's y axis.
  CHECK(OrientationMatrix({0, 0, 90})[0].y == Approx(1.0));
}

TEST_CASE("Malformed model files give errors naming file and field", "[body][model_io]") {
  const std::string good = TemplateText();
  REQUIRE(ErrorOf(good).empty());
  SECTION("missing keys are listed by name") {
    CHECK_THAT(ErrorOf(Edit(good, "offset = ", "offset_ = ", "name = \"l_knee\"")),
               Catch::Contains("segment.l_shank.joint.offset_") && Catch::Contains("unknown key"));
    std::string only_missing = Edit(good, "offset = [", "# offset = [", "name = \"l_knee\"");
    only_missing = Edit(only_missing, "density = ", "# density = ", "name = \"l_foot\"");
    only_missing = Edit(only_missing, "semi_axes = ", "# semi_axes = ", "name = \"thorax\"");
    const std::string m = ErrorOf(only_missing);
    CHECK_THAT(m, Catch::Contains("missing keys") && Catch::Contains("segment.l_shank.joint.offset") &&
                      Catch::Contains("segment.l_foot.solid[0].density") &&
                      Catch::Contains("segment.thorax.solid[0].semi_axes"));
  }
  SECTION("negative lengths") {
    const std::string t = Edit(good, "semi_axes = [", "semi_axes = [-", "name = \"r_hand\"");
    CHECK_THAT(ErrorOf(t), Catch::Contains("segment.r_hand.solid.palm.semi_axes") && Catch::Contains("positive"));
  }
  SECTION("nan and inf anywhere") {
    CHECK_THAT(ErrorOf(Edit(good, "offset = [0,", "offset = [nan,", "name = \"l_knee\"")),
               Catch::Contains("segment.l_shank.joint.offset") && Catch::Contains("not finite"));
    CHECK_THAT(ErrorOf(Edit(good, "centre = [0,", "centre = [inf,", "name = \"thorax\"")),
               Catch::Contains("segment.thorax.solid") && Catch::Contains("centre") && Catch::Contains("not finite"));
  }
  SECTION("sizes and angles no human body has (a unit mistake)") {
    CHECK_THAT(ErrorOf(Edit(good, "semi_axes = [", "semi_axes = [120", "name = \"r_hand\"")),
               Catch::Contains("segment.r_hand.solid.palm.semi_axes: semi-axes must be at most 2 m"));
    CHECK_THAT(ErrorOf(Edit(good, "centre = [0,", "centre = [1e9,", "name = \"thorax\"")),
               Catch::Contains("segment.thorax.solid") && Catch::Contains(".centre: more than 3 m"));
    CHECK_THAT(ErrorOf(Edit(good, "offset = [0,", "offset = [4,", "name = \"l_knee\"")),
               Catch::Contains("segment.l_shank.joint.offset: more than 3 m"));
    CHECK_THAT(ErrorOf(Edit(good, "flexion = [-30, 60]", "flexion = [-3000, 60]")),
               Catch::Contains("segment.abdomen.joint.limits.flexion: joint angles are degrees within -360 .. 360"));
    CHECK_THAT(ErrorOf(Edit(good, "orientation = [0,", "orientation = [1e308,")),
               Catch::Contains(".orientation: angles are degrees within -360 .. 360"));
    CHECK(ErrorOf(Edit(good, "orientation = [0,", "orientation = [360,")).empty());
  }
  SECTION("colours outside [0, 1]") {
    const std::string t = Edit(good, "colour = [", "colour = [1", "name = \"r_hand\"");
    CHECK_THAT(ErrorOf(t), Catch::Contains("segment.r_hand.solid.palm.colour") && Catch::Contains("[0, 1]"));
  }
  SECTION("unknown parent") {
    const std::string t = Edit(good, "parent = \"l_thigh\"", "parent = \"l_thig\"");
    CHECK_THAT(ErrorOf(t), Catch::Contains("segment.l_shank.parent") && Catch::Contains("unknown parent 'l_thig'"));
  }
  SECTION("cycles") {
    // abdomen <- thorax <- abdomen: neither reaches the root.
    const std::string t = Edit(good, "parent = \"pelvis\"", "parent = \"thorax\"");
    CHECK_THAT(ErrorOf(t), Catch::Contains("cycle"));
    const std::string self = Edit(good, "parent = \"abdomen\"", "parent = \"thorax\"");
    CHECK_THAT(ErrorOf(self), Catch::Contains("segment.thorax.parent") && Catch::Contains("cycle"));
  }
  SECTION("bad axes, limits, order, syntax") {
    CHECK_THAT(ErrorOf(Edit(good, "axes = [\"+y\"", "axes = [\"+w\"")), Catch::Contains("axes"));
    CHECK_THAT(ErrorOf(Edit(good, "axes = [\"+y\", \"-x\"", "axes = [\"+y\", \"-y\"")), Catch::Contains("distinct"));
    CHECK_THAT(ErrorOf(Edit(good, "flexion = [-30, 60]", "flexion = [60, -30]")),
               Catch::Contains("segment.abdomen.joint.limits.flexion"));
    CHECK_THAT(ErrorOf(Edit(good, "order = [\"flexion\"", "order = [\"twist\"")), Catch::Contains("order"));
    CHECK_THAT(ErrorOf(good + "\n[[segment]\n"), Catch::Contains("m.toml: line"));
    CHECK_THAT(ErrorOf(Edit(good, "ellitrack-body-model", "something-else")), Catch::Contains("format"));
    CHECK_THAT(ErrorOf(Edit(good, "name = \"abdomen\"\nparent", "name = \"pelvis\"\nparent")),
               Catch::Contains("duplicate"));
  }
  CHECK_THROWS_AS(LoadModel("/nonexistent/model.toml"), InputError);
}
