#include "io/frame_csv.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "io_test_util.h"

using namespace ellitrack;
using namespace ellitrack::io;

namespace {
const std::vector<CsvColumn> kColumns = {{"x", 5}, {"angle", 3}, {"score", -1}};

void WriteRows(FrameCsvWriter& w, int begin, int end) {
  for (int k = begin; k < end; ++k) w.Write(k, k * 0.02, {0.1234567 * k, -12.34567 * k, 1.0 / (k + 3)});
}
}  // namespace

TEST_CASE("values are formatted with fixed decimals, NaN empty") {
  CHECK(FormatCsvValue(1.234567, 5) == "1.23457");
  CHECK(FormatCsvValue(-0.000001, 5) == "0.00000");  // no negative zero
  CHECK(FormatCsvValue(-2.5, 3) == "-2.500");
  CHECK(FormatCsvValue(std::nan(""), 3).empty());
  CHECK(FormatCsvValue(0.1, -1) == "0.1");
  CHECK(FormatCsvValue(1.0 / 3.0, -1) == "0.3333333333333333");
  CHECK(RoundAsWritten(1.234567, 5) == 1.23457);
  CHECK_THROWS_AS(FormatCsvValue(INFINITY, 3), InvalidArgument);
}

TEST_CASE("write then read round trip") {
  testing::TempDir dir;
  const std::string path = dir.File("t.csv");
  {
    FrameCsvWriter w(path, kColumns, FrameCsvWriter::Mode::kCreate);
    WriteRows(w, 0, 3);
    w.Write(3, 0.06, {std::nan(""), 1.0, std::nan("")});
    CHECK(w.Rounded({0.1234567, 1.00049, 1.0 / 3.0}) == std::vector<double>{0.12346, 1.000, 1.0 / 3.0});
    CHECK_THROWS_AS(w.Write(3, 0.0, {1, 2, 3}), InvalidArgument);  // not after frame 3
    CHECK_THROWS_AS(w.Write(4, 0.0, {1, 2}), InvalidArgument);
  }
  const std::string text = testing::ReadText(path);
  CHECK(text.rfind("frame,time,x,angle,score\n0,0.000000,0.00000,0.000,0.3333333333333333\n", 0) == 0);
  CHECK(text.find("\n3,0.060000,,1.000,\n") != std::string::npos);
  const FrameTable table = ReadFrameCsv(path);
  CHECK(table.names == std::vector<std::string>{"x", "angle", "score"});
  REQUIRE(table.rows.size() == 4);
  CHECK(table.rows[2].frame == 2);
  CHECK(table.rows[2].line == 4);
  CHECK(table.rows[2].time == 0.04);
  CHECK(table.rows[2].values[0] == 0.24691);
  CHECK(table.rows[2].values[1] == -24.691);
  CHECK(table.rows[2].values[2] == 1.0 / 5.0);
  CHECK(std::isnan(table.rows[3].values[0]));
  CHECK(std::isnan(table.rows[3].values[2]));
}

TEST_CASE("reader accepts nan text, CRLF and spaces") {
  testing::TempDir dir;
  testing::WriteText(dir.File("a.csv"), "frame,time,a,b\r\n0, 0.0 ,NaN,nan\r\n1,0.1,-nan,+2\r\n");
  const auto table = ReadFrameCsv(dir.File("a.csv"));
  REQUIRE(table.rows.size() == 2);
  CHECK(std::isnan(table.rows[0].values[0]));
  CHECK(std::isnan(table.rows[1].values[0]));
  CHECK(table.rows[1].values[1] == 2.0);
}

TEST_CASE("a UTF-8 byte-order mark before the header is skipped (spreadsheets write one)") {
  testing::TempDir dir;
  testing::WriteText(dir.File("b.csv"), "\xEF\xBB\xBF" "frame,time,a\n0,0,1.5\n");
  const auto table = ReadFrameCsv(dir.File("b.csv"));
  REQUIRE(table.rows.size() == 1);
  CHECK(table.names == std::vector<std::string>{"a"});
  CHECK(table.rows[0].values[0] == 1.5);
}

TEST_CASE("malformed tables name file, line and column") {
  testing::TempDir dir;
  const std::string p = dir.File("m.csv");
  testing::WriteText(p, "frame,time,x\n0,0,1\n1,0,1.5m\n");
  CHECK_THROWS_WITH(ReadFrameCsv(p), p + ": line 3 column 3 (x): '1.5m' is not a finite number (NaN is empty or 'nan')");
  testing::WriteText(p, "frame,time,x\n0,0,inf\n");
  CHECK_THROWS_WITH(ReadFrameCsv(p), Catch::StartsWith(p + ": line 2 column 3 (x)"));
  testing::WriteText(p, "frame,time,x\n0,0\n");
  CHECK_THROWS_WITH(ReadFrameCsv(p), p + ": line 2: 2 fields, expected 3 as in the header");
  testing::WriteText(p, "frame,time,x\n0.5,0,1\n");
  CHECK_THROWS_WITH(ReadFrameCsv(p), p + ": line 2 column 1 (frame): '0.5' is not an integer");
  testing::WriteText(p, "frame,time,x\n-1,0,1\n");
  CHECK_THROWS_WITH(ReadFrameCsv(p), p + ": line 2 column 1 (frame): frame -1 is negative (frames are 0-based indices)");
  testing::WriteText(p, "frame,time,x\n1,0,1\n1,0,1\n");
  CHECK_THROWS_WITH(ReadFrameCsv(p), p + ": line 3 column 1 (frame): frame 1 does not follow frame 1");
  testing::WriteText(p, "time,frame,x\n");
  CHECK_THROWS_WITH(ReadFrameCsv(p), p + ": line 1: header must start with 'frame,time'");
  testing::WriteText(p, "frame,time,x\n0,0,1\n1,0,");
  CHECK_THROWS_WITH(ReadFrameCsv(p), Catch::Contains("line 3: last line is truncated"));
  CHECK_THROWS_WITH(ReadFrameCsv(dir.File("absent.csv")), dir.File("absent.csv") + ": cannot open file");
  CHECK_THROWS_WITH(ReadFrameCsv(dir.path()), dir.path() + ": is a folder, not a CSV file");
}

