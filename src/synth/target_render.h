// The synthetic-truth renderer: a plain C++ CPU ray caster of the target
// body's capsules (not the engine: this generates the "video").
//
// Per pixel (u, v) (centre of the top-left pixel at (0, 0)) the ray from the
// camera centre through the pixel, x(s) = C + s * R^T (x_n, y_n, 1) with s
// the camera depth in metres and (x_n, y_n) = ((u - cx) / fx, (v - cy) / fy)
// for a pinhole, or the pixel's entry of a normalised-coordinate map for a
// lens with distortion (camera::NormalisedCoordinateMap), is intersected with
// every capsule whose pinhole image bounding box holds the ray's pinhole
// position (fx x_n + cx, fy y_n + cy) (the union of the exact ellipse boxes
// of its two end ellipsoids, engine::ProjectEllipsoid);
// the nearest hit is shaded with the engine's lighting formula
// (engine::kernel::ShadeAt: ambient + Lambert point / spot lights with
// penumbra, no attenuation) and rounded to 8 bits as the engine does; other
// pixels show the background. A capsule that contains the camera or reaches
// behind the engine's near plane is not drawn (as the engine's ellipsoids).
//
// Images: cv::Mat CV_8UC3, RGB order (the engine's); rows run over all
// threads (core/parallel.h).
#pragma once

#include <span>

#include <opencv2/core.hpp>

#include "engine/types.h"
#include "synth/capsule.h"

namespace ellitrack::synth {

// `view`: the camera's pinhole (K, pose, size; for a lens with distortion
// its undistorted pinhole). `background`: RGB8 of the view's size, or empty
// for black. `segment_mask` (optional): CV_8UC1 segment id of the nearest
// capsule, 255 where none. `normalised`: empty for a pinhole image, else
// CV_64FC2 of the view's size, the ray of every pixel as undistorted
// normalised coordinates (x/z, y/z): the image is then the distorted one
// that camera records. Throws InvalidArgument for a background or map of the
// wrong size or type.
cv::Mat RenderTarget(std::span<const Capsule> capsules, const engine::View& view, const engine::Lighting& lighting,
                     const cv::Mat& background, cv::Mat* segment_mask = nullptr, const cv::Mat& normalised = cv::Mat());

}  // namespace ellitrack::synth
