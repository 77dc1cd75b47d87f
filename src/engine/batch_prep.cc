#include "engine/batch_prep.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <string>

#include <glm/gtc/matrix_access.hpp>

#include "core/error.h"
#include "core/parallel.h"

namespace ellitrack::engine {
namespace {

bool Finite(const Ellipsoid& e) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(e.offset[i]) || !std::isfinite(e.colour[i])) return false;
    for (int j = 0; j < 3; ++j)
      if (!std::isfinite(e.linear[i][j])) return false;
  }
  return true;
}

glm::dmat3 InverseK(const View& v) {
  // Column-major: K^-1 = [[1/fx, 0, -cx/fx], [0, 1/fy, -cy/fy], [0, 0, 1]].
  glm::dmat3 k(1.0);
  k[0][0] = 1.0 / v.fx;
  k[1][1] = 1.0 / v.fy;
  k[2][0] = -v.cx / v.fx;
  k[2][1] = -v.cy / v.fy;
  return k;
}

}  // namespace

View View::AtLevel(int level) const {
  View out = *this;
  const double s = std::ldexp(1.0, -level);
  out.fx = fx * s;
  out.fy = fy * s;
  out.cx = (cx + 0.5) * s - 0.5;
  out.cy = (cy + 0.5) * s - 0.5;
  out.width = (width + (1 << level) - 1) >> level;
  out.height = (height + (1 << level) - 1) >> level;
  return out;
}

double Total(const ViewScore& s, const ScoreWeights& w) {
  double total = w.rgb * s.rgb() + w.norm * s.norm();
  if (w.background) total -= w.rgb * s.bg_rgb() + w.norm * s.bg_norm();
  return total;
}

bool ProjectEllipsoid(const Ellipsoid& e, const View& view, ProjectedRecord& out, int bbox[4]) {
  const glm::dmat3& R = view.cam_from_world.rotation;
  const glm::dvec3 centre_world = -(glm::transpose(R) * view.cam_from_world.translation);
  const glm::dmat3& M = e.linear;
  const glm::dvec3 o = M * centre_world + e.offset;  // camera centre in unit-sphere space
  const double k0 = glm::dot(o, o) - 1.0;
  if (!(k0 > 1e-9)) return false;  // camera inside (or on) the ellipsoid

  // Nearest camera depth of the ellipsoid: z(centre) - |M^-T r3|.
  const glm::dmat3 M_inv = glm::inverse(M);
  const glm::dvec3 r3 = glm::row(R, 2);
  const glm::dvec3 ell_centre = -(M_inv * e.offset);
  const double z_centre = glm::dot(r3, ell_centre) + view.cam_from_world.translation.z;
  const double z_min = z_centre - glm::length(glm::transpose(M_inv) * r3);
  if (!(z_min > kNearPlane)) return false;

  // Sphere-space ray direction for normalised image point q = (x, y, 1): G q.
  const glm::dmat3 G = M * glm::transpose(R);
  const glm::dvec3 L = glm::transpose(G) * o;
  const glm::dmat3 P = glm::transpose(G) * G;
  const glm::dmat3 Q = glm::outerProduct(L, L) - k0 * P;
  const glm::dmat3 Ki = InverseK(view);
  const glm::dmat3 Kit = glm::transpose(Ki);
  const glm::dmat3 Qp = Kit * Q * Ki;
  const glm::dmat3 Pp = Kit * P * Ki;
  const glm::dvec3 Lp = Kit * L;

  // Centre of the image ellipse: gradient of q^T Qp q vanishes in u and v.
  const double A = Qp[0][0], B = Qp[1][0], C = Qp[1][1], D = Qp[2][0], E = Qp[2][1], F = Qp[2][2];
  const double det = A * C - B * B;
  if (!(det > 0.0) || !(A < 0.0)) return false;  // not a bounded ellipse (degenerate view)
  const double uc = (-D * C + E * B) / det;
  const double vc = (-E * A + D * B) / det;
  const double k = D * uc + E * vc + F;
  if (!(k > 0.0)) return false;
  const double sk = std::sqrt(k);
  const glm::dvec3 qc(uc, vc, 1.0);
  const glm::dvec3 Pq = Pp * qc;

  const double a = A / k, b = 2.0 * B / k, c = C / k;
  out.uc = static_cast<float>(uc);
  out.vc = static_cast<float>(vc);
  out.a = static_cast<float>(a);
  out.b = static_cast<float>(b);
  out.c = static_cast<float>(c);
  out.f = 1.0f;
  out.l0 = static_cast<float>(glm::dot(Lp, qc) / sk);
  out.l1 = static_cast<float>(Lp.x / sk);
  out.l2 = static_cast<float>(Lp.y / sk);
  out.p0 = static_cast<float>(glm::dot(qc, Pq) / sk);
  out.p1 = static_cast<float>(2.0 * Pq.x / sk);
  out.p2 = static_cast<float>(2.0 * Pq.y / sk);
  out.p3 = static_cast<float>(Pp[0][0] / sk);
  out.p4 = static_cast<float>(2.0 * Pp[1][0] / sk);
  out.p5 = static_cast<float>(Pp[1][1] / sk);

  const double disc = 4.0 * a * c - b * b;  // > 0 for an ellipse
  const double hu = std::sqrt(-4.0 * c / disc);
  const double hv = std::sqrt(-4.0 * a / disc);
  bbox[0] = static_cast<int>(std::floor(uc - hu)) - 1;
  bbox[1] = static_cast<int>(std::floor(vc - hv)) - 1;
  bbox[2] = static_cast<int>(std::ceil(uc + hu)) + 1;
  bbox[3] = static_cast<int>(std::ceil(vc + hv)) + 1;
  return true;
}

