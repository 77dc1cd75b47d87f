// CPU twin of the GPU engine: the same projection, tiling, per-pixel ray
// casting, shading and fixed-point scoring (engine/pixel_kernel.h), run on
// all hardware threads. Used as the reference in tests and as the baseline in
// `ellitrack bench`.
#pragma once

#include "engine/engine.h"

namespace ellitrack::engine {

class CpuEngine final : public Engine {
 public:
  CpuEngine() { tile_size_ = 8; }  // finer culling; the tiles are split among threads anyway
  std::vector<ViewScore> Score(const Batch& batch, BatchStats* stats = nullptr) override;
  std::vector<Render> RenderViews(std::span<const Ellipsoid> ellipsoids, std::uint64_t active_segments,
                                  int level) override;
  std::string name() const override { return "cpu"; }
};

// Per-tile partial sums of a prepared batch (5 per tile: rgb, norm, bg_rgb,
// bg_norm, mask pixels), as score_tiles.comp writes them.
std::vector<std::uint32_t> ScoreTilesCpu(const PreparedBatch& prep, std::span<const ViewRecord> views,
                                         std::span<const LightRecord> lights, float ambient,
                                         const FrameImages& images, int level);

}  // namespace ellitrack::engine
