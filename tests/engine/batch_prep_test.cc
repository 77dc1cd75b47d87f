// Projection of ellipsoids into image-space quadratics, checked against a
// double-precision ray-ellipsoid intersection; tiling and culling counters.
#include "engine/batch_prep.h"

#include <cmath>
#include <set>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "engine/pixel_kernel.h"
#include "engine/synthetic_scene.h"

namespace ellitrack::engine {
namespace {

// Exact near-intersection depth (camera z, metres) of pixel (u, v), or -1.
double ExactDepth(const Ellipsoid& e, const View& view, double u, double v, double* disc_out) {
  const glm::dmat3 Rt = glm::transpose(view.cam_from_world.rotation);
  const glm::dvec3 centre = -(Rt * view.cam_from_world.translation);
  const glm::dvec3 dir = Rt * glm::dvec3((u - view.cx) / view.fx, (v - view.cy) / view.fy, 1.0);
  const glm::dvec3 o = e.linear * centre + e.offset, d = e.linear * dir;
  const double A = glm::dot(d, d), B = glm::dot(o, d), C = glm::dot(o, o) - 1.0;
  const double disc = B * B - A * C;
  *disc_out = disc / (B * B);  // relative
  if (disc < 0) return -1.0;
  return (-B - std::sqrt(disc)) / A;
}

TEST_CASE("Projected quadratic agrees with exact ray casting", "[engine][prep]") {
  std::mt19937 rng(5);
  const auto views = synthetic::RingOfViews(4, {0, 0, 1}, 3.0, 1.0, 200, 150, 50.0);
  const auto ells = synthetic::RandomEllipsoids(rng, 20, {0, 0, 1}, 0.4, 0.03, 0.3);
  int compared = 0, inside = 0;
  for (const View& view : views)
    for (const Ellipsoid& e : ells) {
      ProjectedRecord r{};
      int bb[4];
      REQUIRE(ProjectEllipsoid(e, view, r, bb));
      for (int v = 0; v < view.height; ++v)
        for (int u = 0; u < view.width; ++u) {
          double rel;
          const double depth = ExactDepth(e, view, u, v, &rel);
          const float q = kernel::CoverAt(r, float(u) - r.uc, float(v) - r.vc);
          if (std::abs(rel) < 1e-4) continue;  // on the silhouette: either answer is right
          ++compared;
          REQUIRE((q >= 0.0f) == (depth > 0));
          if (depth > 0) {
            ++inside;
            REQUIRE(u >= bb[0]);
            REQUIRE(u <= bb[2]);
            REQUIRE(v >= bb[1]);
            REQUIRE(v <= bb[3]);
            const float s = kernel::DepthAt(r, float(u) - r.uc, float(v) - r.vc, q);
            REQUIRE(std::abs(double(s) - depth) < 1e-4 * depth + 1e-5);
          }
        }
    }
  REQUIRE(inside > 1000);
  REQUIRE(compared > 100000);
}

TEST_CASE("Ellipsoids around or behind the camera are not drawn", "[engine][prep]") {
  const View view = synthetic::LookAtView({0, 0, 0}, {1, 0, 0}, 100, 80, 60.0);
  ProjectedRecord r{};
  int bb[4];
  const glm::dmat3 I(1.0);
  CHECK_FALSE(ProjectEllipsoid(MakeEllipsoid({0.1, 0, 0}, I, {0.5, 0.5, 0.5}, {1, 1, 1}, 0), view, r, bb));
  CHECK_FALSE(ProjectEllipsoid(MakeEllipsoid({-2, 0, 0}, I, {0.5, 0.5, 0.5}, {1, 1, 1}, 0), view, r, bb));
  CHECK_FALSE(ProjectEllipsoid(MakeEllipsoid({0.2, 0, 0}, I, {0.3, 0.1, 0.1}, {1, 1, 1}, 0), view, r, bb));
  CHECK(ProjectEllipsoid(MakeEllipsoid({2, 0, 0}, I, {0.3, 0.1, 0.1}, {1, 1, 1}, 0), view, r, bb));
}

TEST_CASE("Tiles list only overlapping ellipsoids, in ascending order", "[engine][prep]") {
  std::mt19937 rng(9);
  const auto views = synthetic::RingOfViews(2, {0, 0, 1}, 4.0, 0.5, 160, 120, 40.0);
  const auto ells = synthetic::RandomEllipsoids(rng, 10, {0, 0, 1}, 0.3, 0.05, 0.15);
  std::vector<Ellipsoid> two = ells;
  two.insert(two.end(), ells.begin(), ells.end());
  const PreparedBatch culled = PrepareBatch(Batch{2, two}, views);
  Batch brute{2, two};
  brute.culling = false;
  const PreparedBatch all = PrepareBatch(brute, views);
  REQUIRE(culled.view_tile_begin.size() == 5);
  REQUIRE(culled.stats.tests_brute_force == all.stats.tests_brute_force);
  REQUIRE(all.stats.tests_performed == all.stats.tests_brute_force);
  REQUIRE(culled.stats.tests_performed * 3 < all.stats.tests_performed);
  for (const TileRecord& t : culled.tiles) {
    REQUIRE(t.list_count > 0);
    for (std::uint32_t i = 1; i < t.list_count; ++i)
      REQUIRE(culled.lists[t.list_offset + i - 1] < culled.lists[t.list_offset + i]);
  }
  // Segment filter: only segment 3 drawn.
  const PreparedBatch one = PrepareBatch(Batch{2, two, 1u << 3}, views);
  for (std::uint32_t idx : one.lists) REQUIRE(two[idx % 10].segment == 3);
}

TEST_CASE("Tile lists hold every ellipsoid covering a pixel of the tile, and only ellipses near it", "[engine][prep]") {
  // Thin, tilted ellipsoids: their bounding boxes are mostly empty.
  std::mt19937 rng(17);
  const auto views = synthetic::RingOfViews(3, {0, 0, 1}, 3.0, 0.5, 160, 120, 50.0);
  const auto ells = synthetic::RandomEllipsoids(rng, 12, {0, 0, 1}, 0.4, 0.02, 0.3);
  for (int tile : {8, 16}) {
    INFO("tile " << tile);
    const PreparedBatch prep = PrepareBatch(Batch{1, ells}, views, false, false, tile);
    std::size_t listed = 0, box_tiles = 0, covering = 0;
    for (std::size_t vi = 0; vi < views.size(); ++vi) {
      const View& view = views[vi];
      // Which (tile, ellipsoid) pairs the lists hold.
      std::set<std::pair<std::size_t, std::uint32_t>> in_list;
      for (std::uint32_t t = prep.view_tile_begin[vi]; t < prep.view_tile_begin[vi + 1]; ++t) {
        const TileRecord& tr = prep.tiles[t];
        const std::size_t index = (tr.origin >> 16) / tile * prep.tiles_x[vi] + (tr.origin & 0xFFFFu) / tile;
        for (std::uint32_t i = 0; i < tr.list_count; ++i) in_list.insert({index, prep.lists[tr.list_offset + i]});
      }
      listed += in_list.size();
      for (std::size_t e = 0; e < ells.size(); ++e) {
        const ProjectedRecord& r = prep.projected[vi * ells.size() + e];
        int bb[4];
        ProjectedRecord probe{};
        if (!ProjectEllipsoid(ells[e], view, probe, bb)) continue;
        const int tx0 = std::max(bb[0], 0) / tile, tx1 = std::min(bb[2], view.width - 1) / tile;
        const int ty0 = std::max(bb[1], 0) / tile, ty1 = std::min(bb[3], view.height - 1) / tile;
        if (tx0 <= tx1 && ty0 <= ty1) box_tiles += static_cast<std::size_t>((tx1 - tx0 + 1) * (ty1 - ty0 + 1));
        for (int v = 0; v < view.height; ++v)
          for (int u = 0; u < view.width; ++u)
            if (kernel::CoverAt(r, float(u) - r.uc, float(v) - r.vc) >= 0.0f) {
              ++covering;
              const std::size_t index = static_cast<std::size_t>(v / tile * prep.tiles_x[vi] + u / tile);
              REQUIRE(in_list.count({index, static_cast<std::uint32_t>(vi * ells.size() + e)}) == 1);
            }
      }
    }
    CHECK(covering > 1000);
    CHECK(listed * 10 < box_tiles * 9);  // the ellipse test drops empty corners of the boxes
  }
}

TEST_CASE("View::AtLevel follows the pixel-centre convention", "[engine][prep]") {
  View v;
  v.fx = 800;
  v.fy = 810;
  v.cx = 383.5;
  v.cy = 287.5;
  v.width = 768;
  v.height = 577;
  const View l1 = v.AtLevel(1), l2 = v.AtLevel(2);
  CHECK(l1.fx == 400);
  CHECK(l1.cx == Approx(191.5));
  CHECK(l1.height == 289);
  CHECK(l2.cx == Approx(95.5));
  CHECK(l2.width == 192);
}

TEST_CASE("Malformed batches are rejected", "[engine][prep]") {
  const auto views = synthetic::RingOfViews(1, {0, 0, 1}, 4.0, 0.5, 64, 48, 40.0);
  std::vector<Ellipsoid> one{MakeEllipsoid({0, 0, 1}, glm::dmat3(1.0), {0.1, 0.1, 0.1}, {1, 0, 0}, 0)};
  CHECK_THROWS_AS(PrepareBatch(Batch{0, one}, views), InvalidArgument);
  CHECK_THROWS_WITH(PrepareBatch(Batch{1, one}, views, false, false, 12), Catch::Contains("tile size"));
  CHECK_THROWS_AS(PrepareBatch(Batch{1, one}, std::span<const View>{}), InvalidArgument);
  one[0].linear[1][1] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(PrepareBatch(Batch{1, one}, views), Catch::Contains("non-finite"));
}

}  // namespace
}  // namespace ellitrack::engine
