#include "engine/engine.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace ellitrack::engine {

void Engine::SetScene(std::span<const View> views, const Lighting& lighting) {
  if (views.empty()) throw InvalidArgument("scene has no views");
  if (views.size() > kMaxViews)
    throw InvalidArgument("scene has " + std::to_string(views.size()) + " views; the engine supports " +
                          std::to_string(kMaxViews));
  if (lighting.lights.size() > kMaxLights)
    throw InvalidArgument("scene has " + std::to_string(lighting.lights.size()) + " lights; the engine supports " +
                          std::to_string(kMaxLights));
  for (std::size_t i = 0; i < views.size(); ++i) {
    const View& v = views[i];
    if (v.width <= 0 || v.height <= 0 || v.width > 32768 || v.height > 32768)
      throw InvalidArgument("view " + std::to_string(i) + ": image size " + std::to_string(v.width) + "x" +
                            std::to_string(v.height) + " is not in 1..32768");
    if (!(v.fx > 0) || !(v.fy > 0) || !std::isfinite(v.cx) || !std::isfinite(v.cy))
      throw InvalidArgument("view " + std::to_string(i) + ": focal lengths must be > 0 and the principal point finite");
  }
  views_.assign(views.begin(), views.end());
  level_views_.clear();
  level_view_records_.clear();
  for (int l = 0; l < kMaxLevels; ++l) {
    std::vector<View> lv;
    for (const View& v : views_) lv.push_back(v.AtLevel(l));
    level_view_records_.push_back(MakeViewRecords(lv));
    level_views_.push_back(std::move(lv));
  }
  lighting_ = lighting;
  light_records_ = MakeLightRecords(lighting);
  images_.reset();
  ResetReferenceCache();
  OnSceneChanged();
}

void Engine::SetImages(std::shared_ptr<const FrameImages> images) {
  if (!images) throw InvalidArgument("SetImages: no images");
  if (images->num_views() != num_views())
    throw InvalidArgument(std::to_string(images->num_views()) + " images for a scene of " +
                          std::to_string(num_views()) + " views");
  for (int v = 0; v < num_views(); ++v) {
    const cv::Mat& t = images->target(0, v);
    if (t.cols != views_[static_cast<std::size_t>(v)].width || t.rows != views_[static_cast<std::size_t>(v)].height)
      throw InvalidArgument("view " + std::to_string(v) + ": image is " + std::to_string(t.cols) + "x" +
                            std::to_string(t.rows) + " but its camera is " +
                            std::to_string(views_[static_cast<std::size_t>(v)].width) + "x" +
                            std::to_string(views_[static_cast<std::size_t>(v)].height));
  }
  images_ = std::move(images);
  ResetReferenceCache();
  OnImagesChanged();
}

namespace {

// Bound on the memory of the candidates kept for promotion (their
// ellipsoids and tiles); the oldest are dropped first.
constexpr std::size_t kMaxKnownBytes = std::size_t{64} << 20;

std::size_t Bytes(const std::vector<Ellipsoid>& e, const std::vector<TileSums>& t) {
  return e.size() * sizeof(Ellipsoid) + t.size() * sizeof(TileSums);
}

}  // namespace

void Engine::ResetReferenceCache() {
  reference_cache_ = {};
  ForgetKnown();
}

void Engine::ForgetKnown() {
  known_.clear();
  known_bytes_ = 0;
}

bool Engine::ReferenceCached(const Batch& batch) {
  if (!batch.incremental || !reference_cache_.valid || batch.num_candidates < 2) return false;
  if (reference_cache_.level != batch.level || reference_cache_.active_segments != batch.active_segments) return false;
  const std::size_t per = batch.ellipsoids.size() / static_cast<std::size_t>(batch.num_candidates);
  const std::span<const Ellipsoid> reference = batch.ellipsoids.first(per);
  auto same = [&](const std::vector<Ellipsoid>& e) {
    return e.size() == per && std::equal(e.begin(), e.end(), reference.begin());
  };
  if (same(reference_cache_.ellipsoids)) return true;
  for (KnownCandidate& k : known_) {
    if (!same(k.ellipsoids)) continue;
    reference_cache_.sums = WithTiles(reference_cache_.sums, k.tiles);
    reference_cache_.ellipsoids = std::move(k.ellipsoids);
    ForgetKnown();
    return true;
  }
  return false;
}

