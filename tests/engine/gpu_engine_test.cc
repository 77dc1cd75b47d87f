// GPU engine against its CPU twin on random ellipsoid scenes, plus the
// engine's guarantees: culling does not change scores, scores are
// bit-identical run to run, and bad input fails with a clear error.
#include "engine/gpu_engine.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "test_scene.h"

namespace ellitrack::engine {
namespace {

using testing::MakeCandidates;
using testing::MakeTestScene;
using testing::RequireNoValidationMessages;
using testing::TestContext;

std::shared_ptr<FrameImages> Images(const testing::TestScene& s, bool background) {
  return std::make_shared<FrameImages>(s.views, s.targets,
                                       background ? std::span<const cv::Mat>(s.backgrounds) : std::span<const cv::Mat>{});
}

// Gives the GPU engine and its twin the same scene and images.
void SetUpBoth(Engine& gpu, Engine& cpu, const testing::TestScene& s, const Lighting& lighting, bool background) {
  for (Engine* e : {&gpu, &cpu}) {
    e->SetScene(s.views, lighting);
    e->SetImages(Images(s, background));
  }
}

void RequireClose(const std::vector<ViewScore>& gpu, const std::vector<ViewScore>& cpu) {
  REQUIRE(gpu.size() == cpu.size());
  for (std::size_t i = 0; i < gpu.size(); ++i) {
    INFO("candidate-view " << i);
    // Masks are decided by identical float operations: pixel counts are exact.
    REQUIRE(gpu[i].mask_pixels == cpu[i].mask_pixels);
    for (auto [g, c] : {std::pair{gpu[i].rgb(), cpu[i].rgb()}, std::pair{gpu[i].norm(), cpu[i].norm()},
                        std::pair{gpu[i].bg_rgb(), cpu[i].bg_rgb()}, std::pair{gpu[i].bg_norm(), cpu[i].bg_norm()}})
      REQUIRE(std::abs(g - c) <= 1e-4 * std::max(1.0, std::abs(c)));
  }
}

TEST_CASE("GPU scores match the CPU twin on random scenes at every level", "[engine][gpu]") {
  // Both tile sizes (the twin uses 8): tiling changes the work, not the masks.
  const int tile = GENERATE(8, 16);
  GpuEngine gpu(TestContext(), GpuEngineOptions{.tile_size = tile});
  REQUIRE(gpu.tile_size() == tile);
  CpuEngine cpu;
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const auto scene = MakeTestScene(seed);
    SetUpBoth(gpu, cpu, scene, scene.lighting, /*background=*/true);
    const auto candidates = MakeCandidates(seed + 100, scene.truth, 23);
    for (int level = 0; level < 3; ++level) {
      INFO("seed " << seed << " level " << level);
      Batch batch{23, candidates, ~std::uint64_t{0}, level, true};
      const auto g = gpu.Score(batch);
      const auto c = cpu.Score(batch);
      RequireClose(g, c);
      std::uint64_t mask = 0;
      for (const auto& s : c) mask += s.mask_pixels;
      REQUIRE(mask > 0);  // the scene is visible: the comparison is not vacuous
    }
  }
  RequireNoValidationMessages();
}

TEST_CASE("GPU renders match the CPU twin per pixel", "[engine][gpu]") {
  const int tile = GENERATE(8, 16);
  GpuEngine gpu(TestContext(), GpuEngineOptions{.tile_size = tile});
  CpuEngine cpu;
  const auto scene = MakeTestScene(7);
  SetUpBoth(gpu, cpu, scene, scene.lighting, /*background=*/true);
  for (int level = 0; level < 2; ++level) {
    const auto g = gpu.RenderViews(scene.truth, ~std::uint64_t{0}, level);
    const auto c = cpu.RenderViews(scene.truth, ~std::uint64_t{0}, level);
    REQUIRE(g.size() == c.size());
    for (std::size_t v = 0; v < g.size(); ++v) {
      REQUIRE(g[v].segment == c[v].segment);  // coverage and nearest hit identical
      REQUIRE(g[v].target_through_mask_rgb == c[v].target_through_mask_rgb);
      int worst = 0, covered = 0;
      for (std::size_t i = 0; i < g[v].model_rgb.size(); ++i)
        worst = std::max(worst, std::abs(int(g[v].model_rgb[i]) - int(c[v].model_rgb[i])));
      for (auto s : c[v].segment) covered += s != 255;
      REQUIRE(worst <= 1);  // shading differs at most by rounding
      REQUIRE(covered > 100);
    }
  }
  // Only the active segments are drawn.
  const auto part = gpu.RenderViews(scene.truth, 0b101, 0);
  for (const auto& r : part)
    for (auto s : r.segment) REQUIRE((s == 255 || s == 0 || s == 2));
  RequireNoValidationMessages();
}

// Real rigs mix cameras: a portrait view beside landscape ones, sizes that
// are not multiples of the tile or of the pyramid's 4. Every view keeps its
// own grid and pixel offset in one batch; the twin must agree per view.
TEST_CASE("GPU matches the CPU twin with views of different sizes", "[engine][gpu]") {
  const int tile = GENERATE(8, 16);
  GpuEngine gpu(TestContext(), GpuEngineOptions{.tile_size = tile});
  CpuEngine cpu;
  const auto scene = MakeTestScene(21, {{163, 121}, {97, 141}, {150, 150}, {130, 66}});
  SetUpBoth(gpu, cpu, scene, scene.lighting, /*background=*/true);
  const auto candidates = MakeCandidates(22, scene.truth, 9);
  for (int level = 0; level < 3; ++level)
    for (bool incremental : {false, true}) {
      INFO("tile " << tile << " level " << level << " incremental " << incremental);
      Batch batch{9, candidates, ~std::uint64_t{0}, level, true};
      batch.incremental = incremental;
      const auto c = cpu.Score(batch);
      RequireClose(gpu.Score(batch), c);
      for (std::size_t v = 0; v < scene.views.size(); ++v) REQUIRE(c[v].mask_pixels > 0);  // the truth is seen in every view
    }
  for (int level = 0; level < 3; ++level) {
    const auto g = gpu.RenderViews(scene.truth, ~std::uint64_t{0}, level);
    const auto c = cpu.RenderViews(scene.truth, ~std::uint64_t{0}, level);
    REQUIRE(g.size() == scene.views.size());
    for (std::size_t v = 0; v < g.size(); ++v) {
      INFO("level " << level << " view " << v);
      const View at = scene.views[v].AtLevel(level);
      REQUIRE(g[v].width == at.width);
      REQUIRE(g[v].height == at.height);
      REQUIRE(g[v].segment == c[v].segment);
      REQUIRE(g[v].target_through_mask_rgb == c[v].target_through_mask_rgb);
    }
  }
  RequireNoValidationMessages();
}

TEST_CASE("Culling changes the work, not the scores", "[engine][gpu]") {
  GpuEngine gpu(TestContext());
  const auto scene = MakeTestScene(11);
  gpu.SetScene(scene.views, scene.lighting);
  gpu.SetImages(Images(scene, true));
  const auto candidates = MakeCandidates(12, scene.truth, 9);
  Batch culled{9, candidates, ~std::uint64_t{0}, 0, true};
  Batch brute = culled;
  brute.culling = false;
  BatchStats sc, sb;
  const auto a = gpu.Score(culled, &sc);
  const auto b = gpu.Score(brute, &sb);
  REQUIRE(a == b);
  REQUIRE(sc.tests_performed < sb.tests_performed);
  REQUIRE(sb.tests_performed == sb.tests_brute_force);
  RequireNoValidationMessages();
}

TEST_CASE("Scores are bit-identical run to run", "[engine][gpu]") {
  GpuEngine gpu(TestContext());
  const auto scene = MakeTestScene(13);
  gpu.SetScene(scene.views, scene.lighting);
  gpu.SetImages(Images(scene, false));
  const auto candidates = MakeCandidates(14, scene.truth, 64);
  Batch batch{64, candidates, ~std::uint64_t{0}, 0, true};
  const auto first = gpu.Score(batch);
  for (int run = 0; run < 3; ++run) REQUIRE(gpu.Score(batch) == first);
  RequireNoValidationMessages();
}

TEST_CASE("The true pose scores best", "[engine][gpu]") {
  GpuEngine gpu(TestContext());
  const auto scene = MakeTestScene(15);
  gpu.SetScene(scene.views, scene.lighting);
  gpu.SetImages(Images(scene, true));
  const auto candidates = MakeCandidates(16, scene.truth, 16, 0.03, 5.0);
  const auto scores = gpu.Score(Batch{16, candidates, ~std::uint64_t{0}, 0, true});
  const ScoreWeights w{1.0, 1.0, true};
  auto total = [&](int c) {
    double t = 0;
    for (int v = 0; v < 3; ++v) t += Total(scores[static_cast<std::size_t>(c * 3 + v)], w);
    return t;
  };
  for (int c = 1; c < 16; ++c) REQUIRE(total(0) < total(c));
  RequireNoValidationMessages();
}

TEST_CASE("Bad input gives clear errors", "[engine][gpu]") {
  GpuEngine gpu(TestContext());
  const auto scene = MakeTestScene(17);
  gpu.SetScene(scene.views, scene.lighting);
  const auto candidates = MakeCandidates(18, scene.truth, 4);
  SECTION("score before images") {
    REQUIRE_THROWS_WITH(gpu.Score(Batch{4, candidates}), Catch::Contains("no images set"));
  }
  gpu.SetImages(Images(scene, false));
  SECTION("empty batch") {
    REQUIRE_THROWS_AS(gpu.Score(Batch{0, {}}), InvalidArgument);
    REQUIRE_THROWS_WITH(gpu.Score(Batch{0, {}}), Catch::Contains("empty batch"));
  }
  SECTION("ellipsoids not divisible by candidates") {
    REQUIRE_THROWS_WITH(gpu.Score(Batch{5, candidates}), Catch::Contains("do not divide"));
  }
  SECTION("NaN in a candidate") {
    auto bad = candidates;
    bad[13].offset.y = std::nan("");
    REQUIRE_THROWS_WITH(gpu.Score(Batch{4, bad}), Catch::Contains("non-finite"));
  }
  SECTION("image size does not match its camera") {
    auto small = scene.targets;
    small[1] = cv::Mat(60, 80, CV_8UC3, cv::Scalar(0, 0, 0));
    REQUIRE_THROWS_WITH(FrameImages(scene.views, small), Catch::Contains("view 1") && Catch::Contains("80x60"));
  }
  SECTION("missing pyramid level") {
    gpu.SetImages(std::make_shared<FrameImages>(scene.views, scene.targets, std::span<const cv::Mat>{}, 1));
    REQUIRE_THROWS_WITH(gpu.Score(Batch{4, candidates, ~std::uint64_t{0}, 2}), Catch::Contains("level 2"));
  }
  SECTION("batch too large for device memory") {
    GpuEngine tight(TestContext(), GpuEngineOptions{64 * 1024});
    tight.SetScene(scene.views, scene.lighting);
    tight.SetImages(Images(scene, false));
    const auto many = MakeCandidates(19, scene.truth, 200);
    REQUIRE_THROWS_WITH(tight.Score(Batch{200, many}), Catch::Contains("batch too large"));
    REQUIRE_NOTHROW(tight.Score(Batch{1, scene.truth}));
  }
  SECTION("batch with more texels than a texel buffer holds") {
    GpuEngine tight(TestContext(), GpuEngineOptions{.max_texel_elements = 4096});
    tight.SetScene(scene.views, scene.lighting);
    tight.SetImages(Images(scene, false));
    const auto many = MakeCandidates(19, scene.truth, 200);  // 200 x 3 views x (records: 8 texels each)
    REQUIRE_THROWS_WITH(tight.Score(Batch{200, many}), Catch::Contains("texels") && Catch::Contains("4096"));
    REQUIRE_NOTHROW(tight.Score(Batch{1, scene.truth}));
  }
  RequireNoValidationMessages();
}

}  // namespace
}  // namespace ellitrack::engine

