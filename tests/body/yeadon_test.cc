#include "body/yeadon.h"

#include <fstream>
#include <numbers>
#include <sstream>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "test_util.h"

using namespace ellitrack::body;
using ellitrack::InputError;

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Removes the line defining `key` from yeadon-format text.
std::string WithoutKey(std::string text, const std::string& key) {
  const auto pos = text.find("\n" + key + ":");
  REQUIRE(pos != std::string::npos);
  const auto end = text.find('\n', pos + 1);
  return text.erase(pos, end - pos);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseYeadonMeasurements(text, "m.txt");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("The three sample files import with 95 measurements in metres", "[body][yeadon]") {
  REQUIRE(YeadonMeasurementNames().size() == 95);
  for (const char* name : {"male1", "male2", "female1"}) {
    const YeadonMeasurements m = ReadYeadonMeasurements(test::SampleMeasurements(name));
    CHECK(m.metres.size() == 95);
    CHECK(m.total_mass_kg <= 0.0);
  }
  const YeadonMeasurements male1 = ReadYeadonMeasurements(test::SampleMeasurements("male1"));
  CHECK(male1.Get("Ls1L") == Approx(0.049));   // 4.9 cm in the file
  CHECK(male1.Get("Lk6d") == Approx(0.111));
  const YeadonMeasurements female1 = ReadYeadonMeasurements(test::SampleMeasurements("female1"));
  CHECK(female1.Get("Ls8L") == Approx(0.292));
}

TEST_CASE("Format and average round-trip the measurements", "[body][yeadon]") {
  const YeadonMeasurements a = ReadYeadonMeasurements(test::SampleMeasurements("male1"));
  const YeadonMeasurements b = ReadYeadonMeasurements(test::SampleMeasurements("female1"));
  const YeadonMeasurements back = ParseYeadonMeasurements(FormatYeadonMeasurements(a), "x");
  for (const std::string& n : YeadonMeasurementNames()) CHECK(back.Get(n) == Approx(a.Get(n)).margin(1e-5));
  const YeadonMeasurements avg = AverageMeasurements({a, b});
  CHECK(avg.Get("Ls1L") == Approx(0.5 * (0.049 + 0.152)));
}

TEST_CASE("Stadium shapes follow yeadon's definitions", "[body][yeadon]") {
  const double pi = std::numbers::pi;
  const Stadium s = StadiumFromPerimeterWidth(0.869, 0.324, "Ls0", nullptr);
  CHECK(s.Width() == Approx(0.324));
  CHECK(2.0 * pi * s.radius + 4.0 * s.thickness == Approx(0.869));
  const Stadium dw = StadiumFromDepthWidth(0.151, 0.303, "Ls4", nullptr);
  CHECK(dw.Depth() == Approx(0.151));
  CHECK(dw.Width() == Approx(0.303));
  // p / w > pi cannot be a stadium: a circle of that perimeter, with a warning.
  std::vector<std::string> warnings;
  const Stadium c = StadiumFromPerimeterWidth(0.30, 0.05, "La4", &warnings);
  CHECK(c.thickness == 0.0);
  CHECK(c.radius == Approx(0.30 / (2 * pi)));
  CHECK(warnings.size() == 1);
}

TEST_CASE("Stadium solid volumes match closed forms", "[body][yeadon]") {
  const double pi = std::numbers::pi;
  const Stadium cyl{0.1, 0.0, false};
  CHECK(StadiumSolidVolume(cyl, cyl, 2.0) == Approx(pi * 0.01 * 2.0));
  // Cone frustum radii 0.1 -> 0.2 over h = 1: pi h (R^2 + R r + r^2) / 3.
  CHECK(StadiumSolidVolume(cyl, Stadium{0.2, 0.0, false}, 1.0) == Approx(pi * (0.01 + 0.02 + 0.04) / 3.0));
  // Prism of a constant stadium: area * height.
  const Stadium st{0.05, 0.1, false};
  CHECK(StadiumSolidVolume(st, st, 0.5) == Approx(st.Area() * 0.5));
  CHECK(st.Area() == Approx(pi * 0.0025 + 4 * 0.005));
}

TEST_CASE("Malformed measurement files give errors naming file and field", "[body][yeadon]") {
  const std::string good = Slurp(test::SampleMeasurements("male1"));
  REQUIRE(ErrorOf(good).empty());
  // All missing keys are listed by name.
  const std::string two_missing = ErrorOf(WithoutKey(WithoutKey(good, "La3p"), "Lk9w"));
  CHECK_THAT(two_missing, Catch::Contains("m.txt") && Catch::Contains("La3p") && Catch::Contains("Lk9w"));
  CHECK_THAT(ErrorOf(good + "Ls0q: 3\n"), Catch::Contains("Ls0q") && Catch::Contains("unknown"));
  CHECK_THAT(ErrorOf(WithoutKey(good, "Ls1L") + "Ls1L: -4.9\n"), Catch::Contains("Ls1L") && Catch::Contains("positive"));
  CHECK_THAT(ErrorOf(WithoutKey(good, "Ls1L") + "Ls1L: abc\n"), Catch::Contains("Ls1L") && Catch::Contains("number"));
  CHECK_THAT(ErrorOf(good + "Ls1L: 4.9\n"), Catch::Contains("Ls1L") && Catch::Contains("duplicate"));
  CHECK_THAT(ErrorOf(WithoutKey(good, "measurementconversionfactor ")),
             Catch::Contains("measurementconversionfactor"));
  CHECK_THAT(ErrorOf(good + "just words\n"), Catch::Contains("line"));
  // Lengths outside 1 mm .. 3 m: a conversion factor for other units.
  CHECK_THAT(ErrorOf(WithoutKey(good, "measurementconversionfactor ") + "measurementconversionfactor: 1000\n"),
             Catch::Contains("m.txt: ") && Catch::Contains(" m after measurementconversionfactor 1000 is not a human measurement"));
  CHECK_THAT(ErrorOf(WithoutKey(good, "measurementconversionfactor ") + "measurementconversionfactor: 0.00001\n"),
             Catch::Contains("is not a human measurement (1 mm .. 3 m)"));
  CHECK_THAT(ErrorOf(good + "totalmass: 5000\n"), Catch::Contains("m.txt: totalmass: must be 1 .. 500 kg"));
  CHECK(ErrorOf(good + "totalmass: 70\n").empty());
  // The blank template has keys without values.
  CHECK_THAT(ErrorOf(Slurp(test::SharedDir() + "/data/yeadon-measurements/meastemplate.txt")),
             Catch::Contains("no value"));
  CHECK_THROWS_AS(ReadYeadonMeasurements("/nonexistent/m.txt"), InputError);
}
