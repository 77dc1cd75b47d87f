// End-to-end test of `ellitrack demo` (the README's main job), reduced: the
// half-twisting somersault's first 3 frames at half size (384x288), the CPU
// twin (bit-identical scores to the Vulkan engine, faster under the
// validation layer), all 57 DoF free, from digitised start points.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "common/cli_run.h"

namespace ellitrack {
namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

using test_support::Slurp;

int Run(const test_support::TempDir& dir, const std::string& args, std::string& out, std::string& err) {
  const test_support::CliResult r = test_support::Run(dir, args);
  out = r.out;
  err = r.err;
  return r.code;
}

TEST_CASE("ellitrack demo renders, tracks and compares (reduced: 3 frames, 384x288)") {
  test_support::TempDir dir;
  const std::string out_dir = dir.File("demo");
  std::string out, err;
  // Two refinement passes in each of the default four refinements (the
  // bounds below were measured so, the same as with session 5's single
  // refinement; the default is 6 passes).
  const int code = Run(dir, "demo --out " + out_dir + " --scale 0.5 --frames 0:3 --passes 2 --device cpu", out, err);
  INFO(out << err);
  REQUIRE(code == 0);
  CHECK_THAT(out, Contains("pelvis somersault") && Contains("L-arm abduction") && Contains("s per frame"));
  for (const char* f : {"synth/truth.csv", "synth/session.toml", "synth/front/0002.png", "track/pose.csv",
                        "track/joints.csv", "track/summary.json", "track/montage_side.avi", "track/sensitivity.csv",
                        "track/refined/pose.csv", "track/refined/joints.csv", "track/refined/summary.json",
                        "comparison.json"})
    CHECK(fs::exists(fs::path(out_dir) / f));
  CHECK_THAT(out, Contains("refined result") && Contains("forward pass alone") && Contains("least determined"));
  const nlohmann::json j = nlohmann::json::parse(Slurp(out_dir + "/comparison.json"));
  CHECK(j["refine_passes"].get<int>() == 2);
  CHECK(j["refinements"].get<int>() == 4);
  CHECK(j["repeats"].get<int>() == 2);
  // The refined result is the reported one; the forward pass's is kept beside it.
  CHECK(j["forward"]["joints"]["rms_mm"].get<double>() > 0.0);
  // The split's turns, compared for the refined result and the forward pass.
  CHECK_THAT(out, Contains("rotations about their own axes"));
  CHECK(j["long_axis"]["variables"].size() == 8);
  CHECK(j["forward"]["long_axis"]["variables"].size() == 8);
  REQUIRE(j["poses"]["frames"].size() == 3);
  // Bounds at half size (about 10 mm per pixel at the subject), with the
  // mismatched capsule body, noise 2/255 and 0.5 px blur (measured after
  // the refinement: pelvis 7.3 mm, root angles 2.7 deg, thighs 5.8 deg;
  // joint centres RMS 11.3 mm, max 25 mm; the forward pass 11.8 / 28 mm). The arms are checked through their joint centres: with an
  // arm overhead (frames 0-1) abduction 170 and flexion 170 point it the same
  // way, told apart only by its rotation about its long axis, so their
  // angles are not a fair test (README). A lost limb or a broken search
  // gives errors of tens of degrees or decimetres.
  int checked = 0;
  for (const auto& v : j["poses"]["variables"]) {
    const std::string name = v["name"];
    if (name.find("shoulder") != std::string::npos) continue;
    const double max_error = v["max_error"];
    double bound = 5.0;                                                  // root angles, deg
    if (name.rfind("root_", 0) == 0 && name.size() == 6) bound = 15.0;  // root_x/y/z, mm
    if (name.find("hip_flexion") != std::string::npos) bound = 12.0;
    INFO(name << " max error " << max_error << " (bound " << bound << ")");
    CHECK(max_error <= bound);
    ++checked;
  }
  CHECK(checked >= 7);  // the root and thigh variables the motion moves in frames 0..2
  CHECK(double(j["joints"]["rms_mm"]) <= 30.0);
  CHECK(double(j["joints"]["max_mm"]) <= 80.0);
  CHECK(double(j["seconds_per_frame"]) > 0.0);
}

TEST_CASE("ellitrack demo: bad options give one line and exit code 1") {
  test_support::TempDir dir;
  std::string out, err;
  CHECK(Run(dir, "demo --out " + dir.File("d") + " --scale -1", out, err) == 1);
  CHECK_THAT(err, Contains("--scale"));
  CHECK(Run(dir, "demo --out " + dir.File("d") + " --motion " + dir.File("missing.csv"), out, err) == 1);
  CHECK_THAT(err, Contains("missing.csv"));
  // An unknown device fails before anything is synthesised.
  CHECK(Run(dir, "demo --out " + dir.File("d2") + " --device no-such-device", out, err) == 1);
  CHECK_THAT(err, Contains("no Vulkan device name contains 'no-such-device'"));
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK_FALSE(std::filesystem::exists(dir.File("d2")));
}

}  // namespace
}  // namespace ellitrack
