#include "camera/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace ellitrack::camera {

glm::dmat3 Camera::K() const {
  glm::dmat3 k(1.0);
  k[0][0] = fx;  // glm: k[column][row]
  k[1][1] = fy;
  k[2][0] = cx;
  k[2][1] = cy;
  return k;
}

glm::dvec3 Camera::Centre() const {
  return -(glm::transpose(cam_from_world.rotation) * cam_from_world.translation);
}

bool Camera::HasDistortion() const {
  for (double d : distortion) {
    if (d != 0.0) return true;
  }
  return false;
}

std::array<glm::dvec2, 4> CornerPixels(const Camera& c) {
  return {glm::dvec2(0, 0), glm::dvec2(c.width - 1, 0), glm::dvec2(0, c.height - 1),
          glm::dvec2(c.width - 1, c.height - 1)};
}

bool DistortionMonotonic(const Camera& c) {
  double r_max = 0.0;
  for (const glm::dvec2& p : CornerPixels(c))
    r_max = std::max(r_max, std::hypot((p.x - c.cx) / c.fx, (p.y - c.cy) / c.fy));
  const double k1 = c.distortion[0], k2 = c.distortion[1], k3 = c.distortion[4];
  for (int i = 0; i <= 200; ++i) {
    const double r2 = std::pow(r_max * i / 200.0, 2);
    if (1.0 + r2 * (3.0 * k1 + r2 * (5.0 * k2 + r2 * 7.0 * k3)) <= 0.0) return false;
  }
  return true;
}

void Validate(const Camera& c, const std::string& file) {
  const std::string who = c.name.empty() ? std::string("camera") : c.name;
  if (c.name.empty()) throw InputError(file, "name", "camera has an empty name");
  if (c.width <= 0 || c.height <= 0) {
    throw InputError(file, who + ".size", "image size must be positive, got " +
                                              std::to_string(c.width) + "x" + std::to_string(c.height));
  }
  const double intr[] = {c.fx, c.fy, c.cx, c.cy};
  for (double v : intr) {
    if (!std::isfinite(v)) throw InputError(file, who + ".matrix", "non-finite intrinsic value");
  }
  if (c.fx <= 0.0 || c.fy <= 0.0) throw InputError(file, who + ".matrix", "focal lengths must be positive");
  if (c.fx < 1.0 || c.fy < 1.0)  // e.g. a matrix in normalised units, or a unit slip
    throw InputError(file, who + ".matrix",
                     "focal lengths below 1 pixel (fx " + std::to_string(c.fx) + ", fy " + std::to_string(c.fy) +
                         "): the camera matrix must be in pixels");
  for (double d : c.distortion) {
    if (!std::isfinite(d)) throw InputError(file, who + ".distortions", "non-finite distortion coefficient");
  }
  const glm::dmat3& r = c.cam_from_world.rotation;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (!std::isfinite(r[i][j])) throw InputError(file, who + ".rotation", "non-finite rotation");
    }
    if (!std::isfinite(c.cam_from_world.translation[i])) {
      throw InputError(file, who + ".translation", "non-finite translation");
    }
  }
  if (OrthonormalityError(r) > 1e-6 || glm::determinant(r) < 0.0) {
    throw InputError(file, who + ".rotation", "not a rotation (orthonormal, det +1)");
  }
  // Metres: a camera 1000 km from the origin is a unit slip (mm, um) or garbage.
  if (!(glm::length(c.cam_from_world.translation) <= kMaxCameraDistanceM))
    throw InputError(file, who + ".translation",
                     "the camera is more than 1000 km from the world origin: translations must be in metres");
}

void ValidateSet(const CameraSet& cameras, const std::string& file) {
  if (cameras.empty()) throw InputError(file, "", "no cameras");
  std::set<std::string> names;
  for (const Camera& c : cameras) {
    Validate(c, file);
    if (!names.insert(c.name).second) throw InputError(file, c.name, "camera name appears twice");
  }
}

