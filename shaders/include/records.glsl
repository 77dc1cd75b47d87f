// Buffer layouts shared by the engine's compute shaders. Mirrors the C++
// structs in src/engine/batch_prep.h (sizes 64, 128, 80, 48, 16 bytes; the
// same under std140 and std430 since every member is 4-byte or a vec4).
// Bindings 0-8 are common to score_tiles.comp and render.comp.
#ifndef ELLITRACK_RECORDS_GLSL
#define ELLITRACK_RECORDS_GLSL

struct ShadeRecord {  // world normal at x: N x + m; albedo; segment id
  float n00, n01, n02, n11;
  float n12, n22, m0, m1;
  float m2, r, g, b;
  uint segment, pad0, pad1, pad2;
};

struct ProjectedRecord {  // one ellipsoid in one view (image-space quadratic) + its shading
  float uc, vc, a, b;
  float c, f, l0, l1;
  float l2, p0, p1, p2;
  float p3, p4, p5;
  uint pad;
  ShadeRecord shade;
};



struct ViewRecord {  // world ray of pixel (u, v): centre + s * (w0 u + w1 v + w2)
  vec4 w0, w1, w2, centre;
  uint width, height, pixel_offset, pad;
};

struct LightRecord {
  vec4 position;   // xyz world, metres
  vec4 direction;  // xyz spot axis, w = cos(cut-off) (-2: point light)
  vec4 params;     // intensity, 1 / (cos(inner) - cos(cut-off)) (1e30: hard edge), unused, unused
};

struct TileRecord {
  uint candidate_view, origin, list_offset, list_count;
};

// Everything read per ellipsoid, per light and per view lives in uniform
// buffers: SIMD executors such as lavapipe read those far faster than storage
// buffers (measured 8-10x in the inner loop). Projected records are bound per
// chunk of candidate-views with a dynamic offset; index = global - pc.record_base.
const uint kMaxProjectedPerChunk = 512u;  // 64 KiB
const uint kMaxViews = 64u;
const uint kMaxLights = 8u;
// Number of lights, fixed when the pipeline is built (one pipeline per scene):
// a constant trip count lets the light loop unroll with constant uniform-buffer
// offsets, which SIMD executors read as scalars (measured: half of the score
// shader's time on lavapipe with a push-constant trip count).
layout(constant_id = 0) const uint kNumLights = 0u;
layout(std140, binding = 0) uniform Views { ViewRecord views[kMaxViews]; };
layout(std140, binding = 1) uniform Projected { ProjectedRecord projected[kMaxProjectedPerChunk]; };
layout(std140, binding = 2) uniform Lights { LightRecord lights[kMaxLights]; };
layout(std430, binding = 3) readonly buffer Tiles { TileRecord tiles[]; };
layout(std430, binding = 4) readonly buffer Lists { uint lists[]; };
// Per-pixel reads at per-lane addresses go through texel buffers (R32_UINT):
// texel fetch is a vectorised gather on SIMD executors, storage buffer reads
// are not. Pixels are packed r | g << 8 | b << 16.
// Frame constants precomputed on the host (FrameImages): n(target) and the
// background term's per-pixel units. The target and n(target) share one
// texel (one gather per pixel).
layout(binding = 5) uniform usamplerBuffer target_texels;           // RGBA32UI: packed target, n(target) r, g, b as float bits
layout(binding = 6) uniform usamplerBuffer background_texels;
layout(binding = 7) uniform usamplerBuffer background_unit_texels;  // RG32UI: bg_rgb, bg_norm units
layout(binding = 8) uniform usamplerBuffer projected_texels;        // binding 1's buffer as RGBA32UI texels, from record 0

uvec4 TargetTexel(uint px) { return texelFetch(target_texels, int(px)); }
uint TargetPixel(uint px) { return TargetTexel(px).x; }
uint BackgroundPixel(uint px) { return texelFetch(background_texels, int(px)).r; }
uvec2 BackgroundUnits(uint px) { return texelFetch(background_unit_texels, int(px)).rg; }

// Shading data of global projected record e (ProjectedRecord::shade: 8
// texels of 4 words per record, shade from texel 4). Four vector fetches:
// each texel fetch is a per-lane gather on SIMD executors.
ShadeRecord LoadShade(uint e) {
  int w = int(e * 8u + 4u);
  vec4 a = uintBitsToFloat(texelFetch(projected_texels, w + 0));
  vec4 b = uintBitsToFloat(texelFetch(projected_texels, w + 1));
  vec4 c = uintBitsToFloat(texelFetch(projected_texels, w + 2));
  uint segment = texelFetch(projected_texels, w + 3).r;
  return ShadeRecord(a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w, c.x, c.y, c.z, c.w, segment, 0u, 0u, 0u);
}

layout(push_constant) uniform Push {
  uint num_tiles;      // tiles in this dispatch
  uint tile_base;      // global index of its first tile
  uint record_base;    // global index of projected[0]
  uint num_views;
  float ambient;
  uint has_background;
} pc;


#endif
