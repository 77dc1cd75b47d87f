// The Vulkan compute engine: one submission scores a whole batch (every
// candidate x every view): score_tiles.comp over all tiles, then reduce.comp
// per candidate-view. Owns its pipelines and buffers; borrows the context,
// which must outlive it.
#pragma once

#include <array>
#include <cstddef>
#include <memory>

#include "engine/buffer.h"
#include "engine/compute_pipeline.h"
#include "engine/context.h"
#include "engine/engine.h"

namespace ellitrack::engine {

struct GpuEngineOptions {
  // Largest memory one batch may use, bytes; 0: the device's limit (half the
  // largest device-local heap, and maxStorageBufferRange per buffer).
  std::size_t max_batch_bytes = 0;
  // Most texels one texel-buffer input (tiles, lists, records) may hold; 0:
  // the device's maxTexelBufferElements.
  std::size_t max_texel_elements = 0;
  // Pixels per tile side (8 or 16); 0: 8 where the device's subgroups have
  // at most 8 lanes (CPU SIMD executors), else 16.
  int tile_size = 0;
};

class GpuEngine final : public Engine {
 public:
  explicit GpuEngine(VulkanContext& context, const GpuEngineOptions& options = {});
  ~GpuEngine() override;

  std::vector<ViewScore> Score(const Batch& batch, BatchStats* stats = nullptr) override;
  std::vector<Render> RenderViews(std::span<const Ellipsoid> ellipsoids, std::uint64_t active_segments,
                                  int level) override;
  std::string name() const override { return "vulkan:" + context_.device_name(); }

 private:
  void OnSceneChanged() override;
  void OnImagesChanged() override;
  // Uploads the prepared batch and the level's view records; checks memory.
  void UploadBatch(const PreparedBatch& prep, int level, std::size_t extra_bytes);
  struct Push {  // shaders/include/records.glsl
    std::uint32_t num_tiles, tile_base, num_views;
    float ambient;
    std::uint32_t has_background;
  };
  static constexpr std::size_t kCommonBindings = 8;  // shaders/include/records.glsl
  // Buffers of bindings 0..7 for a batch at `level`; `pixels` sizes the
  // stand-ins used when no images are set.
  std::array<Buffer*, kCommonBindings> CommonBindings(int level, std::size_t pixels);
  static constexpr std::uint32_t kTilesPerDispatch = 4096;
  // Records dispatches of `pipeline` over every tile of `prep`, each
  // workgroup covering `tiles_per_group` consecutive tiles, at most
  // kTilesPerDispatch tiles per dispatch: lavapipe splits a dispatch's
  // workgroups into one contiguous block per thread, so one large dispatch
  // waits for its slowest block (measured at batch 256: 2 080 candidate-views/s
  // in slices, 1 270-1 920 in one dispatch, varying run to run).
  void RecordDispatch(VkCommandBuffer cmd, const ComputePipeline& pipeline, const PreparedBatch& prep,
                      int tiles_per_group) const;
  // Tiles per score_tiles.comp workgroup: four 8x8 tiles (32 invocations,
  // fewer workgroups to launch) or one 16x16 tile.
  int ScoreTilesPerGroup() const { return tile_size_ == 8 ? 4 : 1; }
  std::uint32_t pipeline_lights_ = ~0u;  // light count the score/render pipelines were built for

  VulkanContext& context_;
  GpuEngineOptions options_;
  std::unique_ptr<ComputePipeline> score_pipeline_, reduce_pipeline_, render_pipeline_;
  std::vector<VkDescriptorType> binding_types_;  // score/render bindings
  Buffer views_, lights_, projected_, tiles_, lists_, tile_begin_, partials_, totals_;
  Buffer targets_[kMaxLevels], backgrounds_[kMaxLevels], background_units_[kMaxLevels];  // targets_: RGBA32UI target texels (records.glsl)
  Buffer no_target_, no_background_units_;  // bound when images (or backgrounds) are absent
  Buffer render_model_, render_segment_, render_masked_;
};

}  // namespace ellitrack::engine
