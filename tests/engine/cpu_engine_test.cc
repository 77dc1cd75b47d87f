// The CPU twin's score semantics: the background term identity, and that the
// truth scores near zero against its own render.
#include "engine/cpu_engine.h"

#include <catch2/catch.hpp>

#include "engine/pixel_kernel.h"
#include "test_scene.h"

namespace ellitrack::engine {
namespace {

using testing::MakeCandidates;
using testing::MakeTestScene;

std::vector<Ellipsoid> Shrunk(const std::vector<Ellipsoid>& in, double factor) {
  std::vector<Ellipsoid> out;
  for (const Ellipsoid& e : in) {
    const glm::dvec3 centre = -(glm::inverse(e.linear) * e.offset);
    Ellipsoid s = e;
    s.linear = e.linear / factor;
    s.offset = -(s.linear * centre);
    out.push_back(s);
  }
  return out;
}

TEST_CASE("Background term: score equals whole-image difference of model-over-background", "[engine][cpu]") {
  const auto scene = MakeTestScene(21);
  CpuEngine cpu;
  cpu.SetScene(scene.views, scene.lighting);
  auto images = std::make_shared<FrameImages>(scene.views, scene.targets, scene.backgrounds);
  cpu.SetImages(images);
  const auto candidates = MakeCandidates(22, scene.truth, 5, 0.08, 20.0);
  const Batch batch{5, candidates, ~std::uint64_t{0}, 0, true};
  const auto scores = cpu.Score(batch);

  // Independent whole-image evaluation: every pixel, every ellipsoid (no culling).
  Batch brute = batch;
  brute.culling = false;
  const PreparedBatch prep = PrepareBatch(brute, scene.views, /*all_tiles=*/true);
  const auto records = MakeViewRecords(scene.views);
  const auto lights = MakeLightRecords(scene.lighting);
  const auto* target = images->packed_targets(0).data();
  const auto* bg = images->packed_backgrounds(0).data();
  std::vector<std::int64_t> composite_minus_bg(5 * 3, 0), norm_composite_minus_bg(5 * 3, 0);
  for (const TileRecord& tile : prep.tiles) {
    const ViewRecord& vw = records[tile.candidate_view % 3];
    const std::uint32_t x0 = tile.origin & 0xFFFFu, y0 = tile.origin >> 16;
    for (std::uint32_t v = y0; v < std::min<std::uint32_t>(y0 + prep.tile_size, vw.height); ++v)
      for (std::uint32_t u = x0; u < std::min<std::uint32_t>(x0 + prep.tile_size, vw.width); ++u) {
        float s;
        std::uint32_t e;
        kernel::NearestHit(prep, tile, u, v, s, e);
        const std::size_t px = vw.pixel_offset + v * vw.width + u;
        const glm::vec3 t = kernel::UnpackRgb8(target[px]), b = kernel::UnpackRgb8(bg[px]);
        const glm::vec3 composite =
            e == kernel::kNoEllipsoid
                ? b
                : kernel::Shade(prep.projected[e].shade, vw, lights,
                                static_cast<float>(scene.lighting.ambient), float(u), float(v), s);
        const glm::vec2 dc = kernel::ColourDifference(composite, t), db = kernel::ColourDifference(b, t);
        composite_minus_bg[tile.candidate_view] += std::int64_t(kernel::ToUnits(dc.x)) - kernel::ToUnits(db.x);
        norm_composite_minus_bg[tile.candidate_view] += std::int64_t(kernel::ToUnits(dc.y)) - kernel::ToUnits(db.y);
      }
  }
  for (std::size_t cv = 0; cv < scores.size(); ++cv) {
    INFO("candidate-view " << cv);
    REQUIRE(std::int64_t(scores[cv].rgb_units) - std::int64_t(scores[cv].bg_rgb_units) == composite_minus_bg[cv]);
    REQUIRE(std::int64_t(scores[cv].norm_units) - std::int64_t(scores[cv].bg_norm_units) ==
            norm_composite_minus_bg[cv]);
  }
}

TEST_CASE("Background term stops a candidate winning by covering less", "[engine][cpu]") {
  const auto scene = MakeTestScene(23);
  CpuEngine cpu;
  cpu.SetScene(scene.views, scene.lighting);
  cpu.SetImages(std::make_shared<FrameImages>(scene.views, scene.targets, scene.backgrounds));
  std::vector<Ellipsoid> two = scene.truth;
  const auto tiny = Shrunk(scene.truth, 0.05);
  two.insert(two.end(), tiny.begin(), tiny.end());
  const auto s = cpu.Score(Batch{2, two});
  auto total = [&](int c, const ScoreWeights& w) {
    double t = 0;
    for (int v = 0; v < 3; ++v) t += Total(s[static_cast<std::size_t>(c * 3 + v)], w);
    return t;
  };
  const ScoreWeights mask_only{1, 1, false}, with_bg{1, 1, true};
  CHECK(total(1, mask_only) < total(0, mask_only));  // the flaw of a mask-only score
  CHECK(total(0, with_bg) < total(1, with_bg));       // fixed by the background term
}

TEST_CASE("The truth scores close to zero against its own noisy render", "[engine][cpu]") {
  const auto scene = MakeTestScene(25);
  CpuEngine cpu;
  cpu.SetScene(scene.views, scene.lighting);
  cpu.SetImages(std::make_shared<FrameImages>(scene.views, scene.targets));
  const auto s = cpu.Score(Batch{1, scene.truth});
  for (const ViewScore& v : s) {
    REQUIRE(v.mask_pixels > 100);
    // Gaussian noise sigma 3/255 per channel: mean |noise| ~ 2.4/255, 3 channels.
    CHECK(v.rgb() / double(v.mask_pixels) < 3 * 3.5 / 255.0);
  }
}

}  // namespace
}  // namespace ellitrack::engine