ShadeRecord MakeShadeRecord(const Ellipsoid& e) {
  const glm::dmat3 N = glm::transpose(e.linear) * e.linear;
  const glm::dvec3 m = glm::transpose(e.linear) * e.offset;
  ShadeRecord r{};
  r.n00 = static_cast<float>(N[0][0]);
  r.n01 = static_cast<float>(N[1][0]);
  r.n02 = static_cast<float>(N[2][0]);
  r.n11 = static_cast<float>(N[1][1]);
  r.n12 = static_cast<float>(N[2][1]);
  r.n22 = static_cast<float>(N[2][2]);
  r.m0 = static_cast<float>(m.x);
  r.m1 = static_cast<float>(m.y);
  r.m2 = static_cast<float>(m.z);
  r.r = std::clamp(e.colour.r, 0.0f, 1.0f);
  r.g = std::clamp(e.colour.g, 0.0f, 1.0f);
  r.b = std::clamp(e.colour.b, 0.0f, 1.0f);
  r.segment = e.segment;
  return r;
}

std::vector<ViewRecord> MakeViewRecords(std::span<const View> views) {
  std::vector<ViewRecord> out;
  std::uint32_t offset = 0;
  for (const View& v : views) {
    const glm::dmat3 W = glm::transpose(v.cam_from_world.rotation) * InverseK(v);  // world_from_pixel ray
    const glm::dvec3 centre = -(glm::transpose(v.cam_from_world.rotation) * v.cam_from_world.translation);
    ViewRecord r{};
    for (int i = 0; i < 3; ++i) {
      r.w0[i] = static_cast<float>(W[0][i]);
      r.w1[i] = static_cast<float>(W[1][i]);
      r.w2[i] = static_cast<float>(W[2][i]);
      r.centre[i] = static_cast<float>(centre[i]);
    }
    r.width = static_cast<std::uint32_t>(v.width);
    r.height = static_cast<std::uint32_t>(v.height);
    r.pixel_offset = offset;
    offset += r.width * r.height;
    out.push_back(r);
  }
  return out;
}

std::vector<LightRecord> MakeLightRecords(const Lighting& lighting) {
  std::vector<LightRecord> out;
  for (const Light& l : lighting.lights) {
    LightRecord r{};
    const glm::dvec3 dir = glm::normalize(l.direction_world);
    const bool spot = l.cone_half_angle_deg < 180.0;
    const double cut = glm::radians(std::clamp(l.cone_half_angle_deg, 0.0, 180.0));
    const double inner = std::max(0.0, cut - glm::radians(std::max(0.0, l.penumbra_deg)));
    for (int i = 0; i < 3; ++i) {
      r.position[i] = static_cast<float>(l.position_world[i]);
      r.direction[i] = static_cast<float>(dir[i]);
    }
    // The spot factor's ramp (LightRecord): from cos(cut) up to cos(inner);
    // a point light's ramp starts below -1, so every point is lit.
    const double width = std::cos(inner) - std::cos(cut);
    r.direction[3] = spot ? static_cast<float>(std::cos(cut)) : -2.0f;
    r.params[0] = static_cast<float>(l.intensity);
    r.params[1] = spot && width > 1e-6 ? static_cast<float>(1.0 / width) : (spot ? 1e30f : 1.0f);
    out.push_back(r);
  }
  return out;
}

