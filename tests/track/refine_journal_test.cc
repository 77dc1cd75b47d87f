#include "track/refine_journal.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include <catch2/catch.hpp>

#include "common/temp_dir.h"
#include "core/error.h"

namespace ellitrack::track {
namespace {

using Catch::Matchers::Contains;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_CASE("refine journal: entries read back exactly, NaN and infinities included") {
  test_support::TempDir dir;
  const std::string path = dir.File("journal.jsonl");
  const nlohmann::json header = {{"journal", kJournalFormat}, {"rows", 2}, {"schedule", "a\nb"}};
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const JournalEntry a{0, 1, 0, {0.1, 1.0 / 3.0, -2.5e-17}, {nan, inf, -inf, 7.0}, {{"score", -123.456789012345678}, {"improved", true}}};
  const JournalEntry b{1, 1, 1, {4.0, 5.0, 6.0}, {}, {{"score", nan}, {"improved", false}}};
  {
    RefineJournal j = RefineJournal::Create(path, header);
    CHECK(j.entries().empty());
    j.Append(a);
    j.Append(b);
  }
  const RefineJournal r = RefineJournal::Resume(path, header, 3);
  REQUIRE(r.entries().size() == 2);
  const JournalEntry& e = r.entries()[0];
  CHECK(e.variant == 0);
  CHECK(e.pass == 1);
  CHECK(e.index == 0);
  CHECK(r.entries()[1].variant == 1);
  CHECK(e.pose == a.pose);  // bit for bit
  REQUIRE(e.sensitivity.size() == 4);
  CHECK(std::isnan(e.sensitivity[0]));
  CHECK(e.sensitivity[1] == inf);
  CHECK(e.sensitivity[2] == -inf);
  CHECK(e.sensitivity[3] == 7.0);
  CHECK(e.score == -123.456789012345678);
  CHECK(e.improved);
  CHECK_FALSE(r.entries()[1].improved);
  CHECK(std::isnan(r.entries()[1].score));  // written as null
  CHECK(r.entries()[1].sensitivity.empty());
}

TEST_CASE("refine journal: a cut-short last line is dropped, the rest is checked") {
  test_support::TempDir dir;
  const std::string path = dir.File("journal.jsonl");
  const nlohmann::json header = {{"journal", kJournalFormat}, {"source_digest", "00ff"}};
  const JournalEntry a{0, 1, 0, {1.0, 2.0}, {}, {{"score", 1.0}, {"improved", false}}};
  { RefineJournal::Create(path, header).Append(a); }
  const std::string whole = Slurp(path);
  { std::ofstream(path, std::ios::app) << "{\"pass\": 1, \"in"; }
  SECTION("cut short") {
    {
      RefineJournal r = RefineJournal::Resume(path, header, 2);
      CHECK(r.entries().size() == 1);
      CHECK(Slurp(path) == whole);  // rewritten without the partial line
      r.Append(a);
    }
    CHECK(RefineJournal::Resume(path, header, 2).entries().size() == 2);
  }
  SECTION("another header") {
    const nlohmann::json other = {{"journal", kJournalFormat}, {"source_digest", "0100"}};
    CHECK_THROWS_AS(RefineJournal::Resume(path, other, 2), InputError);
    CHECK_THROWS_WITH(RefineJournal::Resume(path, other, 2),
                      Contains("journal.jsonl: line 1: source_digest") && Contains("\"0100\""));
  }
  SECTION("this run with a key more (an option on that the journal's run had off) or a key less") {
    nlohmann::json more = header;
    more["cubic_starts"] = true;
    CHECK_THROWS_WITH(RefineJournal::Resume(path, more, 2), Contains("line 1: cubic_starts"));
    const nlohmann::json less = {{"journal", kJournalFormat}};
    CHECK_THROWS_WITH(RefineJournal::Resume(path, less, 2),
                      Contains("line 1: source_digest") && Contains("not set in this run"));
  }
  SECTION("another format (an older ellitrack's journal)") {
    std::string text = Slurp(path);
    const std::string key = "\"journal\":" + std::to_string(kJournalFormat);
    REQUIRE(text.find(key) != std::string::npos);
    text.replace(text.find(key), key.size(), "\"journal\":1");
    { std::ofstream(path, std::ios::trunc) << text; }
    CHECK_THROWS_WITH(RefineJournal::Resume(path, header, 2),
                      Contains("journal.jsonl: line 1: journal: format 1") && Contains("without --resume"));
  }
  SECTION("a pose of the wrong size") {
    CHECK_THROWS_WITH(RefineJournal::Resume(path, header, 57), Contains("line 2: pose") && Contains("57 DoF"));
  }
  SECTION("a malformed line") {
    { std::ofstream(path, std::ios::trunc) << whole << "[1, 2]\n"; }
    CHECK_THROWS_WITH(RefineJournal::Resume(path, header, 2), Contains("journal.jsonl: line 3") && Contains("malformed"));
    { std::ofstream(path, std::ios::trunc) << whole << "{\"pass\": \n"; }
    CHECK_THROWS_WITH(RefineJournal::Resume(path, header, 2), Contains("line 3: not a JSON object"));
  }
  SECTION("empty or missing") {
    { std::ofstream(path, std::ios::trunc) << ""; }
    CHECK_THROWS_WITH(RefineJournal::Resume(path, header, 2), Contains("line 1: no header"));
    CHECK_THROWS_WITH(RefineJournal::Resume(dir.File("none.jsonl"), header, 2), Contains("none.jsonl") && Contains("cannot read"));
  }
}

TEST_CASE("refine journal: FileDigest tells files apart") {
  test_support::TempDir dir;
  { std::ofstream(dir.File("a")) << "frame,time\n0,0\n"; }
  { std::ofstream(dir.File("b")) << "frame,time\n0,1\n"; }
  CHECK(FileDigest(dir.File("a")) == FileDigest(dir.File("a")));
  CHECK(FileDigest(dir.File("a")) != FileDigest(dir.File("b")));
  CHECK(FileDigest(dir.File("a")).size() == 16);
  CHECK_THROWS_WITH(FileDigest(dir.File("c")), Contains("/c") && Contains("cannot read"));
}

}  // namespace
}  // namespace ellitrack::track
