// The scoring engine interface, implemented by GpuEngine (Vulkan compute) and
// its CPU twin CpuEngine (plain C++ with the same semantics).
//
// Usage per frame: SetScene once per sequence (cameras, lights), SetImages
// once per frame, then any number of Score() batches and RenderViews().
#pragma once

#include <deque>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/batch_prep.h"
#include "engine/frame_images.h"
#include "engine/types.h"

namespace ellitrack::engine {

class Engine {
 public:
  virtual ~Engine() = default;

  // Views are the level-0 (full resolution) cameras. Clears the images.
  void SetScene(std::span<const View> views, const Lighting& lighting);
  // Throws InvalidArgument when the images do not match the scene's views.
  void SetImages(std::shared_ptr<const FrameImages> images);

  // Scores every candidate in every view: result[c * num_views + v].
  // Throws InvalidArgument for an empty or malformed batch, a level the images
  // lack, or a batch too large for the device.
  virtual std::vector<ViewScore> Score(const Batch& batch, BatchStats* stats = nullptr) = 0;

  // Renders one candidate (all its ellipsoids, filtered by active_segments)
  // into every view at `level`.
  virtual std::vector<Render> RenderViews(std::span<const Ellipsoid> ellipsoids, std::uint64_t active_segments,
                                          int level) = 0;

  virtual std::string name() const = 0;
  int num_views() const { return static_cast<int>(views_.size()); }
  // Pixels per tile side of this engine's batches (batch_prep.h; 8 or 16).
  int tile_size() const { return tile_size_; }
  const View& view(int v, int level = 0) const { return level_views_.at(static_cast<std::size_t>(level)).at(static_cast<std::size_t>(v)); }

 protected:
  virtual void OnSceneChanged() {}
  virtual void OnImagesChanged() {}
  // Throws unless images are set and have `level`.
  void CheckLevel(int level) const;
  // Incremental batches: whether the reference (candidate 0) has known sums
  // at this level with these segments and images, so it need not be
  // ray-cast: it equals the last reference, or a candidate scored against
  // that reference since it was set (a search moving to its best candidate;
  // the candidate's sums are then made the reference's); and the
  // per-candidate-view totals from the tile partials (storing a newly
  // computed reference and the candidates' tiles). Exact either way.
  bool ReferenceCached(const Batch& batch);
  std::vector<ViewScore> FinishScore(const Batch& batch, const PreparedBatch& prep,
                                     std::span<const std::uint32_t> partials);
  // RenderViews' shared start: checks the level (images are optional) and
  // prepares one candidate with every tile of every view.
  PreparedBatch PrepareRender(std::span<const Ellipsoid> ellipsoids, std::uint64_t active_segments, int level) const;
  // Pixels of all views at `level` (the packed image buffers' length).
  std::size_t PixelCount(int level) const;
  // Unpacks per-view renders from packed model / segment / masked-target buffers.
  std::vector<Render> UnpackRenders(int level, const std::uint32_t* model, const std::uint32_t* segment,
                                    const std::uint32_t* masked) const;

  int tile_size_ = kDefaultTileSize;  // set once by the derived engine's constructor
  std::vector<View> views_;
  std::vector<std::vector<View>> level_views_;               // [level][view]
  std::vector<std::vector<ViewRecord>> level_view_records_;  // [level][view]
  Lighting lighting_;
  std::vector<LightRecord> light_records_;
  std::shared_ptr<const FrameImages> images_;

 private:
  struct ReferenceCache {
    bool valid = false;
    std::vector<Ellipsoid> ellipsoids;  // candidate 0 of the batch that computed `sums`
    std::uint64_t active_segments = 0;
    int level = -1;
    ReferenceSums sums;
  };
  // A candidate scored against the cached reference, with the tiles it carried.
  struct KnownCandidate {
    std::vector<Ellipsoid> ellipsoids;
    std::vector<TileSums> tiles;
  };
  void ResetReferenceCache();  // the reference and the known candidates
  void ForgetKnown();          // the known candidates only
  ReferenceCache reference_cache_;    // cleared by SetScene and SetImages
  std::deque<KnownCandidate> known_;  // relative to reference_cache_, oldest first; cleared with it
  std::size_t known_bytes_ = 0;       // memory held by known_ (bounded in engine.cc)
};

}  // namespace ellitrack::engine