namespace {

// Whether the covered region of `r` (q >= 0, pixel coordinates) may reach
// the pixel-centre rectangle [u0, u1] x [v0, v1], conservatively: the
// rectangle is widened by a pixel and q's maximum over it (q is concave:
// at the centre when inside, else on an edge) compared with a small
// negative margin, so float rounding in the shaders never drops a covered
// pixel. A conic that is not a bounded ellipse always may.
bool EllipseMayTouch(const ProjectedRecord& r, double u0, double v0, double u1, double v1) {
  const double a = r.a, b = r.b, c = r.c, f = r.f, uc = r.uc, vc = r.vc;
  if (!(a < 0 && c < 0 && 4 * a * c - b * b > 0)) return true;
  const double x0 = u0 - 1 - uc, x1 = u1 + 1 - uc, y0 = v0 - 1 - vc, y1 = v1 + 1 - vc;
  if (x0 <= 0 && 0 <= x1 && y0 <= 0 && 0 <= y1) return true;
  auto q = [&](double x, double y) { return a * x * x + b * x * y + c * y * y + f; };
  double best = -std::numeric_limits<double>::infinity();
  for (double x : {x0, x1}) best = std::max(best, q(x, std::clamp(-b * x / (2 * c), y0, y1)));
  for (double y : {y0, y1}) best = std::max(best, q(std::clamp(-b * y / (2 * a), x0, x1), y));
  return best >= -1e-6 * (std::abs(f) + 1.0);
}

// One drawn ellipsoid of a candidate-view: its tile bounding box and the
// tiles (global index ty * tiles_x + tx) its ellipse may touch, cells[begin, end).
struct Box {
  std::uint32_t e;
  int tx0, ty0, tx1, ty1;
  std::uint32_t begin, end;
};

// The reference's ellipsoids per tile of one view (incremental batches):
// tiles of the rectangle [x0, x0 + w) x [y0, y0 + h), ellipsoid indices
// ascending, items[begin[t], begin[t + 1]) for local tile t.
struct TileLists {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<std::uint32_t> begin, items;

  std::span<const std::uint32_t> At(int tx, int ty) const {
    if (tx < x0 || ty < y0 || tx >= x0 + w || ty >= y0 + h) return {};
    const std::size_t t = static_cast<std::size_t>((ty - y0) * w + (tx - x0));
    return std::span<const std::uint32_t>(items.data() + begin[t], begin[t + 1] - begin[t]);
  }
};

TileLists MakeTileLists(const std::vector<Box>& boxes, const std::vector<std::uint32_t>& cells, int tiles_x) {
  TileLists l;
  if (boxes.empty()) return l;
  int x1 = -1, y1 = -1;
  l.x0 = boxes[0].tx0, l.y0 = boxes[0].ty0;
  for (const Box& b : boxes)
    l.x0 = std::min(l.x0, b.tx0), l.y0 = std::min(l.y0, b.ty0), x1 = std::max(x1, b.tx1), y1 = std::max(y1, b.ty1);
  l.w = x1 - l.x0 + 1, l.h = y1 - l.y0 + 1;
  auto local = [&](std::uint32_t cell) {
    const int tx = static_cast<int>(cell) % tiles_x, ty = static_cast<int>(cell) / tiles_x;
    return static_cast<std::size_t>((ty - l.y0) * l.w + (tx - l.x0));
  };
  l.begin.assign(static_cast<std::size_t>(l.w * l.h) + 1, 0);
  for (std::uint32_t cell : cells) ++l.begin[local(cell) + 1];
  for (std::size_t t = 1; t < l.begin.size(); ++t) l.begin[t] += l.begin[t - 1];
  l.items.resize(cells.size());
  std::vector<std::uint32_t> fill(l.begin.begin(), l.begin.end() - 1);
  for (const Box& b : boxes)  // in ellipsoid order: each tile's items ascend
    for (std::uint32_t i = b.begin; i < b.end; ++i) l.items[fill[local(cells[i])]++] = b.e;
  return l;
}

}  // namespace