namespace ellitrack::engine {
namespace {

TEST_CASE("One call scores 1024 candidates x 8 views", "[engine][gpu]") {
  GpuEngine gpu(TestContext());
  CpuEngine cpu;
  const auto scene = testing::MakeTestScene(41, /*num_views=*/8, /*width=*/40, /*height=*/30, /*num_ellipsoids=*/6);
  SetUpBoth(gpu, cpu, scene, scene.lighting, /*background=*/true);
  const auto candidates = testing::MakeCandidates(42, scene.truth, 1024);
  const Batch batch{1024, candidates};
  const auto g = gpu.Score(batch);
  REQUIRE(g.size() == 1024u * 8u);
  RequireClose(g, cpu.Score(batch));
  RequireNoValidationMessages();
}

}  // namespace
}  // namespace ellitrack::engine

namespace ellitrack::engine {
namespace {

TEST_CASE("Pipelines follow the scene's light count", "[engine][gpu]") {
  GpuEngine gpu(TestContext());
  CpuEngine cpu;
  const auto scene = testing::MakeTestScene(51);
  Lighting none;
  none.ambient = 0.8;
  Lighting three = scene.lighting;
  Light point;
  point.position_world = {0.0, 3.0, 3.0};
  point.intensity = 0.4;  // cone_half_angle_deg 180: a point light
  three.lights.push_back(point);
  const auto candidates = testing::MakeCandidates(52, scene.truth, 5);
  for (const Lighting* lighting : std::vector<const Lighting*>{&none, &three, &scene.lighting}) {
    INFO(lighting->lights.size() << " lights");
    SetUpBoth(gpu, cpu, scene, *lighting, /*background=*/false);
    RequireClose(gpu.Score(Batch{5, candidates}), cpu.Score(Batch{5, candidates}));
    const auto g = gpu.RenderViews(scene.truth, ~std::uint64_t{0}, 1);
    const auto c = cpu.RenderViews(scene.truth, ~std::uint64_t{0}, 1);
    for (std::size_t v = 0; v < g.size(); ++v) {
      int worst = 0;
      for (std::size_t i = 0; i < g[v].model_rgb.size(); ++i)
        worst = std::max(worst, std::abs(int(g[v].model_rgb[i]) - int(c[v].model_rgb[i])));
      REQUIRE(worst <= 1);
    }
  }
  RequireNoValidationMessages();
}

}  // namespace
}  // namespace ellitrack::engine

