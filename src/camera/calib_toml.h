// The Pose2Sim / Anipose `Calib.toml` calibration file (native format).
//
// One table per camera (any key; `[metadata]` is ignored):
//   name        = "cam01"
//   size        = [width, height]              pixels
//   matrix      = [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]   pixels
//   distortions = [k1, k2, p1, p2] or [k1, k2, p1, p2, k3]  (OpenCV)
//   rotation    = [rx, ry, rz]     Rodrigues vector of R in cam_from_world, radians
//   translation = [tx, ty, tz]     t of cam_from_world, metres
//   fisheye     = false            (true is rejected)
// Any other key in a camera table is refused (a misspelt key is not ignored).
// Pixel convention: OpenCV's, centre of the top-left pixel at (0,0) — what
// Pose2Sim and Anipose use, so no conversion happens.
#pragma once

#include <string>

#include "camera/camera.h"

namespace ellitrack::camera {

// Cameras come back in table-key order (toml++ keeps tables sorted).
// Throws InputError("<path>", "<table>.<field>", ...) for syntax errors,
// missing or malformed fields, skew, fisheye, or invalid cameras.
CameraSet ReadCalibToml(const std::string& path);
// Writes one table per camera, keyed by name, plus `[metadata]`.
void WriteCalibToml(const std::string& path, const CameraSet& cameras);

}  // namespace ellitrack::camera