PreparedBatch PrepareBatch(const Batch& batch, std::span<const View> views, bool all_tiles, bool reference_cached,
                           int tile_size) {
  if (tile_size != 8 && tile_size != 16) throw InvalidArgument("tile size must be 8 or 16, not " + std::to_string(tile_size));
  if (batch.num_candidates <= 0) throw InvalidArgument("empty batch: no candidates to score");
  if (views.empty()) throw InvalidArgument("no views: set the scene's cameras before scoring");
  if (batch.ellipsoids.empty() || batch.ellipsoids.size() % static_cast<std::size_t>(batch.num_candidates) != 0)
    throw InvalidArgument("batch: " + std::to_string(batch.ellipsoids.size()) + " ellipsoids do not divide into " +
                          std::to_string(batch.num_candidates) + " candidates");
  PreparedBatch out;
  out.tile_size = tile_size;
  out.num_candidates = batch.num_candidates;
  out.num_views = static_cast<int>(views.size());
  out.per_candidate = static_cast<int>(batch.ellipsoids.size() / static_cast<std::size_t>(batch.num_candidates));
  const std::size_t N = static_cast<std::size_t>(out.num_candidates);
  const std::size_t V = views.size();
  const std::size_t E = static_cast<std::size_t>(out.per_candidate);
  for (std::size_t i = 0; i < batch.ellipsoids.size(); ++i)
    if (!Finite(batch.ellipsoids[i]))
      throw InvalidArgument("batch: ellipsoid " + std::to_string(i % E) + " of candidate " +
                            std::to_string(i / E) + " has a non-finite parameter (NaN or inf)");

  out.projected.resize(N * V * E);
  // Per candidate-view tiles and lists, built in parallel, then concatenated.
  std::vector<std::vector<TileRecord>> tiles(N * V);
  std::vector<std::vector<std::uint32_t>> lists(N * V);
  std::vector<std::uint64_t> performed(N * V, 0), brute(N * V, 0);

  out.incremental = batch.incremental && batch.culling && !all_tiles && N > 1;
  out.reference_cached = out.incremental && reference_cached;
  for (const View& view : views) {
    out.tiles_x.push_back((view.width + tile_size - 1) / tile_size);
    out.tiles_y.push_back((view.height + tile_size - 1) / tile_size);
  }
  // Per candidate-view: the drawn ellipsoids' boxes and the tiles they may touch.
  std::vector<std::vector<Box>> boxes_of(N * V);
  std::vector<std::vector<std::uint32_t>> cells_of(N * V);
  // Incremental batches, per view of the reference: whether each ellipsoid
  // was projected, and its ellipsoids per tile. A candidate's ellipsoid
  // equal to the reference's takes its record and tiles from there (the
  // same computation, done once).
  std::vector<std::vector<std::uint8_t>> ref_projected(out.incremental ? V : 0, std::vector<std::uint8_t>(E, 0));
  std::vector<TileLists> ref_lists(out.incremental ? V : 0);

  // An incremental candidate's tiles: those an ellipsoid that differs from
  // the reference's may touch, in either pose (row-major), each listing the
  // reference's unchanged ellipsoids there and the changed ones in this
  // pose, ascending. Work in proportion to the change, not to the body.
  auto EmitChangedTiles = [&](std::size_t cv, std::size_t vi) {
    const std::size_t cand = cv / V;
    const View& view = views[vi];
    const int tiles_x = out.tiles_x[vi];
    std::vector<std::uint8_t> changed(E, 0);
    for (std::size_t e = 0; e < E; ++e) changed[e] = !(batch.ellipsoids[cand * E + e] == batch.ellipsoids[e]);
    // The rectangle of tiles the changed ellipsoids' boxes span, in either
    // pose (only changed ellipsoids have boxes of their own in boxes_of[cv]).
    int x0 = tiles_x, y0 = out.tiles_y[vi], x1 = -1, y1 = -1;
    auto extend = [&](const Box& b) {
      x0 = std::min(x0, b.tx0), y0 = std::min(y0, b.ty0), x1 = std::max(x1, b.tx1), y1 = std::max(y1, b.ty1);
    };
    for (const Box& b : boxes_of[cv]) extend(b);
    for (const Box& b : boxes_of[vi])
      if (changed[b.e]) extend(b);
    if (x1 < x0) return;
    const int w = x1 - x0 + 1;
    auto local = [&](std::uint32_t cell) {
      const int tx = static_cast<int>(cell) % tiles_x, ty = static_cast<int>(cell) / tiles_x;
      return static_cast<std::size_t>((ty - y0) * w + (tx - x0));
    };
    // Per tile of the rectangle: touched in either pose, and this pose's
    // changed ellipsoids there (counting sort; boxes come in ellipsoid order,
    // so each tile's entries ascend).
    const std::size_t area = static_cast<std::size_t>(w) * static_cast<std::size_t>(y1 - y0 + 1);
    std::vector<std::uint8_t> touched(area, 0);
    std::vector<std::uint32_t> now_begin(area + 1, 0);
    for (const Box& b : boxes_of[vi])
      if (changed[b.e])
        for (std::uint32_t i = b.begin; i < b.end; ++i) touched[local(cells_of[vi][i])] = 1;
    for (const Box& b : boxes_of[cv])
      for (std::uint32_t i = b.begin; i < b.end; ++i) {
        const std::size_t t = local(cells_of[cv][i]);
        touched[t] = 1;
        ++now_begin[t + 1];
      }
    for (std::size_t t = 0; t < area; ++t) now_begin[t + 1] += now_begin[t];
    std::vector<std::uint32_t> now(now_begin[area]);
    {
      std::vector<std::uint32_t> fill(now_begin.begin(), now_begin.end() - 1);
      for (const Box& b : boxes_of[cv])
        for (std::uint32_t i = b.begin; i < b.end; ++i) now[fill[local(cells_of[cv][i])]++] = b.e;
    }
    for (int ty = y0; ty <= y1; ++ty)
      for (int tx = x0; tx <= x1; ++tx) {  // row-major
        const std::size_t t = static_cast<std::size_t>((ty - y0) * w + (tx - x0));
        if (!touched[t]) continue;
        TileRecord tr{static_cast<std::uint32_t>(cv),
                      static_cast<std::uint32_t>(tx * tile_size) | (static_cast<std::uint32_t>(ty * tile_size) << 16),
                      static_cast<std::uint32_t>(lists[cv].size()), 0};
        // Merge the reference's unchanged ellipsoids with this pose's changed ones.
        const std::span<const std::uint32_t> ref = ref_lists[vi].At(tx, ty);
        std::size_t r = 0, k = now_begin[t];
        const std::size_t k_end = now_begin[t + 1];
        for (;;) {
          while (r < ref.size() && changed[ref[r]]) ++r;
          const bool have_ref = r < ref.size(), have_now = k < k_end;
          if (!have_ref && !have_now) break;
          const std::uint32_t e = have_ref && (!have_now || ref[r] < now[k]) ? ref[r++] : now[k++];
          lists[cv].push_back(static_cast<std::uint32_t>(cv * E + e));
          ++tr.list_count;
        }
        const std::uint32_t tw = static_cast<std::uint32_t>(std::min(tile_size, view.width - tx * tile_size));
        const std::uint32_t th = static_cast<std::uint32_t>(std::min(tile_size, view.height - ty * tile_size));
        performed[cv] += static_cast<std::uint64_t>(tw) * th * tr.list_count;
        tiles[cv].push_back(tr);
      }
  };

  auto process = [&](std::size_t cv) {
    const std::size_t cand = cv / V, vi = cv % V;
    const View& view = views[vi];
    const int tiles_x = out.tiles_x[vi];
    const int tiles_y = out.tiles_y[vi];
    std::vector<Box>& boxes = boxes_of[cv];
    std::vector<std::uint32_t>& cells = cells_of[cv];
    const bool is_reference = out.incremental && cand == 0;
    for (std::size_t e = 0; e < E; ++e) {
      const Ellipsoid& ell = batch.ellipsoids[cand * E + e];
      ProjectedRecord& rec = out.projected[cv * E + e];
      if (out.incremental && cand > 0 && ell == batch.ellipsoids[e]) {  // unchanged: the reference's
        rec = out.projected[vi * E + e];  // (its tiles: ref_lists)
        if (ref_projected[vi][e])
          brute[cv] += static_cast<std::uint64_t>(view.width) * static_cast<std::uint64_t>(view.height);
        continue;
      }
      rec = ProjectedRecord{};
      rec.shade = MakeShadeRecord(ell);
      if (ell.segment >= 64 || !((batch.active_segments >> ell.segment) & 1u)) continue;
      int bb[4];
      if (!ProjectEllipsoid(ell, view, rec, bb)) continue;
      if (is_reference) ref_projected[vi][e] = 1;
      brute[cv] += static_cast<std::uint64_t>(view.width) * static_cast<std::uint64_t>(view.height);
      if (!batch.culling) {
        bb[0] = 0, bb[1] = 0, bb[2] = view.width - 1, bb[3] = view.height - 1;
      }
      bb[0] = std::max(bb[0], 0), bb[1] = std::max(bb[1], 0);
      bb[2] = std::min(bb[2], view.width - 1), bb[3] = std::min(bb[3], view.height - 1);
      if (bb[0] > bb[2] || bb[1] > bb[3]) continue;  // off-image
      Box b{static_cast<std::uint32_t>(e), bb[0] / tile_size, bb[1] / tile_size, bb[2] / tile_size, bb[3] / tile_size,
            static_cast<std::uint32_t>(cells.size()), 0};
      for (int ty = b.ty0; ty <= b.ty1; ++ty) {
        const double v0 = ty * tile_size, v1 = std::min((ty + 1) * tile_size, view.height) - 1;
        auto may_touch = [&](int tx) {
          return EllipseMayTouch(rec, tx * tile_size, v0, std::min((tx + 1) * tile_size, view.width) - 1, v1);
        };
        // The tiles of a row that the ellipse may touch are contiguous (the
        // maximum of a concave q over a sliding window is unimodal), so
        // only the ends are tested; a tile kept between them that rounding
        // would have dropped costs time, not correctness.
        int lo = b.tx0, hi = b.tx1;
        if (batch.culling) {
          while (lo <= hi && !may_touch(lo)) ++lo;
          while (hi > lo && !may_touch(hi)) --hi;
        }
        for (int tx = lo; tx <= hi; ++tx) cells.push_back(static_cast<std::uint32_t>(ty * tiles_x + tx));
      }
      b.end = static_cast<std::uint32_t>(cells.size());
      if (b.end == b.begin) continue;  // the box's corners only
      boxes.push_back(b);
    }
    if (is_reference) ref_lists[vi] = MakeTileLists(boxes, cells, tiles_x);
    if (out.reference_cached && cand == 0) return;  // its sums are known: no tiles
    if (out.incremental && cand > 0) {
      EmitChangedTiles(cv, vi);
      return;
    }
    // The tile rectangle worth visiting: every tile (all_tiles), else the
    // boxes' union: per-tile work stays proportional to the body, not to
    // the image.
    int rx0 = tiles_x, ry0 = tiles_y, rx1 = -1, ry1 = -1;
    if (all_tiles) {
      rx0 = 0, ry0 = 0, rx1 = tiles_x - 1, ry1 = tiles_y - 1;
    } else {
      auto extend = [&](const std::vector<Box>& bs) {
        for (const Box& b : bs)
          rx0 = std::min(rx0, b.tx0), ry0 = std::min(ry0, b.ty0), rx1 = std::max(rx1, b.tx1), ry1 = std::max(ry1, b.ty1);
      };
      extend(boxes);
    }
    if (rx1 < rx0) return;  // nothing drawn
    const int rw = rx1 - rx0 + 1, rh = ry1 - ry0 + 1;
    auto local = [&](std::uint32_t cell) {
      const int tx = static_cast<int>(cell % static_cast<std::uint32_t>(tiles_x));
      const int ty = static_cast<int>(cell / static_cast<std::uint32_t>(tiles_x));
      return static_cast<std::size_t>((ty - ry0) * rw + (tx - rx0));
    };
    // Count per tile, then emit tiles in row-major order with ascending lists.
    std::vector<std::uint32_t> count(static_cast<std::size_t>(rw * rh), 0);
    for (std::uint32_t cell : cells) ++count[local(cell)];
    std::vector<std::int64_t> tile_of(count.size(), -1);
    std::uint32_t offset = 0;
    for (int ty = ry0; ty <= ry1; ++ty)
      for (int tx = rx0; tx <= rx1; ++tx) {
        const std::size_t t = static_cast<std::size_t>((ty - ry0) * rw + (tx - rx0));
        if (count[t] == 0 && !all_tiles) continue;
        tile_of[t] = static_cast<std::int64_t>(tiles[cv].size());
        const std::uint32_t w = static_cast<std::uint32_t>(std::min(tile_size, view.width - tx * tile_size));
        const std::uint32_t h = static_cast<std::uint32_t>(std::min(tile_size, view.height - ty * tile_size));
        performed[cv] += static_cast<std::uint64_t>(w) * h * count[t];
        tiles[cv].push_back({static_cast<std::uint32_t>(cv),
                             static_cast<std::uint32_t>(tx * tile_size) |
                                 (static_cast<std::uint32_t>(ty * tile_size) << 16),
                             offset, 0});
        offset += count[t];
      }
    lists[cv].resize(offset);
    for (const Box& b : boxes)  // in ellipsoid order: lists ascend
      for (std::uint32_t i = b.begin; i < b.end; ++i) {
        TileRecord& tr = tiles[cv][static_cast<std::size_t>(tile_of[local(cells[i])])];  // counted, so emitted
        lists[cv][tr.list_offset + tr.list_count++] = static_cast<std::uint32_t>(cv * E + b.e);
      }
  };
  if (out.incremental) {  // the reference first: the others compare with its boxes
    ParallelFor(V, process);
    ParallelFor(N * V - V, [&](std::size_t i) { process(V + i); });
  } else {
    ParallelFor(N * V, process);
  }

  out.view_tile_begin.resize(N * V + 1);
  std::size_t total_tiles = 0, total_list = 0;
  for (std::size_t cv = 0; cv < N * V; ++cv) {
    out.view_tile_begin[cv] = static_cast<std::uint32_t>(total_tiles);
    total_tiles += tiles[cv].size();
    total_list += lists[cv].size();
    out.stats.tests_performed += performed[cv];
    out.stats.tests_brute_force += brute[cv];
  }
  out.view_tile_begin[N * V] = static_cast<std::uint32_t>(total_tiles);
  if (total_tiles > 0xFFFFFFFFu || total_list > 0xFFFFFFFFu)
    throw InvalidArgument("batch too large: " + std::to_string(total_tiles) + " tiles exceed 32-bit indexing");
  out.tiles.reserve(total_tiles);
  out.lists.reserve(total_list);
  for (std::size_t cv = 0; cv < N * V; ++cv) {
    const std::uint32_t base = static_cast<std::uint32_t>(out.lists.size());
    for (TileRecord t : tiles[cv]) {
      t.list_offset += base;
      out.tiles.push_back(t);
    }
    out.lists.insert(out.lists.end(), lists[cv].begin(), lists[cv].end());
  }
  out.stats.tiles = total_tiles;
  return out;
}

