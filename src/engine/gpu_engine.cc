#include "engine/gpu_engine.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <string>

#include "core/error.h"
#include "embedded.h"

namespace ellitrack::engine {
namespace {

template <typename T>
void UploadVector(const VulkanContext& ctx, Buffer& buf, const std::vector<T>& data) {
  EnsureCapacity(ctx, buf, data.size() * sizeof(T));
  buf.Upload(data.data(), data.size() * sizeof(T));
}

std::string MiB(std::size_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB"; }

}  // namespace

GpuEngine::GpuEngine(VulkanContext& context, const GpuEngineOptions& options)
    : context_(context), options_(options) {
  // 8-pixel tiles where a subgroup has at most 8 lanes (one subgroup per
  // tile, finer culling: lavapipe), else 16 (a workgroup of 32 fills a warp).
  tile_size_ = options_.tile_size ? options_.tile_size : (context_.subgroup_size() <= 8 ? 8 : 16);
  if (tile_size_ != 8 && tile_size_ != 16)
    throw InvalidArgument("GPU engine: tile size must be 8 or 16, not " + std::to_string(tile_size_));
  // Bindings of shaders/include/records.glsl, then the outputs.
  std::vector<VkDescriptorType>& types = binding_types_;
  // Every input but the lights is a texel buffer (records.glsl says why).
  types.assign(kCommonBindings, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER);
  types[2] = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;  // lights
  types.resize(kCommonBindings + 3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);  // outputs
  tiles_.set_texel_format(VK_FORMAT_R32G32B32A32_UINT);  // one TileRecord per texel
  views_.set_texel_format(VK_FORMAT_R32G32B32A32_UINT);  // five per ViewRecord
  for (int l = 0; l < kMaxLevels; ++l) {
    targets_[l].set_texel_format(VK_FORMAT_R32G32B32A32_UINT);
    background_units_[l].set_texel_format(VK_FORMAT_R32G32_UINT);
  }
  no_target_.set_texel_format(VK_FORMAT_R32G32B32A32_UINT);
  projected_.set_texel_format(VK_FORMAT_R32G32B32A32_UINT);  // 8 texels per ProjectedRecord
  no_background_units_ = Buffer(context_, 256);
  no_background_units_.set_texel_format(VK_FORMAT_R32G32_UINT);
  reduce_pipeline_ = std::make_unique<ComputePipeline>(context_, shaders::Reduce(), 3, sizeof(std::uint32_t));

}

GpuEngine::~GpuEngine() = default;

void GpuEngine::OnSceneChanged() {
  // Score and render pipelines are specialised on the number of lights.
  const auto num_lights = static_cast<std::uint32_t>(light_records_.size());
  if (num_lights != pipeline_lights_) {
    // Specialisation: the light count, then the workgroup size (tile x tile/8).
    const auto tile = static_cast<std::uint32_t>(tile_size_);
    const std::uint32_t per_group = static_cast<std::uint32_t>(ScoreTilesPerGroup());
    const std::array<std::uint32_t, 5> spec{num_lights, tile, tile / 8 * per_group, per_group, tile / 8};
    const std::array<std::uint32_t, 3> render_spec{num_lights, tile, tile};
    score_pipeline_ = std::make_unique<ComputePipeline>(
        context_, shaders::ScoreTiles(),
        std::span<const VkDescriptorType>(binding_types_.data(), kCommonBindings + 1), sizeof(Push), spec);
    render_pipeline_ =
        std::make_unique<ComputePipeline>(context_, shaders::Render(), binding_types_, sizeof(Push), render_spec);
    pipeline_lights_ = num_lights;
  }
  std::vector<LightRecord> lights = light_records_;
  lights.resize(kMaxLights);  // the shaders declare fixed-size uniform arrays
  UploadVector(context_, lights_, lights);
}

void GpuEngine::OnImagesChanged() {
  for (int l = 0; l < images_->num_levels(); ++l) {
    // Target texels: packed rgb, then n(target) r, g, b as float bits.
    const std::vector<std::uint32_t>& packed = images_->packed_targets(l);
    const std::vector<float>& norms = images_->target_norms(l);
    std::vector<std::uint32_t> texels(packed.size() * 4);
    for (std::size_t p = 0; p < packed.size(); ++p) {
      texels[p * 4] = packed[p];
      std::memcpy(&texels[p * 4 + 1], &norms[p * 4], 3 * sizeof(float));
    }
    UploadVector(context_, targets_[l], texels);
    if (images_->has_background()) {
      UploadVector(context_, backgrounds_[l], images_->packed_backgrounds(l));
      UploadVector(context_, background_units_[l], images_->background_units(l));
    }
  }
}

std::array<Buffer*, GpuEngine::kCommonBindings> GpuEngine::CommonBindings(int level, std::size_t pixels) {
  Buffer* target = &targets_[level];
  if (!images_) {  // rendering without video: black target
    EnsureCapacity(context_, no_target_, pixels * 4 * sizeof(std::uint32_t));
    std::fill_n(no_target_.as<std::uint32_t>(), pixels * 4, 0u);
    target = &no_target_;
  }
  const bool bg = images_ && images_->has_background();
  return {&views_, &projected_, &lights_, &tiles_, &lists_, target, bg ? &backgrounds_[level] : target,
          bg ? &background_units_[level] : &no_background_units_};
}

void GpuEngine::RecordDispatch(VkCommandBuffer cmd, const ComputePipeline& pipeline, const PreparedBatch& prep,
                               int tiles_per_group) const {
  const auto total = static_cast<std::uint32_t>(prep.tiles.size());
  const auto per = static_cast<std::uint32_t>(tiles_per_group);
  for (std::uint32_t begin = 0; begin < total; begin += kTilesPerDispatch) {
    const Push push{std::min(kTilesPerDispatch, total - begin), begin, static_cast<std::uint32_t>(prep.num_views),
                    static_cast<float>(lighting_.ambient), images_ && images_->has_background() ? 1u : 0u};
    pipeline.Dispatch(cmd, (push.num_tiles + per - 1) / per, &push);
  }
}

void GpuEngine::UploadBatch(const PreparedBatch& prep, int level, std::size_t extra_bytes) {
  // What each input needs: bytes, and the texel size of its texel-buffer
  // view (0: a storage buffer, limited by maxStorageBufferRange instead).
  struct Need {
    const char* what;
    std::size_t bytes, texel_bytes;
  };
  const std::array<Need, 5> sizes{{
      {"projected ellipsoids", prep.projected.size() * sizeof(ProjectedRecord), 16},
      {"tiles", prep.tiles.size() * sizeof(TileRecord), sizeof(TileRecord)},
      {"tile lists", prep.lists.size() * sizeof(std::uint32_t), sizeof(std::uint32_t)},
      {"tile partial sums", prep.tiles.size() * 5 * sizeof(std::uint32_t), 0},
      {"outputs", extra_bytes, 0},
  }};
  const auto& limits = context_.properties().limits;
  const std::size_t max_texels =
      options_.max_texel_elements ? options_.max_texel_elements : std::size_t{limits.maxTexelBufferElements};
  std::size_t total = 0;
  for (const Need& n : sizes) {
    total += n.bytes;
    if (n.texel_bytes == 0 && n.bytes > limits.maxStorageBufferRange)
      throw InvalidArgument("batch too large for device '" + context_.device_name() + "': its " + n.what + " need " +
                            MiB(n.bytes) + ", more than one buffer may hold (" + MiB(limits.maxStorageBufferRange) +
                            "); score fewer candidates per batch");
    if (n.texel_bytes != 0 && n.bytes / n.texel_bytes > max_texels)
      throw InvalidArgument("batch too large for device '" + context_.device_name() + "': its " + n.what + " need " +
                            std::to_string(n.bytes / n.texel_bytes) + " texels, more than a texel buffer may hold (" +
                            std::to_string(max_texels) + "); score fewer candidates per batch");
  }
  const std::size_t budget =
      options_.max_batch_bytes ? options_.max_batch_bytes : static_cast<std::size_t>(context_.device_local_heap_bytes() / 2);
  if (total > budget)
    throw InvalidArgument("batch too large for device '" + context_.device_name() + "': " +
                          std::to_string(prep.num_candidates) + " candidates x " + std::to_string(prep.num_views) +
                          " views need " + MiB(total) + ", the budget is " + MiB(budget) +
                          "; score fewer candidates per batch");
  UploadVector(context_, views_, level_view_records_.at(static_cast<std::size_t>(level)));
  UploadVector(context_, projected_, prep.projected);
  UploadVector(context_, tiles_, prep.tiles);
  UploadVector(context_, lists_, prep.lists);
  UploadVector(context_, tile_begin_, prep.view_tile_begin);
  EnsureCapacity(context_, partials_, prep.tiles.size() * 5 * sizeof(std::uint32_t));
  std::fill_n(partials_.as<std::uint32_t>(), prep.tiles.size() * 5, 0u);  // score_tiles.comp adds into them
}

std::vector<ViewScore> GpuEngine::Score(const Batch& batch, BatchStats* stats) {
  CheckLevel(batch.level);
  const PreparedBatch prep =
      PrepareBatch(batch, level_views_[static_cast<std::size_t>(batch.level)], false, ReferenceCached(batch), tile_size_);
  if (stats) *stats = prep.stats;
  const std::size_t nv = prep.view_tile_begin.size() - 1;
  UploadBatch(prep, batch.level, nv * 10 * sizeof(std::uint32_t));
  EnsureCapacity(context_, totals_, nv * 10 * sizeof(std::uint32_t));

  std::array<Buffer*, kCommonBindings + 1> score_bindings;
  const auto common = CommonBindings(batch.level, 0);
  std::copy(common.begin(), common.end(), score_bindings.begin());
  score_bindings[kCommonBindings] = &partials_;
  score_pipeline_->Bind(score_bindings);
  const std::array<Buffer*, 3> reduce_bindings{&tile_begin_, &partials_, &totals_};
  if (!prep.incremental) reduce_pipeline_->Bind(reduce_bindings);  // incremental: summed on the host
  const auto nv32 = static_cast<std::uint32_t>(nv);
  context_.Submit([&](VkCommandBuffer cmd) {
    RecordDispatch(cmd, *score_pipeline_, prep, ScoreTilesPerGroup());
    ComputeBarrier(cmd);
    if (!prep.incremental) reduce_pipeline_->Dispatch(cmd, (nv32 + 63) / 64, &nv32);
    ComputeBarrier(cmd);
  });
  if (prep.incremental)  // reference + changes: summed on the host, as the CPU twin does
    return FinishScore(batch, prep,
                       std::span<const std::uint32_t>(partials_.as<const std::uint32_t>(), prep.tiles.size() * 5));
  std::vector<ViewScore> out(nv);
  const auto* totals = totals_.as<const std::uint32_t>();
  for (std::size_t cv = 0; cv < nv; ++cv) {
    std::array<std::uint64_t, 5> v{};
    for (std::size_t j = 0; j < 5; ++j)
      v[j] = static_cast<std::uint64_t>(totals[(cv * 5 + j) * 2]) |
             (static_cast<std::uint64_t>(totals[(cv * 5 + j) * 2 + 1]) << 32);
    out[cv] = {v[0], v[1], v[2], v[3], v[4]};
  }
  return out;
}

std::vector<Render> GpuEngine::RenderViews(std::span<const Ellipsoid> ellipsoids, std::uint64_t active_segments,
                                           int level) {
  const PreparedBatch prep = PrepareRender(ellipsoids, active_segments, level);
  const std::size_t pixels = PixelCount(level);
  const std::size_t image_bytes = pixels * sizeof(std::uint32_t);
  UploadBatch(prep, level, 3 * image_bytes);
  for (Buffer* b : {&render_model_, &render_segment_, &render_masked_}) EnsureCapacity(context_, *b, image_bytes);
  std::array<Buffer*, kCommonBindings + 3> bindings;
  const auto common = CommonBindings(level, pixels);
  std::copy(common.begin(), common.end(), bindings.begin());
  bindings[kCommonBindings] = &render_model_;
  bindings[kCommonBindings + 1] = &render_segment_;
  bindings[kCommonBindings + 2] = &render_masked_;
  render_pipeline_->Bind(bindings);
  context_.Submit([&](VkCommandBuffer cmd) {
    RecordDispatch(cmd, *render_pipeline_, prep, 1);
    ComputeBarrier(cmd);
  });
  return UnpackRenders(level, render_model_.as<const std::uint32_t>(), render_segment_.as<const std::uint32_t>(),
                       render_masked_.as<const std::uint32_t>());
}

}  // namespace ellitrack::engine
