#include "io/image_sequence.h"

#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.h"
#include "io/image_file.h"
#include "io_test_util.h"

using namespace ellitrack;
using namespace ellitrack::io;

namespace {
// Frame number encoded in an image by testing::FrameImage.
int FrameOf(const cv::Mat& m) { return (255 - m.at<cv::Vec3b>(0, 0)[2]) / 10; }
// prefix + k + suffix (appending: GCC 12 -O3 warns falsely on "lit" + string).
std::string Name(const char* prefix, int k, const char* suffix) {
  std::string name(prefix);
  name.append(std::to_string(k)).append(suffix);
  return name;
}
}  // namespace

TEST_CASE("natural order compares digit runs as numbers") {
  CHECK(NaturalLess("f2.png", "f10.png"));
  CHECK_FALSE(NaturalLess("f10.png", "f2.png"));
  CHECK(NaturalLess("a.png", "b.png"));
  CHECK(NaturalLess("cam1_9", "cam2_1"));
  CHECK(NaturalLess("f01", "f1"));  // equal numbers: plain order decides
  CHECK(NaturalLess("f1", "f1a"));
}

TEST_CASE("printf patterns") {
  CHECK(FormatPattern("cam1/%04d.png", 7) == "cam1/0007.png");
  CHECK(FormatPattern("f%d.tif", 123) == "f123.tif");
  CHECK(FormatPattern("f%3d.tif", 5) == "f  5.tif");
  CHECK(FormatPattern("100%%_%02d.png", 5) == "100%_05.png");
  CHECK(LooksLikePattern("a/%04d.png"));
  CHECK_FALSE(LooksLikePattern("a/b.png"));
  CHECK_FALSE(LooksLikePattern("a/%s.png"));
  CHECK_THROWS_WITH(FormatPattern("a/%s.png", 1), Catch::Contains("only %d"));
  CHECK_THROWS_WITH(FormatPattern("%d_%d.png", 1), Catch::Contains("exactly one"));
}

TEST_CASE("a directory is read in natural order, non-images ignored") {
  testing::TempDir dir;
  for (int k : {0, 1, 2, 10, 9, 3, 4, 5, 6, 7, 8}) WritePng(dir.File(Name("f", k, ".png")), testing::FrameImage(k));
  testing::WriteText(dir.File("notes.txt"), "x");
  auto source = ImageSequenceSource::FromDirectory(dir.path());
  REQUIRE(source.frame_count() == 11);
  CHECK(source.size() == cv::Size(8, 6));
  CHECK(source.fps() == 0.0);
  for (int k = 0; k < 11; ++k) CHECK(FrameOf(source.Read(k)) == k);
  CHECK(std::filesystem::path(source.file(10)).filename() == "f10.png");
  CHECK_THROWS_AS(source.Read(11), InvalidArgument);
}

TEST_CASE("a gap in a numbered directory names the missing frame") {
  testing::TempDir dir;
  for (int k : {1, 2, 4}) WritePng(dir.File(Name("img_", k, ".png")), testing::FrameImage(k));
  CHECK_THROWS_WITH(ImageSequenceSource::FromDirectory(dir.path()),
                    Catch::StartsWith(dir.path() + ": frame 2: missing image") && Catch::Contains("img_3.png"));
}

TEST_CASE("directory errors") {
  testing::TempDir dir;
  CHECK_THROWS_WITH(ImageSequenceSource::FromDirectory(dir.path()), Catch::Contains("no image files"));
  CHECK_THROWS_WITH(ImageSequenceSource::FromDirectory(dir.File("absent")), Catch::Contains("no such directory"));
}

TEST_CASE("a pattern with a first index counts consecutive files") {
  testing::TempDir dir;
  for (int k = 5; k < 9; ++k) WritePng(dir.File(Name("c000", k, ".png")), testing::FrameImage(k));
  WritePng(dir.File("c0200.png"), testing::FrameImage(20));  // far beyond the end: another take, ignored
  auto source = ImageSequenceSource::FromPattern(dir.File("c%04d.png"), 5);
  REQUIRE(source.frame_count() == 4);
  CHECK(FrameOf(source.Read(0)) == 5);
  CHECK(FrameOf(source.Read(3)) == 8);
  CHECK_THROWS_WITH(ImageSequenceSource::FromPattern(dir.File("c%04d.png"), 0),
                    Catch::Contains("missing first image") && Catch::Contains("c0000.png") &&
                        Catch::Contains("the first file is '" + dir.File("c0005.png") + "'") &&
                        Catch::Contains("first_index = 5"));
}

TEST_CASE("a gap in an uncounted pattern is refused, naming the missing file") {
  testing::TempDir dir;
  for (int k : {0, 1, 3}) WritePng(dir.File(std::to_string(k) + ".png"), testing::FrameImage(k));
  CHECK_THROWS_AS(ImageSequenceSource::FromPattern(dir.File("%d.png"), 0), InputError);
  CHECK_THROWS_WITH(ImageSequenceSource::FromPattern(dir.File("%d.png"), 0),
                    dir.File("%d.png") + ": frame 2: missing image '" + dir.File("2.png") + "' while '" +
                        dir.File("3.png") + "' exists (a gap in the sequence)");
}

TEST_CASE("a missing frame of a counted pattern names file and frame") {
  testing::TempDir dir;
  for (int k : {0, 1, 3}) WritePng(dir.File(std::to_string(k) + ".png"), testing::FrameImage(k));
  auto source = ImageSequenceSource::FromPattern(dir.File("%d.png"), 0, 4);
  CHECK(source.frame_count() == 4);
  CHECK(FrameOf(source.Read(3)) == 3);
  CHECK_THROWS_WITH(source.Read(2), dir.File("2.png") + ": frame 2: no such image file");
}

TEST_CASE("a frame of another size is refused") {
  testing::TempDir dir;
  WritePng(dir.File("0.png"), testing::FrameImage(0, 8, 6));
  WritePng(dir.File("1.png"), testing::FrameImage(1, 8, 7));
  auto source = ImageSequenceSource::FromPattern(dir.File("%d.png"), 0);
  CHECK_THROWS_WITH(source.Read(1), dir.File("1.png") + ": frame 1: size 8x7 differs from frame 0's 8x6");
}
