#version 450
// Renders one candidate into every view with the same ray casting and
// shading as score_tiles.comp. Writes per pixel: the model image (model over
// background, or over black), the segment id (255 = no model) and the
// target-through-mask image. Tiles cover every pixel (all_tiles).
// CPU twin: CpuEngine::RenderViews (src/engine/cpu_engine.cc).
#extension GL_GOOGLE_include_directive : require
#include "raycast.glsl"

layout(local_size_x_id = 1, local_size_y_id = 2) in;  // one pixel per invocation; tile x tile (specialisation)

layout(std430, binding = 8) writeonly buffer ModelImage { uint model_pixels[]; };
layout(std430, binding = 9) writeonly buffer SegmentImage { uint segment_pixels[]; };
layout(std430, binding = 10) writeonly buffer MaskedTarget { uint masked_target_pixels[]; };

void main() {
  uint local_tile = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  if (local_tile >= pc.num_tiles) return;
  TileRecord tile = LoadTile(pc.tile_base + local_tile);
  ViewRecord vw = LoadView(tile.candidate_view % pc.num_views);
  uint u = (tile.origin & 0xFFFFu) + gl_LocalInvocationID.x;
  uint v = (tile.origin >> 16) + gl_LocalInvocationID.y;
  if (u >= vw.width || v >= vw.height) return;
  float fu = float(u);
  float best_s = kNoHit;
  uint best_e = 0xFFFFFFFFu;
  for (uint i = 0u; i < tile.list_count; ++i) {
    uint e = ListEntry(tile.list_offset + i);
    ProjectedRecord r = LoadCoverage(e);
    float du = fu - r.uc;
    float dv = float(v) - r.vc;
    float q = CoverAt(r, du, dv);
    float s = DepthAt(r, DepthTermsAt(r, du), dv, q);
    bool hit = q >= 0.0 && s > 0.0 && s < best_s;
    best_s = hit ? s : best_s;
    best_e = hit ? e : best_e;
  }
  uint px = vw.pixel_offset + v * vw.width + u;
  if (best_e == 0xFFFFFFFFu) {
    model_pixels[px] = pc.has_background != 0u ? BackgroundPixel(px) : 0u;
    segment_pixels[px] = 255u;
    masked_target_pixels[px] = 0u;
  } else {
    ShadeRecord sh = LoadShade(best_e);
    model_pixels[px] = PackRgb8(Shade(sh, vw, fu, float(v), best_s));
    segment_pixels[px] = sh.segment;
    masked_target_pixels[px] = TargetPixel(px);
  }
}
