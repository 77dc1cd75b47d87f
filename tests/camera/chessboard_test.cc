#include "camera/chessboard.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "camera/qualisys.h"
#include "common/temp_dir.h"
#include "core/error.h"
#include "shared_dir.h"

using namespace ellitrack;
using namespace ellitrack::camera;

namespace {
// A 5 x 8 square board (4 x 7 inner corners), 40 px squares, seen under a
// mild perspective in a 640 x 480 image.
cv::Mat SyntheticBoard() {
  cv::Mat board(8 * 40 + 80, 5 * 40 + 80, CV_8UC1, cv::Scalar(255));
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 5; ++x) {
      if ((x + y) % 2 == 0) cv::rectangle(board, cv::Rect(40 + 40 * x, 40 + 40 * y, 40, 40), cv::Scalar(0), cv::FILLED);
    }
  }
  const std::vector<cv::Point2f> from = {{0, 0}, {280, 0}, {280, 400}, {0, 400}};
  const std::vector<cv::Point2f> to = {{200, 40}, {430, 60}, {450, 440}, {180, 420}};
  cv::Mat image;
  cv::warpPerspective(board, image, cv::getPerspectiveTransform(from, to), cv::Size(640, 480), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(128));
  return image;
}
}  // namespace

TEST_CASE("Board detection accepts a sharp board and says why it rejects others") {
  const BoardSpec board = ParseBoard("4x7", 0.06, "test");
  const cv::Mat sharp = SyntheticBoard();
  ImageReport ok;
  REQUIRE(DetectBoard(sharp, board, {}, &ok));
  CHECK(ok.corners.size() == 28);
  CHECK(ok.square_px > 30.0);

  // Edge width / square: ~0.05 sharp, 0.085 at sigma 1 (kept), 0.29 at sigma 4 (rejected).
  cv::Mat soft, blurred;
  cv::GaussianBlur(sharp, soft, cv::Size(0, 0), 1.0);
  ImageReport s;
  CHECK(DetectBoard(soft, board, {}, &s));
  cv::GaussianBlur(sharp, blurred, cv::Size(0, 0), 4.0);
  ImageReport b;
  CHECK_FALSE(DetectBoard(blurred, board, {}, &b));
  CHECK_THAT(b.reason, Catch::Contains("blurred"));
  CHECK(b.corners.size() == 28);  // found, but too blurred to trust

  cv::Mat cut = sharp.clone();
  cut(cv::Rect(0, 0, 640, 200)).setTo(cv::Scalar(128));  // top of the board hidden
  ImageReport c;
  CHECK_FALSE(DetectBoard(cut, board, {}, &c));
  CHECK_THAT(c.reason, Catch::Contains("not found"));

  ImageReport w;
  CHECK_FALSE(DetectBoard(sharp, ParseBoard("5x7", 0.06, "test"), {}, &w));
  CHECK_THROWS_WITH(ParseBoard("4x7", 60.0, "cli"), Catch::Contains("give metres"));
  CHECK_THROWS_WITH(ParseBoard("4-7", 0.06, "cli"), "cli: --corners: expected inner corners as COLSxROWS (e.g. 4x7), got '4-7'");
}

TEST_CASE("Demo checkerboards of cam01 agree with the Qualisys intrinsics") {
  namespace fs = std::filesystem;
  const fs::path calib = testing::DemoCalibrationDir();
  REQUIRE(fs::exists(calib / "Calib.qca.txt"));
  std::vector<std::string> images;
  for (const auto& e : fs::directory_iterator(calib / "intrinsics/int_cam01_img")) {
    if (e.path().extension() == ".jpg") images.push_back(e.path().string());
  }
  std::sort(images.begin(), images.end());
  REQUIRE(images.size() == 7);
  const IntrinsicsResult r = CalibrateIntrinsics(images, ParseBoard("4x7", 0.06, "test"), "cam01");
  const Camera qca = ReadQualisys((calib / "Calib.qca.txt").string())[0];
  INFO("checkerboard: f " << r.camera.fx << " " << r.camera.fy << " c " << r.camera.cx << " " << r.camera.cy << " k1 "
                          << r.camera.distortion[0] << " k2 " << r.camera.distortion[1] << " rms " << r.rms_px);
  CHECK(r.rms_px < 1.5);
  CHECK(r.camera.width == 1088);
  CHECK(r.camera.height == 1920);
  CHECK(std::abs(r.camera.fx - qca.fx) / qca.fx < 0.03);
  CHECK(std::abs(r.camera.cx - qca.cx) < 60.0);
  CHECK(std::abs(r.camera.cy - qca.cy) < 60.0);
  // The distortion decides how QTM's coefficients are scaled: the board's
  // radial distortion at the image corner matches QTM's coefficients used as
  // they are, not divided by 64 (which would be nearly distortion-free).
  auto corner_shift = [](const Camera& c) {
    const double x = (0 - c.cx) / c.fx, y = (0 - c.cy) / c.fy, r2 = x * x + y * y;
    return std::abs(c.distortion[0] * r2 + c.distortion[1] * r2 * r2) * std::sqrt(r2) * c.fx;  // pixels
  };
  Camera qca64 = qca;
  for (double& d : qca64.distortion) d /= 64.0;
  const double board = corner_shift(r.camera), as_is = corner_shift(qca), over64 = corner_shift(qca64);
  INFO("radial shift at the image corner: board " << board << " px, QTM as is " << as_is << " px, QTM/64 " << over64);
  CHECK(std::abs(board - as_is) < std::abs(board - over64));
  CHECK(r.camera.distortion[0] < 0.0);
}

TEST_CASE("Boards seen only face-on do not determine the focal length: refused, not fitted") {
  // A flat board turned only in the image plane, three times: every view is
  // the same plane, parallel to the image (Zhang's method needs tilts).
  ellitrack::test_support::TempDir dir;
  cv::Mat board(8 * 40 + 80, 5 * 40 + 80, CV_8UC1, cv::Scalar(255));
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 5; ++x)
      if ((x + y) % 2 == 0) cv::rectangle(board, cv::Rect(40 + 40 * x, 40 + 40 * y, 40, 40), cv::Scalar(0), cv::FILLED);
  std::vector<std::string> paths;
  for (double angle : {0.0, 5.0, -7.0}) {
    cv::Mat placed(480, 640, CV_8UC1, cv::Scalar(255)), turned;
    board.copyTo(placed(cv::Rect(180, 40, board.cols, board.rows)));
    cv::warpAffine(placed, turned, cv::getRotationMatrix2D({320.f, 240.f}, angle, 1.0), placed.size(), cv::INTER_LINEAR,
                   cv::BORDER_CONSTANT, cv::Scalar(255));
    std::string name = "b";  // (not "b" + std::to_string(...): GCC 12's -Wrestrict false positive at -O3)
    name += std::to_string(paths.size());
    paths.push_back(dir.File(name + ".png"));
    REQUIRE(cv::imwrite(paths.back(), turned));
  }
  CHECK_THROWS_WITH(CalibrateIntrinsics(paths, ParseBoard("4x7", 0.04, "test"), "cam"),
                    Catch::Contains("b0.png: images: the boards are all nearly face-on"));
}
