// Control points (`name,X,Y,Z`, metres) and digitised image points
// (`name,u,v`, pixels in the project convention: centre of the top-left pixel
// at (0,0), v down) as CSV files. A first row with no number among its value
// columns is a header: they must be X,Y,Z or u,v (or x,y) in that order (any
// case), else InputError naming the column (a swapped u,v would be read by
// position, silently wrong).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ellitrack::camera {

struct ControlPoint {
  std::string name;
  cv::Point3d xyz;  // metres, world frame
};
struct ImagePoint {
  std::string name;
  cv::Point2d uv;  // pixels
};

// Throw InputError naming the file and line for malformed rows, NaN,
// duplicate or empty names.
std::vector<ControlPoint> ReadControlPoints(const std::string& path);
std::vector<ImagePoint> ReadImagePoints(const std::string& path);
void WriteControlPoints(const std::string& path, const std::vector<ControlPoint>& points);
void WriteImagePoints(const std::string& path, const std::vector<ImagePoint>& points);

// Image points paired with their control points, in image-file order.
struct Correspondences {
  std::vector<std::string> names;
  std::vector<cv::Point3d> world;
  std::vector<cv::Point2d> pixels;
};
// Every image point name must be a control point name (else InputError naming
// `image_file` and the unknown name). Control points without an image point
// are simply not seen by this camera.
Correspondences Match(const std::vector<ControlPoint>& control, const std::vector<ImagePoint>& image,
                      const std::string& image_file);

}  // namespace ellitrack::camera