namespace ellitrack::engine {
namespace {

TEST_CASE("Incremental scoring is bit-identical to full scoring", "[engine][gpu]") {
  GpuEngine gpu(TestContext());
  CpuEngine cpu;
  const auto scene = testing::MakeTestScene(61);
  SetUpBoth(gpu, cpu, scene, scene.lighting, /*background=*/true);
  // Candidate 0 = reference; then: unchanged, one segment moved, two segments
  // moved, everything moved, two segments moved far.
  std::mt19937 rng(62);
  std::vector<Ellipsoid> batch = scene.truth, moved;
  auto add = [&](const std::vector<Ellipsoid>& c) { batch.insert(batch.end(), c.begin(), c.end()); };
  add(scene.truth);
  for (std::uint32_t mask : {1u << 3, (1u << 1) | (1u << 6), ~0u}) {
    const auto p = synthetic::Perturb(rng, scene.truth, 0.04, 8.0);
    moved = scene.truth;
    for (std::size_t e = 0; e < moved.size(); ++e)
      if ((mask >> moved[e].segment) & 1u) moved[e] = p[e];
    add(moved);
  }
  // Segments 0 and 5 jump 0.3 m sideways: the tiles they leave must be rescored too.
  moved = scene.truth;
  for (Ellipsoid& e : moved)
    if (e.segment == 0 || e.segment == 5) e.offset -= e.linear * glm::dvec3(0.0, 0.3, 0.0);
  add(moved);
  const int n = 6;
  Batch full{n, batch};
  Batch incremental = full;
  incremental.incremental = true;
  for (Engine* e : std::vector<Engine*>{&gpu, &cpu}) {
    INFO(e->name());
    BatchStats sf, si;
    const auto a = e->Score(full, &sf);
    const auto b = e->Score(incremental, &si);
    REQUIRE(a == b);
    REQUIRE(si.tests_performed < sf.tests_performed);
    // The same reference again: its sums are reused (no tiles ray-cast for it).
    BatchStats sc;
    REQUIRE(e->Score(incremental, &sc) == a);
    REQUIRE(sc.tests_performed < si.tests_performed);
    // New images: the reference must be scored afresh.
    auto swapped = scene.targets;
    std::swap(swapped[0], swapped[1]);
    e->SetImages(std::make_shared<FrameImages>(scene.views, swapped, scene.backgrounds));
    Batch fresh = full;
    const auto expected = e->Score(fresh);
    REQUIRE(e->Score(incremental) == expected);
    REQUIRE(!(expected == a));
    e->SetImages(Images(scene, true));
    // Another level or segment set: not the cached reference.
    REQUIRE(e->Score(incremental) == a);
    Batch level1 = incremental, level1_full = full;
    level1.level = level1_full.level = 1;
    REQUIRE(e->Score(level1) == e->Score(level1_full));
    Batch some = incremental, some_full = full;
    some.active_segments = some_full.active_segments = 0b1011;
    REQUIRE(e->Score(some) == e->Score(some_full));
    // A search moving to a candidate: the next batch's reference is one of
    // the candidates just scored (the third, two segments moved). Its sums
    // come from the reference's plus its tiles, not from ray-casting it:
    // same scores as full scoring, fewer tests than with a fresh reference.
    REQUIRE(e->Score(incremental) == a);
    const std::size_t per = scene.truth.size();
    std::vector<Ellipsoid> next(batch.begin() + 3 * per, batch.begin() + 4 * per);  // the new reference
    next.insert(next.end(), batch.begin(), batch.end());  // and every earlier pose as candidates
    Batch promoted{n + 1, next};
    promoted.incremental = true;
    Batch promoted_full = promoted;
    promoted_full.incremental = false;
    BatchStats sp, sfresh;
    const auto got = e->Score(promoted, &sp);
    REQUIRE(got == e->Score(promoted_full));
    e->SetImages(Images(scene, true));  // forgets every cached sum
    REQUIRE(e->Score(promoted, &sfresh) == got);
    REQUIRE(sp.tests_performed < sfresh.tests_performed);
  }
  RequireNoValidationMessages();
}

}  // namespace
}  // namespace ellitrack::engine
