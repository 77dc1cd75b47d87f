#include "engine/cpu_engine.h"

#include <array>

#include "core/error.h"
#include "core/parallel.h"
#include "engine/pixel_kernel.h"

namespace ellitrack::engine {

using kernel::kNoEllipsoid;

std::vector<std::uint32_t> ScoreTilesCpu(const PreparedBatch& prep, std::span<const ViewRecord> views,
                                         std::span<const LightRecord> lights, float ambient,
                                         const FrameImages& images, int level) {
  const std::uint32_t* target = images.packed_targets(level).data();
  const float* target_norm = images.target_norms(level).data();
  const std::uint32_t* bg_units = images.has_background() ? images.background_units(level).data() : nullptr;
  std::vector<std::uint32_t> partials(prep.tiles.size() * 5, 0);
  const std::size_t V = static_cast<std::size_t>(prep.num_views);
  ParallelFor(prep.tiles.size(), [&](std::size_t t) {
    const TileRecord& tile = prep.tiles[t];
    const ViewRecord& vw = views[tile.candidate_view % V];
    const std::uint32_t x0 = tile.origin & 0xFFFFu, y0 = tile.origin >> 16;
    const auto size = static_cast<std::uint32_t>(prep.tile_size);
    std::array<std::uint32_t, 5> acc{};
    for (std::uint32_t v = y0; v < std::min(y0 + size, vw.height); ++v) {
      for (std::uint32_t u = x0; u < std::min(x0 + size, vw.width); ++u) {
        float s;
        std::uint32_t e;
        kernel::NearestHit(prep, tile, u, v, s, e);
        if (e == kNoEllipsoid) continue;
        const ShadeRecord& sh = prep.projected[e].shade;
        const glm::vec3 model =
            kernel::Shade(sh, vw, lights, ambient, static_cast<float>(u), static_cast<float>(v), s);
        const std::size_t px = vw.pixel_offset + static_cast<std::size_t>(v) * vw.width + u;
        const glm::vec3 tgt = kernel::UnpackRgb8(target[px]);
        const glm::vec3 ntgt(target_norm[px * 4], target_norm[px * 4 + 1], target_norm[px * 4 + 2]);
        const glm::vec2 d = kernel::ColourDifference(model, tgt, ntgt);
        acc[0] += kernel::ToUnits(d.x);
        acc[1] += kernel::ToUnits(d.y);
        if (bg_units) {
          acc[2] += bg_units[px * 2];
          acc[3] += bg_units[px * 2 + 1];
        }
        acc[4] += 1;
      }
    }
    std::copy(acc.begin(), acc.end(), partials.begin() + static_cast<std::ptrdiff_t>(t * 5));
  });
  return partials;
}

std::vector<ViewScore> CpuEngine::Score(const Batch& batch, BatchStats* stats) {
  CheckLevel(batch.level);
  const auto level = static_cast<std::size_t>(batch.level);
  const PreparedBatch prep = PrepareBatch(batch, level_views_[level], false, ReferenceCached(batch), tile_size_);
  if (stats) *stats = prep.stats;
  const auto partials = ScoreTilesCpu(prep, level_view_records_[level], light_records_,
                                      static_cast<float>(lighting_.ambient), *images_, batch.level);
  return FinishScore(batch, prep, partials);
}

std::vector<Render> CpuEngine::RenderViews(std::span<const Ellipsoid> ellipsoids, std::uint64_t active_segments,
                                           int level) {
  const PreparedBatch prep = PrepareRender(ellipsoids, active_segments, level);
  const auto& records = level_view_records_[static_cast<std::size_t>(level)];
  const std::size_t pixels = PixelCount(level);
  std::vector<std::uint32_t> zeros;
  const std::uint32_t* target = nullptr;
  if (images_) {
    target = images_->packed_targets(level).data();
  } else {
    zeros.assign(pixels, 0);
    target = zeros.data();
  }
  const std::uint32_t* bg = images_ && images_->has_background() ? images_->packed_backgrounds(level).data() : nullptr;
  std::vector<std::uint32_t> model(pixels), segment(pixels), masked(pixels);
  const float ambient = static_cast<float>(lighting_.ambient);
  const std::size_t V = records.size();
  ParallelFor(prep.tiles.size(), [&](std::size_t t) {
    const TileRecord& tile = prep.tiles[t];
    const ViewRecord& vw = records[tile.candidate_view % V];
    const std::uint32_t x0 = tile.origin & 0xFFFFu, y0 = tile.origin >> 16;
    const auto size = static_cast<std::uint32_t>(prep.tile_size);
    for (std::uint32_t v = y0; v < std::min(y0 + size, vw.height); ++v)
      for (std::uint32_t u = x0; u < std::min(x0 + size, vw.width); ++u) {
        float s;
        std::uint32_t e;
        kernel::NearestHit(prep, tile, u, v, s, e);
        const std::size_t px = vw.pixel_offset + static_cast<std::size_t>(v) * vw.width + u;
        if (e == kNoEllipsoid) {
          model[px] = bg ? bg[px] : 0u;
          segment[px] = 255u;
          masked[px] = 0u;
        } else {
          const ShadeRecord& sh = prep.projected[e].shade;
          model[px] = kernel::PackRgb8(
              kernel::Shade(sh, vw, light_records_, ambient, static_cast<float>(u), static_cast<float>(v), s));
          segment[px] = sh.segment;
          masked[px] = target[px];
        }
      }
  });
  return UnpackRenders(level, model.data(), segment.data(), masked.data());
}

}  // namespace ellitrack::engine
