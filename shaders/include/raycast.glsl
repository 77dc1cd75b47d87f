// Per-pixel ray casting, shading and colour difference. The CPU twin is
// src/engine/pixel_kernel.h: the same operations in the same order. Values
// that decide coverage are `precise` (no contraction or reassociation), so
// coverage masks match the twin bit for bit.
#ifndef ELLITRACK_RAYCAST_GLSL
#define ELLITRACK_RAYCAST_GLSL

#extension GL_GOOGLE_include_directive : require
#include "records.glsl"

const float kNoHit = 3.0e38;
const float kScoreUnitsPerOne = 65536.0;

// Coverage quadratic: >= 0 inside the ellipse. du, dv: pixel minus centre.
float CoverAt(ProjectedRecord r, float du, float dv) {
  precise float ta = r.a * du;
  precise float A = ta * du + r.f;
  precise float B = r.b * du;
  precise float tc = r.c * dv;
  precise float q = A + dv * (B + tc);
  return q;
}

// Terms of the depth that depend on du only (hoisted out of the row loop).
struct DepthTerms {
  float lin_u;   // l0 + l1 du
  float quad_u;  // p0 + p1 du + p3 du^2
  float quad_v;  // p2 + p4 du
};

DepthTerms DepthTermsAt(ProjectedRecord r, float du) {
  precise float lin_u = r.l0 + r.l1 * du;
  precise float quad_u = r.p0 + r.p1 * du + r.p3 * du * du;
  precise float quad_v = r.p2 + r.p4 * du;
  return DepthTerms(lin_u, quad_u, quad_v);
}

// Camera depth (metres) of the near intersection where q = CoverAt(...) >= 0;
// for q < 0 the value is meaningless (callers test q first).
float DepthAt(ProjectedRecord r, DepthTerms t, float dv, float q) {
  precise float lin = t.lin_u + r.l2 * dv;
  precise float quad = t.quad_u + dv * (t.quad_v + r.p5 * dv);
  precise float s = (-lin - sqrt(max(q, 0.0))) / quad;
  return s;
}

vec3 UnpackRgb8(uint p) {
  const float k = 1.0 / 255.0;
  return vec3(float(p & 0xFFu) * k, float((p >> 8) & 0xFFu) * k, float((p >> 16) & 0xFFu) * k);
}

uint PackRgb8(vec3 c) {
  uvec3 b = uvec3(clamp(c, 0.0, 1.0) * 255.0 + 0.5);
  return b.x | (b.y << 8) | (b.z << 16);
}

// Smoothstep of t, clamped to [0, 1].
float SmoothRamp(float t) {
  t = clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Lambert-shaded colour of ellipsoid `sh` hit at camera depth s on pixel (u, v) of view `vw`.
// Branch-free: one formula for point, hard and soft spot lights (LightRecord).
vec3 Shade(ShadeRecord sh, ViewRecord vw, float u, float v, float s) {
  vec3 ray = vw.w0.xyz * u + vw.w1.xyz * v + vw.w2.xyz;
  vec3 x = vw.centre.xyz + s * ray;
  vec3 n = vec3(sh.n00 * x.x + sh.n01 * x.y + sh.n02 * x.z + sh.m0,
                sh.n01 * x.x + sh.n11 * x.y + sh.n12 * x.z + sh.m1,
                sh.n02 * x.x + sh.n12 * x.y + sh.n22 * x.z + sh.m2);
  n = n * inversesqrt(dot(n, n));
  float light = pc.ambient;
  for (uint i = 0u; i < kNumLights; ++i) {
    LightRecord L = lights[i];
    vec3 l = L.position.xyz - x;
    l = l * inversesqrt(dot(l, l));
    float ndl = max(dot(n, l), 0.0);
    float cosang = -dot(l, L.direction.xyz);
    light += L.params.x * ndl * SmoothRamp((cosang - L.direction.w) * L.params.y);
  }
  return clamp(vec3(sh.r, sh.g, sh.b) * light, 0.0, 1.0);
}

vec3 NormalisedColour(vec3 c) {
  float s = c.r + c.g + c.b;
  return s > 0.0 ? c / s : vec3(1.0 / 3.0);
}

// |a - b| summed over R, G, B (x) and over normalised R, G, B (y); nb = n(b),
// precomputed per target pixel on the host (FrameImages).
vec2 ColourDifference(vec3 a, vec3 b, vec3 nb) {
  vec3 d = abs(a - b);
  vec3 dn = abs(NormalisedColour(a) - nb);
  return vec2(d.r + d.g + d.b, dn.r + dn.g + dn.b);
}

uint ToUnits(float x) { return uint(x * kScoreUnitsPerOne + 0.5); }

#endif