namespace {

using Sums = ReferenceSums::Sums;

std::size_t GridIndex(const PreparedBatch& prep, std::size_t view, const TileRecord& tile) {
  const auto size = static_cast<std::uint32_t>(prep.tile_size);
  return static_cast<std::size_t>((tile.origin >> 16) / size * static_cast<std::uint32_t>(prep.tiles_x[view]) +
                                  (tile.origin & 0xFFFFu) / size);
}

// Adds candidate-view cv's tile partials to s, minus the reference's on the same tiles when given.
void SumTiles(const PreparedBatch& prep, std::span<const std::uint32_t> partials, std::size_t cv, Sums& s,
              const std::vector<Sums>* reference_grid) {
  const std::size_t view = cv % static_cast<std::size_t>(prep.num_views);
  for (std::uint32_t t = prep.view_tile_begin[cv]; t < prep.view_tile_begin[cv + 1]; ++t) {
    const std::size_t grid = GridIndex(prep, view, prep.tiles[t]);
    for (std::size_t j = 0; j < 5; ++j) {
      s[j] += partials[t * 5 + j];
      if (reference_grid) s[j] -= (*reference_grid)[grid][j];
    }
  }
}

ViewScore ToViewScore(const Sums& s) {
  for (std::int64_t x : s)
    if (x < 0) throw NumericalError("incremental score went negative: the reference sums are inconsistent");
  return {static_cast<std::uint64_t>(s[0]), static_cast<std::uint64_t>(s[1]), static_cast<std::uint64_t>(s[2]),
          static_cast<std::uint64_t>(s[3]), static_cast<std::uint64_t>(s[4])};
}

}  // namespace

