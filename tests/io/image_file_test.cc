#include "io/image_file.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "core/error.h"
#include "io_test_util.h"

using namespace ellitrack;
using namespace ellitrack::io;

namespace {
// Writes raw interleaved pixels with OpenImageIO.
template <typename T>
void WriteRaw(const std::string& path, int w, int h, int channels, OIIO::TypeDesc type, const std::vector<T>& data) {
  auto out = OIIO::ImageOutput::create(path);
  REQUIRE(out);
  REQUIRE(out->open(path, OIIO::ImageSpec(w, h, channels, type)));
  REQUIRE(out->write_image(type, data.data()));
  REQUIRE(out->close());
}
}  // namespace

TEST_CASE("RGB8 PNG round trip keeps channel order and rows") {
  testing::TempDir dir;
  const cv::Mat image = testing::FrameImage(3, 7, 5);
  WritePng(dir.File("a.png"), image);
  const cv::Mat back = ReadImageRgb8(dir.File("a.png"));
  REQUIRE(back.type() == CV_8UC3);
  REQUIRE(back.size() == image.size());
  CHECK(cv::norm(back, image, cv::NORM_INF) == 0);
  CHECK(back.at<cv::Vec3b>(4, 6) == cv::Vec3b(36, 4, 225));  // R = 10*3+6, G = row, B = 255-30
}

TEST_CASE("16-bit images are scaled to 8 bits with rounding") {
  testing::TempDir dir;
  // 257 * k is exactly k in 8 bits; 128 rounds to 0, 129 to 1 (129*255/65535 = 0.502).
  const std::vector<uint16_t> data = {0, 257, 65535, 257 * 100, 128, 129};
  WriteRaw(dir.File("d.png"), 2, 1, 3, OIIO::TypeDesc::UINT16, data);
  const cv::Mat back = ReadImageRgb8(dir.File("d.png"));
  CHECK(back.at<cv::Vec3b>(0, 0) == cv::Vec3b(0, 1, 255));
  CHECK(back.at<cv::Vec3b>(0, 1) == cv::Vec3b(100, 0, 1));
}

TEST_CASE("float images are read, and refused with the pixel named when they hold nan or inf") {
  testing::TempDir dir;
  WriteRaw(dir.File("f.exr"), 2, 1, 3, OIIO::TypeDesc::FLOAT, std::vector<float>{0.f, 0.5f, 1.f, 1.f, 0.f, 0.25f});
  const cv::Mat back = ReadImageRgb8(dir.File("f.exr"));
  CHECK(back.at<cv::Vec3b>(0, 0) == cv::Vec3b(0, 128, 255));
  CHECK(back.at<cv::Vec3b>(0, 1) == cv::Vec3b(255, 0, 64));
  WriteRaw(dir.File("n.exr"), 2, 1, 3, OIIO::TypeDesc::FLOAT, std::vector<float>{0.f, 0.5f, 1.f, 1.f, NAN, 0.25f});
  CHECK_THROWS_AS(ReadImageRgb8(dir.File("n.exr"), "frame 3"), InputError);
  CHECK_THROWS_WITH(ReadImageRgb8(dir.File("n.exr"), "frame 3"),
                    dir.File("n.exr") + ": frame 3: non-finite pixel value (nan or inf) at x 1, y 0");
  WriteRaw(dir.File("i.exr"), 2, 1, 3, OIIO::TypeDesc::FLOAT, std::vector<float>{INFINITY, 0.f, 0.f, 0.f, 0.f, 0.f});
  CHECK_THROWS_WITH(ReadImageRgb8(dir.File("i.exr"), "frame 0"), Catch::Contains("at x 0, y 0"));
}

TEST_CASE("grey is replicated and alpha dropped") {
  testing::TempDir dir;
  WriteRaw(dir.File("g.png"), 2, 1, 1, OIIO::TypeDesc::UINT8, std::vector<uint8_t>{7, 200});
  cv::Mat grey = ReadImageRgb8(dir.File("g.png"));
  CHECK(grey.at<cv::Vec3b>(0, 0) == cv::Vec3b(7, 7, 7));
  CHECK(grey.at<cv::Vec3b>(0, 1) == cv::Vec3b(200, 200, 200));
  WriteRaw(dir.File("ga.png"), 1, 1, 2, OIIO::TypeDesc::UINT8, std::vector<uint8_t>{9, 0});
  CHECK(ReadImageRgb8(dir.File("ga.png")).at<cv::Vec3b>(0, 0) == cv::Vec3b(9, 9, 9));
  WriteRaw(dir.File("c.png"), 1, 1, 4, OIIO::TypeDesc::UINT8, std::vector<uint8_t>{1, 2, 3, 0});
  CHECK(ReadImageRgb8(dir.File("c.png")).at<cv::Vec3b>(0, 0) == cv::Vec3b(1, 2, 3));
  WriteRaw(dir.File("t.tif"), 1, 1, 3, OIIO::TypeDesc::UINT16, std::vector<uint16_t>{65535, 0, 257 * 50});
  CHECK(ReadImageRgb8(dir.File("t.tif")).at<cv::Vec3b>(0, 0) == cv::Vec3b(255, 0, 50));
}

TEST_CASE("unreadable images name the file and the field") {
  testing::TempDir dir;
  CHECK_THROWS_AS(ReadImageRgb8(dir.File("none.png")), InputError);
  CHECK_THROWS_WITH(ReadImageRgb8(dir.File("none.png"), "frame 4"),
                    dir.File("none.png") + ": frame 4: no such image file");
  testing::WriteText(dir.File("bad.png"), "not a png");
  CHECK_THROWS_WITH(ReadImageRgb8(dir.File("bad.png")), Catch::StartsWith(dir.File("bad.png") + ": cannot"));
  CHECK_THROWS_AS(WritePng(dir.File("a.jpg"), testing::FrameImage(0)), InvalidArgument);
  CHECK_THROWS_AS(WritePng(dir.File("a.png"), cv::Mat(2, 2, CV_8UC1)), InvalidArgument);
  CHECK_THROWS_AS(WritePng(dir.File("no/such/dir/a.png"), testing::FrameImage(0)), InputError);
}

TEST_CASE("readable extensions come from OpenImageIO") {
  CHECK(IsReadableImageExtension("a/b.png"));
  CHECK(IsReadableImageExtension("B.TIF"));
  CHECK(IsReadableImageExtension("x.jpg"));
  CHECK_FALSE(IsReadableImageExtension("notes.txt"));
  CHECK_FALSE(IsReadableImageExtension("README"));
}
