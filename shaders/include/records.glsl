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

// Lights are read from a uniform buffer at constant offsets (scalar loads on
// SIMD executors such as lavapipe). Everything indexed by a value lavapipe
// cannot prove uniform (a tile, its list, its view, the ellipsoids in the
// list) is read through texel buffers instead: lavapipe (Mesa 22) treats only
// constants and push constants as uniform, reads a uniform buffer at any
// other index as one gather per member and a storage buffer lane by lane
// through the stack, but a texel fetch as one gather of 16 bytes per lane
// (measured on the score shader: tiles and lists -15 % time, views -4 %,
// the ellipsoids' coverage terms -5 %).
const uint kMaxLights = 8u;
// Number of lights, fixed when the pipeline is built (one pipeline per scene):
// a constant trip count lets the light loop unroll with constant uniform-buffer
// offsets, which SIMD executors read as scalars (measured: half of the score
// shader's time on lavapipe with a push-constant trip count).
layout(constant_id = 0) const uint kNumLights = 0u;
layout(std140, binding = 2) uniform Lights { LightRecord lights[kMaxLights]; };
// Per-pixel reads at per-lane addresses go through texel buffers (R32_UINT):
// texel fetch is a vectorised gather on SIMD executors, storage buffer reads
// are not. Pixels are packed r | g << 8 | b << 16.
// Frame constants precomputed on the host (FrameImages): n(target) and the
// background term's per-pixel units. The target and n(target) share one
// texel (one gather per pixel).
layout(binding = 5) uniform usamplerBuffer target_texels;           // RGBA32UI: packed target, n(target) r, g, b as float bits
layout(binding = 6) uniform usamplerBuffer background_texels;
layout(binding = 7) uniform usamplerBuffer background_unit_texels;  // RG32UI: bg_rgb, bg_norm units
layout(binding = 1) uniform usamplerBuffer projected_texels;        // ProjectedRecord = 8 RGBA32UI texels
// Tile records (one RGBA32UI texel each), the tiles' ellipsoid lists (R32UI)
// and the views (five RGBA32UI texels each): every invocation of a tile reads
// the same address (see above).
layout(binding = 3) uniform usamplerBuffer tile_texels;
layout(binding = 4) uniform usamplerBuffer list_texels;
layout(binding = 0) uniform usamplerBuffer view_texels;  // ViewRecord = 5 RGBA32UI texels

ViewRecord LoadView(uint i) {
  int w = int(i * 5u);
  uvec4 sizes = texelFetch(view_texels, w + 4);  // width, height, pixel_offset, pad
  return ViewRecord(uintBitsToFloat(texelFetch(view_texels, w)), uintBitsToFloat(texelFetch(view_texels, w + 1)),
                    uintBitsToFloat(texelFetch(view_texels, w + 2)), uintBitsToFloat(texelFetch(view_texels, w + 3)),
                    sizes.x, sizes.y, sizes.z, sizes.w);
}

TileRecord LoadTile(uint i) {
  uvec4 t = texelFetch(tile_texels, int(i));
  return TileRecord(t.x, t.y, t.z, t.w);
}
uint ListEntry(uint i) { return texelFetch(list_texels, int(i)).r; }

// Coverage and depth terms of global projected record e (its first four
// texels; the shading record is not read).
ProjectedRecord LoadCoverage(uint e) {
  int w = int(e * 8u);
  vec4 a = uintBitsToFloat(texelFetch(projected_texels, w + 0));
  vec4 b = uintBitsToFloat(texelFetch(projected_texels, w + 1));
  vec4 c = uintBitsToFloat(texelFetch(projected_texels, w + 2));
  vec4 d = uintBitsToFloat(texelFetch(projected_texels, w + 3));
  ProjectedRecord r;
  r.uc = a.x; r.vc = a.y; r.a = a.z; r.b = a.w;
  r.c = b.x; r.f = b.y; r.l0 = b.z; r.l1 = b.w;
  r.l2 = c.x; r.p0 = c.y; r.p1 = c.z; r.p2 = c.w;
  r.p3 = d.x; r.p4 = d.y; r.p5 = d.z;
  return r;
}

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
  uint tile_base;      // index of its first tile
  uint num_views;
  float ambient;
  uint has_background;
} pc;


#endif