ReferenceSums ReferenceFromPartials(const PreparedBatch& prep, std::span<const std::uint32_t> partials) {
  const std::size_t V = static_cast<std::size_t>(prep.num_views);
  ReferenceSums ref;
  ref.grid.resize(V);
  ref.totals.assign(V, Sums{});
  for (std::size_t v = 0; v < V; ++v) {
    ref.grid[v].assign(static_cast<std::size_t>(prep.tiles_x[v] * prep.tiles_y[v]), Sums{});
    for (std::uint32_t t = prep.view_tile_begin[v]; t < prep.view_tile_begin[v + 1]; ++t) {
      Sums& g = ref.grid[v][GridIndex(prep, v, prep.tiles[t])];
      for (std::size_t j = 0; j < 5; ++j) g[j] = partials[t * 5 + j];
    }
    SumTiles(prep, partials, v, ref.totals[v], nullptr);
  }
  return ref;
}

std::vector<TileSums> CandidateTileSums(const PreparedBatch& prep, std::span<const std::uint32_t> partials,
                                        int candidate) {
  std::vector<TileSums> out;
  const std::size_t V = static_cast<std::size_t>(prep.num_views);
  for (std::size_t v = 0; v < V; ++v) {
    const std::size_t cv = static_cast<std::size_t>(candidate) * V + v;
    for (std::uint32_t t = prep.view_tile_begin[cv]; t < prep.view_tile_begin[cv + 1]; ++t) {
      TileSums ts;
      ts.view = static_cast<std::uint32_t>(v);
      ts.grid = static_cast<std::uint32_t>(GridIndex(prep, v, prep.tiles[t]));
      for (std::size_t j = 0; j < 5; ++j) ts.sums[j] = partials[t * 5 + j];
      out.push_back(ts);
    }
  }
  return out;
}

