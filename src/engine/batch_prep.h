// Host-side preparation shared by the GPU engine and its CPU twin: projects
// every drawn ellipsoid of every candidate into every view as an image-space
// quadratic, and bins them into square tile lists (8 or 16 pixels a side).
//
// Records are std430-compatible and uploaded verbatim; the field order is the
// layout the shaders read (shaders/include/records.glsl).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/types.h"

namespace ellitrack::engine {

// Pixels per tile side: 8 or 16 (score_tiles.comp gives each invocation a
// column of 8 pixels, so a tile is tile x tile/8 invocations). Engines pick
// one (Engine::tile_size): 8 where a subgroup has at most 8 lanes (CPU SIMD
// executors such as lavapipe: finer culling, one subgroup per tile), 16 on
// GPUs (32 invocations per workgroup fill a warp).
inline constexpr int kDefaultTileSize = 16;
inline constexpr std::size_t kMaxViews = 64;   // views per scene
inline constexpr std::size_t kMaxLights = 8;   // lights per scene (uniform-buffer array size)
inline constexpr double kNearPlane = 1e-3;  // metres; ellipsoids reaching closer to the camera plane are not drawn

// View-independent data of one ellipsoid for shading: the outward normal at a
// world point x (metres) is  N x + m  (N symmetric, stored n00 n01 n02 n11 n12 n22).
struct alignas(16) ShadeRecord {
  float n00, n01, n02, n11;
  float n12, n22, m0, m1;
  float m2, r, g, b;
  std::uint32_t segment, pad0, pad1, pad2;
};
static_assert(sizeof(ShadeRecord) == 64);

// One ellipsoid in one view. With du = u - uc, dv = v - vc (pixels):
//   covered       <=>  1 + a du^2 + b du dv + c dv^2 >= 0          (q)
//   camera depth  s =  (-(l0 + l1 du + l2 dv) - sqrt(q))
//                      / (p0 + p1 du + p2 dv + p3 du^2 + p4 du dv + p5 dv^2)   (metres along z_cam)
// `shade` is the ellipsoid's shading data (repeated in every view so that one
// record holds everything the shaders read per ellipsoid). The shaders read
// records as eight RGBA32UI texels: the coverage and depth terms from texels
// 0-3, `shade` from texels 4-7 (shaders/include/records.glsl).
struct alignas(16) ProjectedRecord {
  float uc, vc, a, b;
  float c, f, l0, l1;
  float l2, p0, p1, p2;
  float p3, p4, p5;
  std::uint32_t pad;
  ShadeRecord shade;
};
static_assert(sizeof(ProjectedRecord) == 128);



// One view at one pyramid level: the world ray of pixel (u, v) is
//   x(s) = centre + s * (w0 * u + w1 * v + w2),   s = camera depth (metres).
struct alignas(16) ViewRecord {
  float w0[4], w1[4], w2[4];
  float centre[4];
  std::uint32_t width, height, pixel_offset, pad;  // pixel_offset: first pixel of this view in the image buffers
};
static_assert(sizeof(ViewRecord) == 80);  // five RGBA32UI texels (records.glsl LoadView)

struct alignas(16) LightRecord {
  float position[4];   // xyz world (m)
  // Spot factor at a point seen from the light at angle a off the axis:
  // smoothstep of t = clamp((cos a - direction[3]) * params[1], 0, 1).
  float direction[4];  // xyz unit spot axis, w = cos(cut-off half angle); -2 for a point light (always lit)
  float params[4];     // intensity, 1 / (cos(cut-off - penumbra) - cos(cut-off)) (1e30: hard edge), unused, unused
};
static_assert(sizeof(LightRecord) == 48);

// A tile (PreparedBatch::tile_size square) of one candidate-view and the
// ellipsoids that may cover it; one RGBA32UI texel (records.glsl LoadTile).
struct TileRecord {
  std::uint32_t candidate_view;  // candidate * num_views + view
  std::uint32_t origin;          // x | (y << 16), pixels
  std::uint32_t list_offset;     // into PreparedBatch::lists
  std::uint32_t list_count;
};
static_assert(sizeof(TileRecord) == 16);

struct PreparedBatch {
  int num_candidates = 0;
  int num_views = 0;
  int per_candidate = 0;  // ellipsoids per candidate
  int tile_size = kDefaultTileSize;  // pixels per tile side
  std::vector<ProjectedRecord> projected;  // [(c * V + v) * E + e]
  std::vector<TileRecord> tiles;           // grouped by candidate-view, in order
  std::vector<std::uint32_t> lists;        // indices into `projected`, ascending within a tile
  std::vector<std::uint32_t> view_tile_begin;  // size N*V + 1: tiles of candidate-view k are [begin[k], begin[k+1])
  // Batch::incremental: candidates after the first carry only their changed
  // tiles (ReducePartials adds them to the reference's totals).
  bool incremental = false;
  bool reference_cached = false;      // incremental, and candidate 0 carries no tiles (its sums are known)
  std::vector<int> tiles_x, tiles_y;  // tile grid of each view
  BatchStats stats;
};

// The reference of an incremental batch: its 5 sums per tile of each view's
// grid and per view (rgb, norm, bg_rgb, bg_norm, mask pixels).
struct ReferenceSums {
  using Sums = std::array<std::int64_t, 5>;
  std::vector<std::vector<Sums>> grid;  // [view][ty * tiles_x + tx]
  std::vector<Sums> totals;             // [view]
};

// The reference's sums from a batch whose candidate 0 was ray-cast.
ReferenceSums ReferenceFromPartials(const PreparedBatch& prep, std::span<const std::uint32_t> partials);

// The tiles one candidate of an incremental batch carried: view, index in
// that view's tile grid, and its 5 sums there.
struct TileSums {
  std::uint32_t view = 0, grid = 0;
  ReferenceSums::Sums sums{};
};
std::vector<TileSums> CandidateTileSums(const PreparedBatch& prep, std::span<const std::uint32_t> partials,
                                        int candidate);
// The sums of that candidate as a reference: `reference` (the batch's) with
// the candidate's tiles put in, the totals adjusted. Exact (integers), so a
// candidate that becomes the next batch's reference need not be ray-cast
// again.
ReferenceSums WithTiles(const ReferenceSums& reference, std::span<const TileSums> tiles);

// Per candidate-view totals from per-tile partial sums (5 per tile: rgb, norm,
// bg_rgb, bg_norm, mask pixels), as reduce.comp computes them; for an
// incremental batch, the reference's totals (`reference`, else from the
// partials) plus each candidate's changes on its tiles.
std::vector<ViewScore> ReducePartials(const PreparedBatch& prep, std::span<const std::uint32_t> partials,
                                      const ReferenceSums* reference = nullptr);

// `views` are the views at the batch's level. all_tiles: emit every tile of
// every image even when its list is empty (the renderer needs every pixel).
// Throws InvalidArgument for an empty batch, a wrong ellipsoid count, or
// non-finite ellipsoid parameters.
// reference_cached: an incremental batch whose reference sums the caller
// already has (ReferenceCache): candidate 0's tiles are not emitted.
// tile_size: 8 or 16 (else InvalidArgument).
PreparedBatch PrepareBatch(const Batch& batch, std::span<const View> views, bool all_tiles = false,
                           bool reference_cached = false, int tile_size = kDefaultTileSize);

// Projects one ellipsoid; returns false when it is not drawn in this view
// (camera inside it, or it reaches behind kNearPlane). On success fills the
// record's coverage and depth fields (shade untouched) and its inclusive pixel bounding box,
// unclipped, widened by one pixel against rounding.
bool ProjectEllipsoid(const Ellipsoid& e, const View& view, ProjectedRecord& out, int bbox[4]);

ShadeRecord MakeShadeRecord(const Ellipsoid& e);
std::vector<ViewRecord> MakeViewRecords(std::span<const View> views);
std::vector<LightRecord> MakeLightRecords(const Lighting& lighting);

}  // namespace ellitrack::engine
