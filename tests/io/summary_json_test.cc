#include "io/summary_json.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "io_test_util.h"

using namespace ellitrack;
using namespace ellitrack::io;

TEST_CASE("summary.json is rewritten after every frame") {
  testing::TempDir dir;
  const std::string p = dir.File("summary.json");
  SummaryJson summary(p);
  summary.SetSettings({{"views", 3}, {"frames", "0:10"}});
  summary.SetDevice("llvmpipe");
  summary.AddFrame({0, 0.0, 12.5, 1000, 0.5});
  auto j = nlohmann::json::parse(testing::ReadText(p));
  CHECK(j["format"] == "ellitrack-summary");
  CHECK(j["settings"]["views"] == 3);
  CHECK(j["device"] == "llvmpipe");
  CHECK(j["frames"].size() == 1);
  summary.AddFrame({1, 0.02, std::nan(""), 3000, 1.5, {{"stage_s", {{"torso", 0.25}}}}});
  j = nlohmann::json::parse(testing::ReadText(p));
  REQUIRE(j["frames"].size() == 2);
  CHECK(j["frames"][1]["score"].is_null());
  CHECK(j["frames"][1]["stage_s"]["torso"] == 0.25);
  CHECK(j["totals"]["evaluations"] == 4000);
  CHECK(j["totals"]["mean_wall_s"] == 1.0);
  CHECK_FALSE(std::filesystem::exists(p + ".tmp"));
  CHECK_THROWS_AS(summary.AddFrame({1, 0.0, 0.0, 0, 0.0}), InvalidArgument);
  CHECK_THROWS_AS(summary.AddFrame({2, 0.0, 0.0, 0, 0.0, {{"score", 1}}}), InvalidArgument);
  CHECK_THROWS_AS(summary.Set("frames", 1), InvalidArgument);
}

TEST_CASE("summary.json loads back for resume") {
  testing::TempDir dir;
  const std::string p = dir.File("summary.json");
  {
    SummaryJson summary(p);
    summary.SetDevice({{"name", "gpu"}});
    for (int k = 0; k < 4; ++k) summary.AddFrame({k, k * 0.02, 10.0 + k, 100, 0.1, {{"note", k}}});
  }
  SummaryJson loaded = SummaryJson::Load(p, 1);
  REQUIRE(loaded.frames().size() == 2);
  CHECK(loaded.frames()[1].score == 11.0);
  CHECK(loaded.frames()[1].extra["note"] == 1);
  CHECK(loaded.ToJson()["device"]["name"] == "gpu");
  loaded.AddFrame({2, 0.04, 5.0, 1, 0.1});
  CHECK(nlohmann::json::parse(testing::ReadText(p))["frames"].size() == 3);
}

TEST_CASE("bad summary files are refused") {
  testing::TempDir dir;
  const std::string p = dir.File("s.json");
  CHECK_THROWS_WITH(SummaryJson::Load(p), p + ": cannot open file");
  testing::WriteText(p, "{\"format\": ");
  CHECK_THROWS_WITH(SummaryJson::Load(p), Catch::StartsWith(p + ": malformed JSON"));
  testing::WriteText(p, "{\"format\": \"other\"}");
  CHECK_THROWS_WITH(SummaryJson::Load(p), Catch::StartsWith(p + ": format: not an ellitrack summary"));
  testing::WriteText(p, R"({"format": "ellitrack-summary", "version": 1, "frames": [{"frame": 0, "time": 0}]})");
  CHECK_THROWS_WITH(SummaryJson::Load(p), p + ": frames[0].score: missing");
  CHECK_THROWS_AS(SummaryJson(dir.File("no/dir/s.json")).Write(), InputError);
}

TEST_CASE("a file that cannot be replaced is refused, and no temporary is left") {
  testing::TempDir dir;
  const std::string p = dir.File("taken");
  std::filesystem::create_directory(p);  // a folder where the file should go
  CHECK_THROWS_WITH(WriteFileAtomically(p, "text"), Catch::StartsWith(p + ": cannot replace with " + p + ".tmp"));
  CHECK_FALSE(std::filesystem::exists(p + ".tmp"));
  CHECK(std::filesystem::is_directory(p));
}