ReferenceSums WithTiles(const ReferenceSums& reference, std::span<const TileSums> tiles) {
  ReferenceSums out = reference;
  for (const TileSums& ts : tiles) {
    Sums& g = out.grid.at(ts.view).at(ts.grid);
    for (std::size_t j = 0; j < 5; ++j) {
      out.totals[ts.view][j] += ts.sums[j] - g[j];
      g[j] = ts.sums[j];
    }
  }
  return out;
}

std::vector<ViewScore> ReducePartials(const PreparedBatch& prep, std::span<const std::uint32_t> partials,
                                      const ReferenceSums* reference) {
  const std::size_t NV = prep.view_tile_begin.size() - 1;
  const std::size_t V = static_cast<std::size_t>(prep.num_views);
  std::vector<ViewScore> out(NV);
  if (!prep.incremental) {
    for (std::size_t cv = 0; cv < NV; ++cv) {
      Sums s{};
      SumTiles(prep, partials, cv, s, nullptr);
      out[cv] = ToViewScore(s);
    }
    return out;
  }
  ReferenceSums computed;
  if (!reference) {
    if (prep.reference_cached) throw InvalidArgument("incremental batch: the cached reference sums are missing");
    computed = ReferenceFromPartials(prep, partials);
    reference = &computed;
  }
  for (std::size_t cv = 0; cv < NV; ++cv) {
    Sums s = reference->totals[cv % V];
    if (cv >= V) SumTiles(prep, partials, cv, s, &reference->grid[cv % V]);
    out[cv] = ToViewScore(s);
  }
  return out;
}

}  // namespace ellitrack::engine