std::vector<ViewScore> Engine::FinishScore(const Batch& batch, const PreparedBatch& prep,
                                           std::span<const std::uint32_t> partials) {
  if (!prep.incremental) return ReducePartials(prep, partials);
  const std::size_t per = static_cast<std::size_t>(prep.per_candidate);
  if (!prep.reference_cached) {
    reference_cache_.valid = true;
    reference_cache_.ellipsoids.assign(batch.ellipsoids.begin(), batch.ellipsoids.begin() + static_cast<std::ptrdiff_t>(per));
    reference_cache_.active_segments = batch.active_segments;
    reference_cache_.level = batch.level;
    reference_cache_.sums = ReferenceFromPartials(prep, partials);
    ForgetKnown();
  }
  for (int c = 1; c < prep.num_candidates; ++c) {
    const auto first = batch.ellipsoids.begin() + static_cast<std::ptrdiff_t>(per * static_cast<std::size_t>(c));
    KnownCandidate k{std::vector<Ellipsoid>(first, first + static_cast<std::ptrdiff_t>(per)),
                     CandidateTileSums(prep, partials, c)};
    known_bytes_ += Bytes(k.ellipsoids, k.tiles);
    known_.push_back(std::move(k));
  }
  while (known_bytes_ > kMaxKnownBytes && !known_.empty()) {
    known_bytes_ -= Bytes(known_.front().ellipsoids, known_.front().tiles);
    known_.pop_front();
  }
  return ReducePartials(prep, partials, &reference_cache_.sums);
}

PreparedBatch Engine::PrepareRender(std::span<const Ellipsoid> ellipsoids, std::uint64_t active_segments,
                                    int level) const {
  if (images_) CheckLevel(level);
  if (level < 0 || level >= kMaxLevels) throw InvalidArgument("pyramid level out of range");
  const Batch batch{1, ellipsoids, active_segments, level, true};
  return PrepareBatch(batch, level_views_.at(static_cast<std::size_t>(level)), /*all_tiles=*/true, false, tile_size_);
}

std::size_t Engine::PixelCount(int level) const {
  std::size_t pixels = 0;
  for (const ViewRecord& r : level_view_records_.at(static_cast<std::size_t>(level)))
    pixels += static_cast<std::size_t>(r.width) * r.height;
  return pixels;
}

void Engine::CheckLevel(int level) const {
  if (!images_) throw InvalidArgument("no images set: call SetImages before scoring");
  if (level < 0 || level >= images_->num_levels())
    throw InvalidArgument("pyramid level " + std::to_string(level) + " not available (images have " +
                          std::to_string(images_->num_levels()) + ")");
}

std::vector<Render> Engine::UnpackRenders(int level, const std::uint32_t* model, const std::uint32_t* segment,
                                          const std::uint32_t* masked) const {
  std::vector<Render> out;
  for (const ViewRecord& vr : level_view_records_.at(static_cast<std::size_t>(level))) {
    Render r;
    r.width = static_cast<int>(vr.width);
    r.height = static_cast<int>(vr.height);
    const std::size_t n = static_cast<std::size_t>(vr.width) * vr.height;
    r.model_rgb.resize(n * 3);
    r.segment.resize(n);
    r.target_through_mask_rgb.resize(n * 3);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t m = model[vr.pixel_offset + i], t = masked[vr.pixel_offset + i];
      for (int ch = 0; ch < 3; ++ch) {
        r.model_rgb[i * 3 + static_cast<std::size_t>(ch)] = static_cast<std::uint8_t>((m >> (8 * ch)) & 0xFFu);
        r.target_through_mask_rgb[i * 3 + static_cast<std::size_t>(ch)] = static_cast<std::uint8_t>((t >> (8 * ch)) & 0xFFu);
      }
      r.segment[i] = static_cast<std::uint8_t>(std::min<std::uint32_t>(segment[vr.pixel_offset + i], 255u));
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace ellitrack::engine
