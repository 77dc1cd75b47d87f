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
  int u0, v0, u1, v1;  // inclusive pixel bounds of the pinhole image (not clipped to it)
};

// The capsule's pinhole image bounding box, or nullopt when it is not drawn.
std::optional<Box> ImageBox(const Capsule& c, const engine::View& view) {
  Box box{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(), std::numeric_limits<int>::min(),
          std::numeric_limits<int>::min()};
  for (const Ellipsoid& e : EndEllipsoids(c)) {
    engine::ProjectedRecord record;
    int bb[4];
    if (!engine::ProjectEllipsoid(e, view, record, bb)) return std::nullopt;
    box.u0 = std::min(box.u0, bb[0]), box.v0 = std::min(box.v0, bb[1]);
    box.u1 = std::max(box.u1, bb[2]), box.v1 = std::max(box.v1, bb[3]);
  }
  return box;
}

}  // namespace

cv::Mat RenderTarget(std::span<const Capsule> capsules, const engine::View& view, const engine::Lighting& lighting,
                     const cv::Mat& background, cv::Mat* segment_mask, const cv::Mat& normalised) {
  if (!background.empty() &&
      (background.type() != CV_8UC3 || background.cols != view.width || background.rows != view.height))
    throw InvalidArgument("RenderTarget: the background must be RGB8 of the view's size");
  const bool pinhole = normalised.empty();
  if (!pinhole && (normalised.type() != CV_64FC2 || normalised.cols != view.width || normalised.rows != view.height))
    throw InvalidArgument("RenderTarget: the normalised-coordinate map must be CV_64FC2 of the view's size");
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
    const std::size_t W = static_cast<std::size_t>(view.width);
    // Per pixel of the row: its ray's normalised coordinates and pinhole position.
    std::vector<glm::dvec2> n(W), at(W);
    double at_v0 = v, at_v1 = v;  // the row's pinhole rows
    for (std::size_t u = 0; u < W; ++u) {
      if (pinhole) {
        n[u] = glm::dvec2((static_cast<int>(u) - view.cx) / view.fx, (v - view.cy) / view.fy);
        at[u] = glm::dvec2(static_cast<double>(u), v);
      } else {
        const cv::Vec2d m = normalised.at<cv::Vec2d>(v, static_cast<int>(u));
        n[u] = glm::dvec2(m[0], m[1]);
        at[u] = glm::dvec2(view.fx * m[0] + view.cx, view.fy * m[1] + view.cy);
        at_v0 = std::min(at_v0, at[u].y), at_v1 = std::max(at_v1, at[u].y);
      }
    }
    std::vector<double> depth(W, std::numeric_limits<double>::infinity());
    std::vector<int> nearest(W, -1);
    for (std::size_t k = 0; k < drawn.size(); ++k) {
      const Box& b = boxes[k];
      if (at_v1 < b.v0 || at_v0 > b.v1) continue;
      const Capsule& c = capsules[drawn[k]];
      // A pinhole row is the box's own: only its columns. Otherwise every
      // pixel whose ray falls in the box.
      const int u_begin = pinhole ? std::max(b.u0, 0) : 0;
      const int u_end = pinhole ? std::min(b.u1, view.width - 1) : view.width - 1;
      for (int u = u_begin; u <= u_end; ++u) {
        const glm::dvec2& p = at[static_cast<std::size_t>(u)];
        if (!pinhole && (p.x < b.u0 || p.x > b.u1 || p.y < b.v0 || p.y > b.v1)) continue;
        const glm::dvec2& q = n[static_cast<std::size_t>(u)];
        const glm::dvec3 ray = world_from_cam * glm::dvec3(q.x, q.y, 1.0);
        const std::optional<double> s = IntersectRay(c, centre, ray);
        if (s && *s > engine::kNearPlane && *s < depth[static_cast<std::size_t>(u)]) {
          depth[static_cast<std::size_t>(u)] = *s;
          nearest[static_cast<std::size_t>(u)] = static_cast<int>(drawn[k]);
        }
      }
    }
    cv::Vec3b* pixels = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < view.width; ++u) {
      const int hit = nearest[static_cast<std::size_t>(u)];
      if (hit < 0) continue;
      const Capsule& c = capsules[static_cast<std::size_t>(hit)];
      const glm::dvec2& q = n[static_cast<std::size_t>(u)];
      const glm::dvec3 ray = world_from_cam * glm::dvec3(q.x, q.y, 1.0);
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
