#include "io/frame_source.h"

#include <catch2/catch.hpp>

#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "io/image_file.h"
#include "io/image_sequence.h"
#include "io/video_source.h"
#include "io_test_util.h"

using namespace ellitrack;
using namespace ellitrack::io;

TEST_CASE("OpenFrameSource picks directory, pattern or video") {
  testing::TempDir dir;
  std::filesystem::create_directories(dir.File("seq"));
  for (int k = 1; k <= 3; ++k) WritePng(dir.File("seq/" + std::to_string(k).append(".png")), testing::FrameImage(k));
  auto from_dir = OpenFrameSource(dir.File("seq"));
  CHECK(dynamic_cast<ImageSequenceSource*>(from_dir.get()));
  CHECK(from_dir->frame_count() == 3);
  auto from_pattern = OpenFrameSource(dir.File("seq/%d.png"), {.first_index = 2});
  CHECK(from_pattern->frame_count() == 2);
  CHECK(cv::norm(from_pattern->Read(0), testing::FrameImage(2), cv::NORM_INF) == 0);

  cv::VideoWriter writer(dir.File("v.avi"), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0,
                         cv::Size(16, 8));
  REQUIRE(writer.isOpened());
  for (int k = 0; k < 3; ++k) writer.write(cv::Mat(8, 16, CV_8UC3, cv::Scalar(k * 50, 0, 0)));
  writer.release();
  auto video = OpenFrameSource(dir.File("v.avi"));
  CHECK(dynamic_cast<VideoSource*>(video.get()));
  CHECK(video->fps() == Approx(30.0));
  CHECK(video->frame_count() == 3);

  CHECK_THROWS_WITH(OpenFrameSource(dir.File("seq/%s.png")), Catch::Contains("only %d"));
  CHECK_THROWS_WITH(OpenFrameSource(dir.File("absent.avi")), Catch::Contains("no such video file"));
  CHECK_THROWS_AS(OpenFrameSource(""), InputError);
  CHECK_THROWS_WITH(OpenFrameSource(dir.File("seq/1.png")), Catch::Contains("1.png: a single image, not a sequence"));
}

TEST_CASE("frame ranges are half-open A:B") {
  CHECK(ParseFrameRange("2:5", 10).begin == 2);
  CHECK(ParseFrameRange("2:5", 10).end == 5);
  CHECK(ParseFrameRange("2:5", 10).count() == 3);
  CHECK(ParseFrameRange("3:", 10).end == 10);
  CHECK(ParseFrameRange(":4", 10).begin == 0);
  CHECK(ParseFrameRange(":", 10).count() == 10);
  CHECK(ParseFrameRange("7", 10).count() == 1);
  CHECK(ParseFrameRange("0:10", 10).count() == 10);
  CHECK_THROWS_WITH(ParseFrameRange("0:11", 10), Catch::Contains("ends after the last frame"));
  CHECK_THROWS_WITH(ParseFrameRange("5:5", 10), Catch::Contains("is empty"));
  CHECK_THROWS_WITH(ParseFrameRange("a:5", 10), Catch::Contains("'a' is not a non-negative integer"));
  CHECK_THROWS_WITH(ParseFrameRange("-1:5", 10), Catch::Contains("not a non-negative integer"));
  CHECK_THROWS_AS(ParseFrameRange("1:2:3", 10), InvalidArgument);
  CHECK_THROWS_AS(ParseFrameRange("", 10), InvalidArgument);
}

TEST_CASE("calibration size mismatch names camera and both sizes") {
  testing::TempDir dir;
  WritePng(dir.File("0.png"), testing::FrameImage(0, 8, 6));
  auto source = OpenFrameSource(dir.File("%d.png"));
  CHECK_NOTHROW(CheckCalibrationSize(*source, "cam1", 8, 6));
  CHECK_THROWS_WITH(CheckCalibrationSize(*source, "cam1", 768, 576),
                    dir.File("%d.png") + ": camera cam1: images are 8x6 but the calibration is for 768x576");
}
