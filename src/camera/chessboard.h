// Intrinsic calibration from chessboard images (OpenCV detection +
// calibrateCamera), with a reason for every image that is not used.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/camera.h"

namespace ellitrack::camera {

struct BoardSpec {
  int corners_x = 0;       // inner corners along a row (OpenCV patternSize.width)
  int corners_y = 0;       // inner corners along a column
  double square_m = 0.0;   // square side, metres
};
// Parses "4x7" into inner corners; throws InputError(context, field, ...).
BoardSpec ParseBoard(const std::string& corners, double square_m, const std::string& context);

struct IntrinsicsOptions {
  double max_detect_dim = 1000.0;  // detection runs on images downscaled to this size (px), then
                                   // corners are refined on the full image
  // Blur limit: mean edge rise width (estimateChessboardSharpness) as a
  // fraction of the square side in the image. Sharp frames of the demo give
  // 0.035-0.06 (soft phone video); motion blur gives 0.2 and more.
  double max_edge_fraction = 0.15;
  int border_px = 3;               // corners closer than this to the border: board partly outside
  double min_contrast = 40.0;      // grey levels between black and white squares
  bool fix_k3 = true;              // estimate k1, k2, p1, p2 only (few images rarely determine k3)
  double outlier_factor = 3.0;     // views with rms > factor * median (and > 1 px) are dropped once
};

struct ImageReport {
  std::string path;
  bool used = false;
  std::string reason;     // why not used; empty when used
  double edge_width_px = 0.0;  // mean edge rise width (estimateChessboardSharpness), pixels
  double square_px = 0.0;      // mean square side in the image, pixels
  double view_rms_px = 0.0;  // after calibration, for used images
  double tilt_deg = 0.0;     // after calibration, for used images: the board's normal vs the optical axis
  std::vector<cv::Point2f> corners;
};

struct IntrinsicsResult {
  Camera camera;  // intrinsics; pose = identity
  double rms_px = 0.0;
  // One standard deviation (calibrateCamera's estimate) of fx, fy, cx, cy
  // (pixels) and k1, k2, p1, p2, k3.
  std::array<double, 9> stddev{};
  std::vector<ImageReport> images;
};

// CalibrateIntrinsics needs one used view with the board's normal at least
// this far from the optical axis (degrees): boards seen face-on only do not
// determine the focal length.
inline constexpr double kMinBoardTiltDeg = 10.0;

// All images must have the same size. Throws InputError (naming the first
// image) when fewer than 3 images are usable, listing their reasons, or when
// no used view has the board tilted kMinBoardTiltDeg or more.
IntrinsicsResult CalibrateIntrinsics(const std::vector<std::string>& image_paths, const BoardSpec& board,
                                     const std::string& camera_name, const IntrinsicsOptions& options = {});

// Detects the board in one image (grey or colour); fills corners, reason
// and edge width of `report`. Returns true when the image is usable.
bool DetectBoard(const cv::Mat& image, const BoardSpec& board, const IntrinsicsOptions& options, ImageReport* report);

}  // namespace ellitrack::camera
