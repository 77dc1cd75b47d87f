#include "synth/target_render.h"

#include <algorithm>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"
#include "engine/batch_prep.h"
#include "engine/pixel_kernel.h"

namespace ellitrack::synth {

namespace {

struct Box {
  int u0, v0, u1, v1;  // inclusive pixel bounds, clipped to the image
};

// The capsule's image bounding box, or nullopt when it is not drawn.
std::optional<Box> ImageBox(const Capsule& c, const engine::View& view) {
  Box box{view.width, view.height, -1, -1};
  for (const Ellipsoid& e : EndEllipsoids(c)) {
    engine::ProjectedRecord record;
    int bb[4];
    if (!engine::ProjectEllipsoid(e, view, record, bb)) return std::nullopt;
    box.u0 = std::min(box.u0, bb[0]), box.v0 = std::min(box.v0, bb[1]);
    box.u1 = std::max(box.u1, bb[2]), box.v1 = std::max(box.v1, bb[3]);
  }
  box.u0 = std::max(box.u0, 0), box.v0 = std::max(box.v0, 0);
  box.u1 = std::min(box.u1, view.width - 1), box.v1 = std::min(box.v1, view.height - 1);
  if (box.u0 > box.u1 || box.v0 > box.v1) return std::nullopt;
  return box;
}

}  // namespace

cv::Mat RenderTarget(std::span<const Capsule> capsules, const engine::View& view, const engine::Lighting& lighting,
                     const cv::Mat& background, cv::Mat* segment_mask) {
  if (!background.empty() &&
      (background.type() != CV_8UC3 || background.cols != view.width || background.rows != view.height))
    throw InvalidArgument("RenderTarget: the background must be RGB8 of the view's size");
  cv::Mat out = background.empty() ? cv::Mat(view.height, view.width, CV_8UC3, cv::Scalar::all(0)) : background.clone();
  if (segment_mask) *segment_mask = cv::Mat(view.height, view.width, CV_8UC1, cv::Scalar::all(255));
  std::vector<std::size_t> drawn;
  std::vector<Box> boxes;
  for (std::size_t i = 0; i < capsules.size(); ++i)
    if (const std::optional<Box> b = ImageBox(capsules[i], view)) {
      drawn.push_back(i);
      boxes.push_back(*b);
    }
  const std::vector<engine::LightRecord> lights = engine::MakeLightRecords(lighting);
  const float ambient = static_cast<float>(lighting.ambient);
  const glm::dmat3 world_from_cam = glm::transpose(view.cam_from_world.rotation);
  const glm::dvec3 centre = -(world_from_cam * view.cam_from_world.translation);
  ParallelFor(static_cast<std::size_t>(view.height), [&](std::size_t row) {
    const int v = static_cast<int>(row);
    std::vector<double> depth(static_cast<std::size_t>(view.width), std::numeric_limits<double>::infinity());
    std::vector<int> nearest(static_cast<std::size_t>(view.width), -1);
    for (std::size_t k = 0; k < drawn.size(); ++k) {
      const Box& b = boxes[k];
      if (v < b.v0 || v > b.v1) continue;
      const Capsule& c = capsules[drawn[k]];
      for (int u = b.u0; u <= b.u1; ++u) {
        const glm::dvec3 ray = world_from_cam * glm::dvec3((u - view.cx) / view.fx, (v - view.cy) / view.fy, 1.0);
        const std::optional<double> s = IntersectRay(c, centre, ray);
        if (s && *s > engine::kNearPlane && *s < depth[static_cast<std::size_t>(u)]) {
          depth[static_cast<std::size_t>(u)] = *s;
          nearest[static_cast<std::size_t>(u)] = static_cast<int>(drawn[k]);
        }
      }
    }
    cv::Vec3b* pixels = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < view.width; ++u) {
      const int n = nearest[static_cast<std::size_t>(u)];
      if (n < 0) continue;
      const Capsule& c = capsules[static_cast<std::size_t>(n)];
      const glm::dvec3 ray = world_from_cam * glm::dvec3((u - view.cx) / view.fx, (v - view.cy) / view.fy, 1.0);
      const glm::dvec3 x = centre + depth[static_cast<std::size_t>(u)] * ray;
      const std::uint32_t packed = engine::kernel::PackRgb8(
          engine::kernel::ShadeAt(c.colour, glm::vec3(x), glm::vec3(NormalAt(c, x)), lights, ambient));
      for (int ch = 0; ch < 3; ++ch) pixels[u][ch] = static_cast<std::uint8_t>((packed >> (8 * ch)) & 0xFFu);
      if (segment_mask) segment_mask->at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(c.segment);
    }
  });
  return out;
}

}  // namespace ellitrack::synth
