#version 450
// Scores one tile (8x8 or 16x16 pixels) of one candidate-view per workgroup: ray-casts the
// tile's ellipsoid list per pixel, shades the nearest hit and accumulates the
// fixed-point colour differences over the mask. Writes 5 uints per tile to
// `partials` (rgb, norm, bg_rgb, bg_norm, mask pixels); reduce.comp sums them.
// CPU twin: ScoreTilesCpu (src/engine/cpu_engine.cc).
//
// Each invocation owns one column of 8 pixels, unrolled into scalars (local
// arrays indexed in loops become per-lane memory on SIMD executors), so the
// ellipsoid record and its du-only terms are loaded and computed once per 8
// pixels; the nearest-hit update is branch-free.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "raycast.glsl"

// A workgroup scores kTilesPerGroup tiles, each tile x tile/8 invocations
// (kRowGroups = tile/8 columns of 8 rows per lane column): 8 x 4 for four 8x8
// tiles, 16 x 2 for one 16x16 tile (specialisation constants set by the
// engine; batch_prep.h kDefaultTileSize). Each tile's invocations form whole
// subgroups (8-pixel tiles are used only where subgroups have <= 8 lanes).
layout(local_size_x_id = 1, local_size_y_id = 2) in;
layout(constant_id = 3) const uint kTilesPerGroup = 1u;
layout(constant_id = 4) const uint kRowGroups = 2u;

// Zeroed by the host before the dispatch; each subgroup adds its sums.
layout(std430, binding = 8) buffer Partials { uint partials[]; };

const uint kNone = 0xFFFFFFFFu;

#define TEST_ROW(k, best_s, best_e)                                           \
  {                                                           \
    float dv = float(v0 + k) - r.vc;                       \
    float q = CoverAt(r, du, dv);                             \
    float s = DepthAt(r, t, dv, q);                           \
    bool hit = q >= 0.0 && s > 0.0 && s < best_s;          \
    best_s = hit ? s : best_s;                          \
    best_e = hit ? e : best_e;                          \
  }

// Shades and scores row k. Runs in uniform control flow (no branch around
// it), so the light loop's uniform-buffer reads stay scalar on SIMD
// executors; rows without a hit are masked by selects.
#define ACCUMULATE(k, best_s, best_e)                                                   \
  {                                                                                     \
    uint v = v0 + k;                                                                    \
    bool hit = in_x && v < vw.height && best_e != kNone;                                \
    ShadeRecord sh = LoadShade(hit ? best_e : 0u);               \
    vec3 model = Shade(sh, vw, fu, float(v), hit ? best_s : 1.0);                       \
    uint px = vw.pixel_offset + min(v, vw.height - 1u) * vw.width + min(u, vw.width - 1u); \
    uvec4 tt = TargetTexel(px);                                                         \
    vec2 d = ColourDifference(model, UnpackRgb8(tt.x), uintBitsToFloat(tt.yzw));        \
    acc0 += hit ? ToUnits(d.x) : 0u;                                                    \
    acc1 += hit ? ToUnits(d.y) : 0u;                                                    \
    if (pc.has_background != 0u) {                                                     \
      uvec2 db = BackgroundUnits(px);                                                   \
      acc2 += hit ? db.x : 0u;                                                          \
      acc3 += hit ? db.y : 0u;                                                          \
    }                                                                                   \
    acc4 += hit ? 1u : 0u;                                                              \
  }

void main() {
  uint slot = gl_LocalInvocationID.y / kRowGroups;  // this invocation's tile in the workgroup
  uint local_tile = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * kTilesPerGroup + slot;
  if (local_tile >= pc.num_tiles) return;  // uniform per tile (no barriers follow)
  uint tile_index = pc.tile_base + local_tile;
  // Every invocation reads the same tile; broadcasting marks the values
  // subgroup-uniform so the loop over the tile's list and the shading below
  // run in uniform control flow.
  TileRecord tile = LoadTile(tile_index);
  tile.candidate_view = subgroupBroadcastFirst(tile.candidate_view);
  tile.origin = subgroupBroadcastFirst(tile.origin);
  tile.list_offset = subgroupBroadcastFirst(tile.list_offset);
  tile.list_count = subgroupBroadcastFirst(tile.list_count);
  ViewRecord vw = LoadView(tile.candidate_view % pc.num_views);
  uint u = (tile.origin & 0xFFFFu) + gl_LocalInvocationID.x;
  uint v0 = (tile.origin >> 16) + (gl_LocalInvocationID.y % kRowGroups) * 8u;
  float fu = float(u);

  float best_s0 = kNoHit, best_s1 = kNoHit, best_s2 = kNoHit, best_s3 = kNoHit;
  float best_s4 = kNoHit, best_s5 = kNoHit, best_s6 = kNoHit, best_s7 = kNoHit;
  uint best_e0 = kNone, best_e1 = kNone, best_e2 = kNone, best_e3 = kNone;
  uint best_e4 = kNone, best_e5 = kNone, best_e6 = kNone, best_e7 = kNone;
  for (uint i = 0u; i < tile.list_count; ++i) {
    uint e = ListEntry(tile.list_offset + i);
    ProjectedRecord r = LoadCoverage(e);
    float du = fu - r.uc;
    DepthTerms t = DepthTermsAt(r, du);
    TEST_ROW(0u, best_s0, best_e0) TEST_ROW(1u, best_s1, best_e1) TEST_ROW(2u, best_s2, best_e2)
    TEST_ROW(3u, best_s3, best_e3) TEST_ROW(4u, best_s4, best_e4) TEST_ROW(5u, best_s5, best_e5)
    TEST_ROW(6u, best_s6, best_e6) TEST_ROW(7u, best_s7, best_e7)
  }

  uint acc0 = 0u, acc1 = 0u, acc2 = 0u, acc3 = 0u, acc4 = 0u;
  bool in_x = u < vw.width;
  ACCUMULATE(0u, best_s0, best_e0) ACCUMULATE(1u, best_s1, best_e1) ACCUMULATE(2u, best_s2, best_e2)
  ACCUMULATE(3u, best_s3, best_e3) ACCUMULATE(4u, best_s4, best_e4) ACCUMULATE(5u, best_s5, best_e5)
  ACCUMULATE(6u, best_s6, best_e6) ACCUMULATE(7u, best_s7, best_e7)

  // Integer sums: exact and independent of order, so the subgroups' atomic
  // adds give the same partials on every run and every device.
  acc0 = subgroupAdd(acc0);
  acc1 = subgroupAdd(acc1);
  acc2 = subgroupAdd(acc2);
  acc3 = subgroupAdd(acc3);
  acc4 = subgroupAdd(acc4);
  if (subgroupElect()) {
    uint base = tile_index * 5u;
    if (acc0 != 0u) atomicAdd(partials[base + 0u], acc0);
    if (acc1 != 0u) atomicAdd(partials[base + 1u], acc1);
    if (acc2 != 0u) atomicAdd(partials[base + 2u], acc2);
    if (acc3 != 0u) atomicAdd(partials[base + 3u], acc3);
    if (acc4 != 0u) atomicAdd(partials[base + 4u], acc4);
  }
}
