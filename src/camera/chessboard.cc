#include "camera/chessboard.h"

#include <algorithm>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "camera/calibration_io.h"
#include "core/error.h"

namespace ellitrack::camera {
namespace {

std::string Fixed(double v, int digits = 2) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

std::vector<cv::Point3f> BoardPoints(const BoardSpec& b) {
  std::vector<cv::Point3f> pts;
  for (int y = 0; y < b.corners_y; ++y) {
    for (int x = 0; x < b.corners_x; ++x) {
      pts.emplace_back(static_cast<float>(x * b.square_m), static_cast<float>(y * b.square_m), 0.0f);
    }
  }
  return pts;
}

}  // namespace

BoardSpec ParseBoard(const std::string& corners, double square_m, const std::string& context) {
  cv::Size s;
  try {
    s = ParseSize(corners, context, "--corners");
  } catch (const InputError&) {
    throw InputError(context, "--corners", "expected inner corners as COLSxROWS (e.g. 4x7), got '" + corners + "'");
  }
  if (s.width < 2 || s.height < 2) throw InputError(context, "--corners", "a board needs at least 2x2 inner corners");
  if (!(square_m > 0.0) || !std::isfinite(square_m)) throw InputError(context, "--square", "square size must be positive (metres)");
  if (square_m > 1.0) {
    throw InputError(context, "--square", "square size " + Fixed(square_m) + " m is implausible: give metres (60 mm = 0.06)");
  }
  return {s.width, s.height, square_m};
}

bool DetectBoard(const cv::Mat& image, const BoardSpec& board, const IntrinsicsOptions& options, ImageReport* report) {
  cv::Mat gray;
  if (image.channels() == 1) {
    gray = image;
  } else {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  }
  const cv::Size pattern(board.corners_x, board.corners_y);
  const double scale = std::min(1.0, options.max_detect_dim / std::max(gray.cols, gray.rows));
  cv::Mat small;
  if (scale < 1.0) {
    cv::resize(gray, small, cv::Size(), scale, scale, cv::INTER_AREA);
  } else {
    small = gray;
  }
  std::vector<cv::Point2f> corners;
  const bool found = cv::findChessboardCornersSB(small, pattern, corners,
                                                 cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE);
  if (!found) {
    report->reason = "board not found (" + std::to_string(board.corners_x) + "x" + std::to_string(board.corners_y) +
                     " inner corners): missing, partly outside the image, or wrong --corners";
    return false;
  }
  // Back to full-resolution pixels (top-left pixel centre at 0 in both), then refine.
  for (auto& c : corners) c = (c + cv::Point2f(0.5f, 0.5f)) / static_cast<float>(scale) - cv::Point2f(0.5f, 0.5f);
  const int win = std::max(2, static_cast<int>(std::round(2.0 / scale)));
  cv::cornerSubPix(gray, corners, cv::Size(win, win), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.01));
  report->corners = corners;
  for (const auto& c : corners) {
    if (c.x < options.border_px || c.y < options.border_px || c.x > gray.cols - 1 - options.border_px ||
        c.y > gray.rows - 1 - options.border_px) {
      report->reason = "board touches the image border (partial view)";
      return false;
    }
  }
  const cv::Scalar sharp = cv::estimateChessboardSharpness(gray, pattern, corners);
  report->edge_width_px = sharp[0];
  double square_px = 0.0;
  for (int y = 0; y < board.corners_y; ++y) {
    for (int x = 0; x + 1 < board.corners_x; ++x) {
      square_px += cv::norm(corners[static_cast<size_t>(y * board.corners_x + x + 1)] -
                            corners[static_cast<size_t>(y * board.corners_x + x)]);
    }
  }
  report->square_px = square_px / (board.corners_y * (board.corners_x - 1));
  if (sharp[2] - sharp[1] < options.min_contrast) {
    report->reason = "low contrast (" + Fixed(sharp[2] - sharp[1], 0) + " grey levels between squares)";
    return false;
  }
  const double blur = sharp[0] / report->square_px;
  if (blur > options.max_edge_fraction) {
    report->reason = "blurred (edges " + Fixed(sharp[0]) + " px wide = " + Fixed(100.0 * blur, 0) +
                     "% of a square, limit " + Fixed(100.0 * options.max_edge_fraction, 0) + "%)";
    return false;
  }
  return true;
}