size_t FindCamera(const CameraSet& cameras, const std::string& name, const std::string& file,
                  const std::string& field) {
  for (size_t i = 0; i < cameras.size(); ++i) {
    if (cameras[i].name == name) return i;
  }
  std::string known;
  for (const Camera& c : cameras) known += (known.empty() ? "" : ", ") + c.name;
  throw InputError(file, field, "no camera named '" + name + "' (cameras: " + known + ")");
}

cv::Matx33d ToCv(const glm::dmat3& m) {
  cv::Matx33d out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out(r, c) = m[c][r];
  }
  return out;
}

glm::dmat3 FromCv(const cv::Matx33d& m) {
  glm::dmat3 out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[c][r] = m(r, c);
  }
  return out;
}

cv::Mat CameraMatrixCv(const Camera& camera) { return cv::Mat(ToCv(camera.K())).clone(); }

cv::Mat DistortionCv(const Camera& camera) {
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = camera.distortion[static_cast<size_t>(i)];
  return d;
}

glm::dmat3 RotationFromRodrigues(const glm::dvec3& rvec) {
  cv::Matx33d r;
  cv::Rodrigues(cv::Vec3d(rvec.x, rvec.y, rvec.z), r);
  return FromCv(r);
}

glm::dvec3 RodriguesFromRotation(const glm::dmat3& rotation) {
  cv::Vec3d r;
  cv::Rodrigues(ToCv(rotation), r);
  return {r[0], r[1], r[2]};
}

double OrthonormalityError(const glm::dmat3& r) {
  const glm::dmat3 rtr = glm::transpose(r) * r;
  double worst = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(rtr[i][j] - (i == j ? 1.0 : 0.0)));
  }
  return worst;
}

glm::dmat3 NearestRotation(const glm::dmat3& m) {
  cv::SVD svd(cv::Mat(ToCv(m)), cv::SVD::FULL_UV);
  cv::Mat r = svd.u * svd.vt;
  if (cv::determinant(r) < 0.0) {
    cv::Mat d = cv::Mat::eye(3, 3, CV_64F);
    d.at<double>(2, 2) = -1.0;
    r = svd.u * d * svd.vt;
  }
  return FromCv(cv::Matx33d(r));
}

double RotationAngleDeg(const glm::dmat3& a, const glm::dmat3& b) {
  // atan2 of sin and cos of the angle stays accurate near 0 (acos does not).
  const glm::dmat3 d = glm::transpose(a) * b;
  const glm::dvec3 axis_sin(d[1][2] - d[2][1], d[2][0] - d[0][2], d[0][1] - d[1][0]);  // 2 sin(angle) * axis
  const double cos_angle = (d[0][0] + d[1][1] + d[2][2] - 1.0) / 2.0;
  return std::atan2(glm::length(axis_sin) / 2.0, cos_angle) * 180.0 / std::numbers::pi;
}

std::optional<glm::dvec2> Project(const Camera& camera, const glm::dvec3& x_world) {
  const glm::dvec3 x = camera.cam_from_world * x_world;
  if (!(x.z > 0.0)) return std::nullopt;
  const double a = x.x / x.z, b = x.y / x.z;
  const auto& d = camera.distortion;  // k1, k2, p1, p2, k3
  const double r2 = a * a + b * b;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double xd = a * radial + 2.0 * d[2] * a * b + d[3] * (r2 + 2.0 * a * a);
  const double yd = b * radial + d[2] * (r2 + 2.0 * b * b) + 2.0 * d[3] * a * b;
  return glm::dvec2(camera.fx * xd + camera.cx, camera.fy * yd + camera.cy);
}

double FieldOfViewRadius(const Camera& camera) {
  double r = 0.0;
  for (const glm::dvec2& corner : CornerPixels(camera))
    r = std::max(r, glm::length(NormalisedFromPixel(camera, corner)));
  return r;
}