TEST_CASE("resume drops a truncated last line and appending gives the uninterrupted file") {
  testing::TempDir dir;
  const std::string full = dir.File("full.csv"), cut = dir.File("cut.csv");
  {
    FrameCsvWriter w(full, kColumns, FrameCsvWriter::Mode::kCreate);
    WriteRows(w, 0, 6);
  }
  const std::string text = testing::ReadText(full);
  const size_t row4 = text.find("\n4,") + 1;
  for (size_t cut_at : {row4 + 1, row4 + 9, text.find('\n', row4)}) {  // cut inside row 4
    testing::WriteText(cut, text.substr(0, cut_at));
    const ResumePoint point = PrepareFrameCsvResume(cut, kColumns);
    CHECK(point.dropped_partial_line);
    REQUIRE(point.last_frame == 3);
    CHECK(point.table.rows.size() == 4);
    CHECK(std::filesystem::file_size(cut) == row4);
    {
      FrameCsvWriter w(cut, kColumns, FrameCsvWriter::Mode::kAppend);
      WriteRows(w, 4, 6);
    }
    CHECK(testing::ReadText(cut) == text);
  }
  // A clean file is left as it is.
  const ResumePoint clean = PrepareFrameCsvResume(full, kColumns);
  CHECK_FALSE(clean.dropped_partial_line);
  CHECK(clean.last_frame == 5);
  CHECK(testing::ReadText(full) == text);
}

TEST_CASE("resume can cut back to a frame, and starts empty files afresh") {
  testing::TempDir dir;
  const std::string p = dir.File("t.csv");
  {
    FrameCsvWriter w(p, kColumns, FrameCsvWriter::Mode::kCreate);
    WriteRows(w, 0, 5);
  }
  const ResumePoint point = PrepareFrameCsvResume(p, kColumns, 2);
  CHECK(point.last_frame == 2);
  CHECK(point.dropped_rows == 2);
  CHECK(ReadFrameCsv(p).rows.size() == 3);
  CHECK_FALSE(PrepareFrameCsvResume(p, kColumns, -1).last_frame.has_value());
  CHECK(testing::ReadText(p) == FrameCsvHeader(kColumns) + "\n");

  // Missing file or a crash inside the header: nothing to resume, header rewritten on append.
  CHECK_FALSE(PrepareFrameCsvResume(dir.File("absent.csv"), kColumns).last_frame.has_value());
  testing::WriteText(p, "frame,time,x,an");
  CHECK(PrepareFrameCsvResume(p, kColumns).dropped_partial_line);
  CHECK(std::filesystem::file_size(p) == 0);
  {
    FrameCsvWriter w(p, kColumns, FrameCsvWriter::Mode::kAppend);
    WriteRows(w, 0, 1);
  }
  CHECK(ReadFrameCsv(p).rows.size() == 1);
}

TEST_CASE("resume refuses another header or corrupt rows, leaving the file untouched") {
  testing::TempDir dir;
  const std::string p = dir.File("t.csv");
  testing::WriteText(p, "frame,time,x,angle,other\n0,0,1,2,3\n");
  CHECK_THROWS_WITH(PrepareFrameCsvResume(p, kColumns),
                    p + ": line 1: header does not match this run's columns: column 5 is 'other', expected 'score'");
  testing::WriteText(p, "frame,time,x\n");
  CHECK_THROWS_WITH(PrepareFrameCsvResume(p, kColumns), Catch::Contains("3 columns, expected 5"));
  const std::string corrupt = "frame,time,x,angle,score\n0,0,1,2,3\n1,0,zz,2,3\n2,0,1,";
  testing::WriteText(p, corrupt);
  CHECK_THROWS_WITH(PrepareFrameCsvResume(p, kColumns), Catch::StartsWith(p + ": line 3 column 3 (x)"));
  CHECK(testing::ReadText(p) == corrupt);
  testing::WriteText(p, "garbage");
  CHECK_THROWS_AS(PrepareFrameCsvResume(p, kColumns), InputError);
}

TEST_CASE("writer refuses bad column names") {
  testing::TempDir dir;
  CHECK_THROWS_AS(FrameCsvWriter(dir.File("a.csv"), {{"a,b", 3}}, FrameCsvWriter::Mode::kCreate), InvalidArgument);
  CHECK_THROWS_AS(FrameCsvWriter(dir.File("a.csv"), {}, FrameCsvWriter::Mode::kCreate), InvalidArgument);
  CHECK_THROWS_AS(FrameCsvWriter(dir.File("no/dir/a.csv"), kColumns, FrameCsvWriter::Mode::kCreate), InputError);
  testing::WriteText(dir.File("cut.csv"), "frame,time,x,angle,score\n0,0,1,");
  CHECK_THROWS_WITH(FrameCsvWriter(dir.File("cut.csv"), kColumns, FrameCsvWriter::Mode::kAppend),
                    Catch::Contains("cannot append: the last line is incomplete"));
}
