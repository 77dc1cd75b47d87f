// The camera model shared by the tracker and `ellitrack-calibrate`.
//
// Conventions (fixed for the whole project):
//   * Pixel convention: the CENTRE of the top-left pixel is at (0, 0) (OpenCV's);
//     u grows to the right, v grows downwards; pixel (i, j) covers
//     [i - 1/2, i + 1/2] x [j - 1/2, j + 1/2]. Every function here, and every
//     file reader/writer in src/camera, uses it; formats with another origin
//     (the DLT CSV: bottom-left) are converted at the file boundary.
//   * Camera frame: OpenCV's (x right, y down, z forward along the optical axis).
//   * cam_from_world: x_cam = R x_world + t, in metres.
//   * Intrinsics in pixels: K = [fx 0 cx; 0 fy cy; 0 0 1] (no skew).
//   * Distortion: OpenCV's 5-parameter model (k1, k2, p1, p2, k3), applied to
//     normalised coordinates (x/z, y/z) before K; dimensionless.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/rigid3.h"

namespace ellitrack::camera {

struct Camera {
  std::string name;
  int width = 0;   // image size in pixels
  int height = 0;
  double fx = 0.0, fy = 0.0;  // focal lengths, pixels
  double cx = 0.0, cy = 0.0;  // principal point, pixels (top-left pixel centre = 0)
  std::array<double, 5> distortion{};  // k1, k2, p1, p2, k3 (OpenCV order)
  Rigid3 cam_from_world;               // metres

  glm::dmat3 K() const;
  // Camera centre in world coordinates, metres: C = -R^T t.
  glm::dvec3 Centre() const;
  bool HasDistortion() const;
};

// Centres of the image's four corner pixels: (0, 0), (w - 1, 0), (0, h - 1),
// (w - 1, h - 1).
std::array<glm::dvec2, 4> CornerPixels(const Camera& camera);

// True when the radial distortion r -> r (1 + k1 r^2 + k2 r^4 + k3 r^6) is
// increasing out to the farthest image corner, i.e. the model does not fold
// the image back on itself (a symptom of an over-fitted calibration).
bool DistortionMonotonic(const Camera& camera);

// A set of cameras, in file order. Names are unique (checked by ValidateSet).
using CameraSet = std::vector<Camera>;

// Largest |translation| (= camera centre distance, metres) Validate accepts.
inline constexpr double kMaxCameraDistanceM = 1e6;
// Throws InputError(file, "<camera name>.<field>", why) when a camera is not
// usable: non-finite values, non-positive size, a focal length below 1 px,
// a rotation that is not orthonormal with det +1, a camera farther than
// kMaxCameraDistanceM from the origin, an empty name.
void Validate(const Camera& camera, const std::string& file);
// Validate() every camera, and that the set is non-empty with unique names.
void ValidateSet(const CameraSet& cameras, const std::string& file);

// Index of the camera named `name`, or throws InputError(file, field, ...);
// `field` says where the name came from (a key, or an option such as "--image").
size_t FindCamera(const CameraSet& cameras, const std::string& name, const std::string& file,
                  const std::string& field = "name");

// Projects a world point (metres) to distorted pixel coordinates. Returns
// nullopt for points on or behind the camera plane (z_cam <= 0).
std::optional<glm::dvec2> Project(const Camera& camera, const glm::dvec3& x_world);
// Largest undistorted normalised radius |(x/z, y/z)| of the rays the image's
// four corner pixels record: the lens's field of view. The distortion model
// holds inside it only; beyond it a strong lens's polynomial can fold back
// and Project() puts a point the camera cannot see inside the image.
double FieldOfViewRadius(const Camera& camera);
// Project(), but nullopt also for a point outside the field of view
// (normalised radius above FieldOfViewRadius by more than 1e-9 relative).
std::optional<glm::dvec2> ProjectSeen(const Camera& camera, const glm::dvec3& x_world);
// Projects many points with cv::projectPoints; points behind the camera are
// projected too (the caller checks depth where it matters).
std::vector<cv::Point2d> ProjectAll(const Camera& camera, const std::vector<cv::Point3d>& x_world);

// Undistorted normalised coordinates (x/z, y/z) of a distorted pixel
// (OpenCV's iterative undistortPoints, run until the point reprojects within
// 1e-9 px).
glm::dvec2 NormalisedFromPixel(const Camera& camera, const glm::dvec2& pixel);
// The same for every pixel centre of the image: CV_64FC2, height x width,
// element (v, u) = (x/z, y/z) of the ray that pixel (u, v) records. What a
// renderer of distorted images casts (synth/target_render.h).
cv::Mat NormalisedCoordinateMap(const Camera& camera);

// Ray through a distorted pixel: origin = camera centre, unit direction, both
// in world coordinates (metres).
struct Ray {
  glm::dvec3 origin;
  glm::dvec3 direction;
};
Ray BackProject(const Camera& camera, const glm::dvec2& pixel);

// The camera the tracker renders with: same K, pose and size, zero distortion.
// Its images are the ones produced by UndistortImage / the maps below.
Camera UndistortedPinhole(const Camera& camera);

// Maps for cv::remap turning a distorted image of `camera` into the image of
// UndistortedPinhole(camera). map_x / map_y: CV_32FC1, height x width.
// The images are resampled with kUndistortInterpolation (bicubic): it keeps
// edges sharper than bilinear, which the tracker's score sees (the truth of
// the lenses demo scores lower in all 11 frames than through a bilinear
// undistortion; Lanczos in between; docs/track.md, session 22).
inline constexpr int kUndistortInterpolation = cv::INTER_CUBIC;
struct UndistortionMaps {
  cv::Mat map_x;
  cv::Mat map_y;
};
UndistortionMaps MakeUndistortionMaps(const Camera& camera);
cv::Mat UndistortImage(const Camera& camera, const cv::Mat& image);

// Conversions between GLM (column-major) and OpenCV (row-major) types.
cv::Matx33d ToCv(const glm::dmat3& m);
glm::dmat3 FromCv(const cv::Matx33d& m);
cv::Mat CameraMatrixCv(const Camera& camera);  // 3x3 CV_64F
cv::Mat DistortionCv(const Camera& camera);    // 1x5 CV_64F
// Rodrigues vector (axis * angle, radians) <-> rotation matrix.
glm::dmat3 RotationFromRodrigues(const glm::dvec3& rvec);
glm::dvec3 RodriguesFromRotation(const glm::dmat3& rotation);
// max |(R^T R - I)_ij|: 0 for an orthonormal matrix.
double OrthonormalityError(const glm::dmat3& r);
// Nearest rotation matrix (SVD, det +1) to a 3x3 matrix.
glm::dmat3 NearestRotation(const glm::dmat3& m);
// Angle of the rotation a^T b, degrees.
double RotationAngleDeg(const glm::dmat3& a, const glm::dmat3& b);

}  // namespace ellitrack::camera