IntrinsicsResult CalibrateIntrinsics(const std::vector<std::string>& image_paths, const BoardSpec& board,
                                     const std::string& camera_name, const IntrinsicsOptions& options) {
  if (image_paths.empty()) throw InputError("intrinsics", "images", "no images given");
  IntrinsicsResult result;
  cv::Size size;
  for (const std::string& path : image_paths) {
    ImageReport rep;
    rep.path = path;
    const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (image.empty()) {
      rep.reason = "cannot read image";
    } else if (!size.empty() && image.size() != size) {
      rep.reason = "image size " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                   " differs from the first image";
    } else {
      size = image.size();
      rep.used = DetectBoard(image, board, options, &rep);
    }
    result.images.push_back(rep);
  }
  const std::vector<cv::Point3f> object = BoardPoints(board);
  auto calibrate = [&](std::vector<size_t>* used_index) {
    std::vector<std::vector<cv::Point3f>> obj;
    std::vector<std::vector<cv::Point2f>> img;
    used_index->clear();
    for (size_t i = 0; i < result.images.size(); ++i) {
      if (!result.images[i].used) continue;
      obj.push_back(object);
      img.push_back(result.images[i].corners);
      used_index->push_back(i);
    }
    if (img.size() < 3) {
      std::string why;
      for (const auto& r : result.images) {
        if (!r.used) why += "; " + r.path + ": " + r.reason;
      }
      throw InputError(image_paths.front(), "images",
                       "only " + std::to_string(img.size()) + " usable chessboard images, need at least 3" + why);
    }
    cv::Mat k, d;
    std::vector<cv::Mat> rvecs, tvecs;
    cv::Mat std_intr, std_extr, per_view;
    const int flags = options.fix_k3 ? cv::CALIB_FIX_K3 : 0;
    result.rms_px = cv::calibrateCamera(obj, img, size, k, d, rvecs, tvecs, std_intr, std_extr, per_view, flags);
    for (size_t j = 0; j < used_index->size(); ++j) {
      ImageReport& rep = result.images[(*used_index)[j]];
      rep.view_rms_px = per_view.at<double>(static_cast<int>(j));
      cv::Matx33d r;
      cv::Rodrigues(rvecs[j], r);
      rep.tilt_deg = std::acos(std::min(1.0, std::abs(r(2, 2)))) * 180.0 / CV_PI;  // board normal vs optical axis
    }
    Camera& c = result.camera;
    c.name = camera_name;
    c.width = size.width;
    c.height = size.height;
    c.fx = k.at<double>(0, 0);
    c.fy = k.at<double>(1, 1);
    c.cx = k.at<double>(0, 2);
    c.cy = k.at<double>(1, 2);
    for (int i = 0; i < 5; ++i) c.distortion[static_cast<size_t>(i)] = d.at<double>(i);
    for (int i = 0; i < 9; ++i) result.stddev[static_cast<size_t>(i)] = std_intr.at<double>(i);
  };
  std::vector<size_t> used;
  calibrate(&used);
  std::vector<double> rms;
  for (size_t i : used) rms.push_back(result.images[i].view_rms_px);
  std::nth_element(rms.begin(), rms.begin() + static_cast<long>(rms.size() / 2), rms.end());
  const double limit = std::max(1.0, options.outlier_factor * rms[rms.size() / 2]);
  bool dropped = false;
  for (size_t i : used) {
    if (result.images[i].view_rms_px > limit && used.size() > 3) {
      result.images[i].used = false;
      result.images[i].reason = "reprojection outlier (" + Fixed(result.images[i].view_rms_px) + " px rms, limit " +
                                Fixed(limit) + ")";
      dropped = true;
    }
  }
  if (dropped) calibrate(&used);
  // Boards seen only face-on (or turned only in the image plane) leave the
  // focal length undetermined (Zhang's method needs planes that are not
  // parallel): the fit then reports any value, often a huge one.
  double tilt = 0.0;
  for (size_t i : used) tilt = std::max(tilt, result.images[i].tilt_deg);
  if (!(tilt >= kMinBoardTiltDeg))
    throw InputError(image_paths.front(), "images",
                     "the boards are all nearly face-on to the camera (largest tilt " + Fixed(tilt) +
                         " degrees), which does not determine the focal length: add views with the board tilted "
                         "20-45 degrees");
  Validate(result.camera, image_paths.front());
  return result;
}

}  // namespace ellitrack::camera