std::optional<glm::dvec2> ProjectSeen(const Camera& camera, const glm::dvec3& x_world) {
  const glm::dvec3 x = camera.cam_from_world * x_world;
  if (!(x.z > 0.0)) return std::nullopt;
  if (camera.HasDistortion() && std::hypot(x.x / x.z, x.y / x.z) > FieldOfViewRadius(camera) * (1.0 + 1e-9))
    return std::nullopt;
  return Project(camera, x_world);
}

std::vector<cv::Point2d> ProjectAll(const Camera& camera, const std::vector<cv::Point3d>& x_world) {
  std::vector<cv::Point2d> out;
  if (x_world.empty()) return out;
  const glm::dvec3 rvec = RodriguesFromRotation(camera.cam_from_world.rotation);
  const glm::dvec3& t = camera.cam_from_world.translation;
  cv::projectPoints(x_world, cv::Vec3d(rvec.x, rvec.y, rvec.z), cv::Vec3d(t.x, t.y, t.z),
                    CameraMatrixCv(camera), DistortionCv(camera), out);
  return out;
}

namespace {

// OpenCV's iterative undistortion run until the point reprojects within
// 1e-9 px (its default stops after 5 iterations, which leaves up to a few
// hundredths of a pixel near the corners of a wide-angle lens).
std::vector<cv::Point2d> NormalisedFromPixels(const Camera& camera, const std::vector<cv::Point2d>& pixels) {
  std::vector<cv::Point2d> out;
  if (pixels.empty()) return out;
  cv::undistortPoints(pixels, out, CameraMatrixCv(camera), DistortionCv(camera), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-9));
  return out;
}

}  // namespace

glm::dvec2 NormalisedFromPixel(const Camera& camera, const glm::dvec2& pixel) {
  const std::vector<cv::Point2d> out = NormalisedFromPixels(camera, {{pixel.x, pixel.y}});
  return {out[0].x, out[0].y};
}

cv::Mat NormalisedCoordinateMap(const Camera& camera) {
  std::vector<cv::Point2d> pixels;
  pixels.reserve(static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height));
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) pixels.emplace_back(u, v);
  const std::vector<cv::Point2d> normalised = NormalisedFromPixels(camera, pixels);
  cv::Mat map(camera.height, camera.width, CV_64FC2);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const cv::Point2d& n = normalised[static_cast<std::size_t>(v) * static_cast<std::size_t>(camera.width) +
                                        static_cast<std::size_t>(u)];
      map.at<cv::Vec2d>(v, u) = cv::Vec2d(n.x, n.y);
    }
  return map;
}

Ray BackProject(const Camera& camera, const glm::dvec2& pixel) {
  const glm::dvec2 n = NormalisedFromPixel(camera, pixel);
  const glm::dvec3 dir_cam = glm::normalize(glm::dvec3(n, 1.0));
  return {camera.Centre(), glm::transpose(camera.cam_from_world.rotation) * dir_cam};
}

Camera UndistortedPinhole(const Camera& camera) {
  Camera out = camera;
  out.distortion = {};
  return out;
}

UndistortionMaps MakeUndistortionMaps(const Camera& camera) {
  UndistortionMaps maps;
  const cv::Mat k = CameraMatrixCv(camera);
  cv::initUndistortRectifyMap(k, DistortionCv(camera), cv::Mat(), k, cv::Size(camera.width, camera.height),
                              CV_32FC1, maps.map_x, maps.map_y);
  return maps;
}

cv::Mat UndistortImage(const Camera& camera, const cv::Mat& image) {
  if (image.cols != camera.width || image.rows != camera.height) {
    throw InvalidArgument("UndistortImage: image is " + std::to_string(image.cols) + "x" +
                          std::to_string(image.rows) + " but camera '" + camera.name + "' is " +
                          std::to_string(camera.width) + "x" + std::to_string(camera.height));
  }
  const UndistortionMaps maps = MakeUndistortionMaps(camera);
  cv::Mat out;
  cv::remap(image, out, maps.map_x, maps.map_y, kUndistortInterpolation, cv::BORDER_CONSTANT);
  return out;
}

}  // namespace ellitrack::camera
