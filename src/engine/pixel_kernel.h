// CPU twin of shaders/include/raycast.glsl: the same float operations in the
// same order (this code is compiled with -ffp-contract=off, the GLSL marks
// coverage arithmetic `precise`), so coverage decisions match bit for bit and
// colours match to rounding of sqrt/division.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "engine/batch_prep.h"

namespace ellitrack::engine::kernel {

inline constexpr float kNoHit = 3.0e38f;
inline constexpr std::uint32_t kNoEllipsoid = 0xFFFFFFFFu;

inline float CoverAt(const ProjectedRecord& r, float du, float dv) {
  const float ta = r.a * du;
  const float A = ta * du + r.f;
  const float B = r.b * du;
  const float tc = r.c * dv;
  return A + dv * (B + tc);
}

// Depth terms that depend on du only (the shaders hoist them out of rows).
struct DepthTerms {
  float lin_u, quad_u, quad_v;
};

inline DepthTerms DepthTermsAt(const ProjectedRecord& r, float du) {
  return {r.l0 + r.l1 * du, r.p0 + r.p1 * du + r.p3 * du * du, r.p2 + r.p4 * du};
}

// Camera depth (m) of the near intersection where q = CoverAt(...) >= 0.
inline float DepthAt(const ProjectedRecord& r, const DepthTerms& t, float dv, float q) {
  const float lin = t.lin_u + r.l2 * dv;
  const float quad = t.quad_u + dv * (t.quad_v + r.p5 * dv);
  return (-lin - std::sqrt(std::max(q, 0.0f))) / quad;
}

inline float DepthAt(const ProjectedRecord& r, float du, float dv, float q) {
  return DepthAt(r, DepthTermsAt(r, du), dv, q);
}

inline glm::vec3 UnpackRgb8(std::uint32_t p) {
  constexpr float k = 1.0f / 255.0f;
  return {static_cast<float>(p & 0xFFu) * k, static_cast<float>((p >> 8) & 0xFFu) * k,
          static_cast<float>((p >> 16) & 0xFFu) * k};
}

inline std::uint32_t PackRgb8(glm::vec3 c) {
  const auto b = [](float x) { return static_cast<std::uint32_t>(std::clamp(x, 0.0f, 1.0f) * 255.0f + 0.5f); };
  return b(c.r) | (b(c.g) << 8) | (b(c.b) << 16);
}

// Smoothstep of t, clamped to [0, 1].
inline float SmoothRamp(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// The engine's lighting formula: albedo * (ambient + sum over lights of
// intensity * max(0, n.l) * spot factor), clamped to [0, 1]. x: the world
// point (m); n: the outward normal there, any length > 0. Shared with the
// synthetic-truth renderer (synth/target_render.h), so both shade alike.
// Branch-free like the shader (LightRecord holds the spot ramp's start and
// inverse width, so point, hard and soft spot lights take one formula).
inline glm::vec3 ShadeAt(glm::vec3 albedo, glm::vec3 x, glm::vec3 n, std::span<const LightRecord> lights,
                         float ambient) {
  n = n * (1.0f / std::sqrt(glm::dot(n, n)));
  float light = ambient;
  for (const LightRecord& L : lights) {
    glm::vec3 l = glm::vec3(L.position[0], L.position[1], L.position[2]) - x;
    l = l * (1.0f / std::sqrt(glm::dot(l, l)));
    const float ndl = std::max(glm::dot(n, l), 0.0f);
    const float cosang = -glm::dot(l, glm::vec3(L.direction[0], L.direction[1], L.direction[2]));
    const float spot = SmoothRamp((cosang - L.direction[3]) * L.params[1]);
    light += L.params[0] * ndl * spot;
  }
  return glm::clamp(albedo * light, 0.0f, 1.0f);
}

// Shading of ellipsoid `sh` at camera depth s (m) on the ray of pixel (u, v).
inline glm::vec3 Shade(const ShadeRecord& sh, const ViewRecord& vw, std::span<const LightRecord> lights,
                       float ambient, float u, float v, float s) {
  const glm::vec3 w0(vw.w0[0], vw.w0[1], vw.w0[2]), w1(vw.w1[0], vw.w1[1], vw.w1[2]),
      w2(vw.w2[0], vw.w2[1], vw.w2[2]), centre(vw.centre[0], vw.centre[1], vw.centre[2]);
  const glm::vec3 ray = w0 * u + w1 * v + w2;
  const glm::vec3 x = centre + s * ray;
  const glm::vec3 n(sh.n00 * x.x + sh.n01 * x.y + sh.n02 * x.z + sh.m0,
                    sh.n01 * x.x + sh.n11 * x.y + sh.n12 * x.z + sh.m1,
                    sh.n02 * x.x + sh.n12 * x.y + sh.n22 * x.z + sh.m2);
  return ShadeAt(glm::vec3(sh.r, sh.g, sh.b), x, n, lights, ambient);
}

inline glm::vec3 NormalisedColour(glm::vec3 c) {
  const float s = c.r + c.g + c.b;
  return s > 0.0f ? c / s : glm::vec3(1.0f / 3.0f);
}

// |a - b| summed over R, G, B (x) and over normalised R, G, B (y); nb = n(b)
// (a per-pixel constant of the frame for targets: FrameImages precomputes it).
inline glm::vec2 ColourDifference(glm::vec3 a, glm::vec3 b, glm::vec3 nb) {
  const glm::vec3 d = glm::abs(a - b);
  const glm::vec3 dn = glm::abs(NormalisedColour(a) - nb);
  return {d.r + d.g + d.b, dn.r + dn.g + dn.b};
}

inline glm::vec2 ColourDifference(glm::vec3 a, glm::vec3 b) { return ColourDifference(a, b, NormalisedColour(b)); }

inline std::uint32_t ToUnits(float x) { return static_cast<std::uint32_t>(x * 65536.0f + 0.5f); }

// Nearest hit at pixel (u, v) among a tile's list: sets best_s / best_e
// (kNoEllipsoid when nothing covers the pixel).
inline void NearestHit(const PreparedBatch& prep, const TileRecord& tile, std::uint32_t u, std::uint32_t v,
                       float& best_s, std::uint32_t& best_e) {
  best_s = kNoHit;
  best_e = kNoEllipsoid;
  const float fu = static_cast<float>(u);
  for (std::uint32_t i = 0; i < tile.list_count; ++i) {
    const std::uint32_t e = prep.lists[tile.list_offset + i];
    const ProjectedRecord& r = prep.projected[e];
    const float du = fu - r.uc;
    const float dv = static_cast<float>(v) - r.vc;
    const float q = CoverAt(r, du, dv);
    const float s = DepthAt(r, du, dv, q);
    if (q >= 0.0f && s > 0.0f && s < best_s) {
      best_s = s;
      best_e = e;
    }
  }
}

}  // namespace ellitrack::engine::kernel
