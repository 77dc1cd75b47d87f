#include "engine/benchmark.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "engine/cpu_engine.h"
#include "engine/gpu_engine.h"
#include "engine/synthetic_scene.h"

namespace ellitrack::engine {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

std::string CpuInfoField(const std::string& field) {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field, 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 1);
    }
  return {};
}

}  // namespace

PeakEstimate EstimateCpuPeak() {
  PeakEstimate p;
  p.cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string flags = CpuInfoField("flags");
  const bool avx512 = flags.find(" avx512f") != std::string::npos;
  const bool avx2 = flags.find(" avx2") != std::string::npos;
  const bool fma = flags.find(" fma") != std::string::npos;
  // llvmpipe/lavapipe vectorises invocations 8 wide with AVX2 (it reports
  // "256 bits"); it does not use AVX-512.
  p.simd_lanes = avx2 || avx512 ? 8 : 4;
  p.fma_units = fma ? 2 : 1;
  const std::string mhz = CpuInfoField("cpu MHz");
  p.clock_ghz = mhz.empty() ? 2.0 : std::atof(mhz.c_str()) / 1000.0;
  p.tests_per_second = p.cores * p.simd_lanes * p.clock_ghz * 1e9 * p.fma_units * 2.0 / kFlopsPerTest;
  std::ostringstream how;
  how << p.cores << " cores x " << p.simd_lanes << " float lanes x " << p.clock_ghz << " GHz x " << p.fma_units
      << " FMA units x 2 flops / " << kFlopsPerTest << " flops per test";
  p.how = how.str();
  return p;
}

BenchmarkReport RunBenchmark(VulkanContext& context, const BenchmarkOptions& o) {
  const glm::dvec3 centre(0.0, 0.0, 1.0);
  // Distance chosen so the 1.75 m cluster fills ~0.9 of the image height.
  const double hfov = 40.0;
  const double f = 0.5 * o.width / std::tan(glm::radians(hfov) / 2.0);
  const double distance = f * 1.8 / (0.9 * o.height);
  const auto views = synthetic::RingOfViews(o.views, centre, distance, 0.3, o.width, o.height, hfov);
  const Lighting lighting = synthetic::TwoSpotLights(centre);
  const auto body = synthetic::BodyLikeCluster(centre);

  // Targets: the body, slightly moved, rendered over a dim noisy background.
  std::mt19937 rng(1);
  std::vector<cv::Mat> bgs, targets;
  for (int v = 0; v < o.views; ++v)
    bgs.push_back(cv::Mat(o.height, o.width, CV_8UC3,
                          synthetic::NoiseImage(rng, o.width, o.height, 5, 40).data()).clone());
  CpuEngine cpu;
  cpu.SetScene(views, lighting);
  cpu.SetImages(std::make_shared<FrameImages>(views, bgs, bgs));
  const auto truth = synthetic::Perturb(rng, body, 0.01, 2.0);
  BenchmarkReport report;
  for (const Render& r : cpu.RenderViews(truth, ~std::uint64_t{0}, 0)) {
    targets.push_back(cv::Mat(r.height, r.width, CV_8UC3, const_cast<std::uint8_t*>(r.model_rgb.data())).clone());
    int covered = 0, x0 = r.width, y0 = r.height, x1 = -1, y1 = -1;
    for (int y = 0; y < r.height; ++y)
      for (int x = 0; x < r.width; ++x)
        if (r.segment[static_cast<std::size_t>(y * r.width + x)] != 255) {
          ++covered;
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
    report.image_fraction_covered += covered / double(r.width * r.height) / o.views;
    report.bbox_fraction += (x1 - x0 + 1) * double(y1 - y0 + 1) / double(r.width * r.height) / o.views;
  }
  auto images = std::make_shared<FrameImages>(views, targets, bgs);
  GpuEngine gpu(context);
  gpu.SetScene(views, lighting);
  gpu.SetImages(images);
  cpu.SetImages(images);
  report.device = gpu.name();
  report.peak = EstimateCpuPeak();

  int max_batch = 1;
  for (int n : o.batch_sizes) {
    if (n <= 0) throw InvalidArgument("bench: --batches: batch sizes must be > 0, got " + std::to_string(n));
    max_batch = std::max(max_batch, n);
  }
  for (int n : o.brute_force_batch_sizes) max_batch = std::max(max_batch, n);
  std::vector<Ellipsoid> candidates;
  for (int c = 0; c < max_batch; ++c) {
    const auto p = synthetic::Perturb(rng, body, 0.02, 3.0);
    candidates.insert(candidates.end(), p.begin(), p.end());
  }
  auto batch_of = [&](int n, bool culling) {
    return Batch{n, std::span<const Ellipsoid>(candidates.data(), static_cast<std::size_t>(n) * body.size()),
                 ~std::uint64_t{0}, 0, culling};
  };

  // Check results before timing: GPU against the CPU twin, culled against brute force.
  {
    const int n = std::min(16, max_batch);
    BatchStats culled_stats;
    const auto g = gpu.Score(batch_of(n, true), &culled_stats);
    const auto gb = gpu.Score(batch_of(n, false));
    const auto c = cpu.Score(batch_of(n, true));
    report.culling_scores_identical = g == gb;
    report.culled_over_brute = culled_stats.tests_performed / double(culled_stats.tests_brute_force);
    for (std::size_t i = 0; i < g.size(); ++i)
      report.gpu_vs_cpu_max_rel_diff =
          std::max(report.gpu_vs_cpu_max_rel_diff, std::abs(g[i].rgb() - c[i].rgb()) / std::max(1.0, c[i].rgb()));
    if (!report.culling_scores_identical || report.gpu_vs_cpu_max_rel_diff > 1e-4)
      throw NumericalError("benchmark check failed: GPU and CPU twin (or culled and brute-force) scores differ");
  }

  auto time_engine = [&](Engine& engine, int n, bool culling) {
    BenchmarkRow row;
    row.engine = engine.name();
    row.batch = n;
    row.culling = culling;
    const Batch batch = batch_of(n, culling);
    BatchStats stats;
    engine.Score(batch, &stats);  // warm-up (allocations, pipeline caches)
    int reps = 0;
    double prep = 0;
    const auto start = Clock::now();
    do {
      const auto p0 = Clock::now();
      (void)PrepareBatch(batch, std::span<const View>(views));
      prep += Seconds(p0, Clock::now());
      engine.Score(batch);
      ++reps;
    } while (Seconds(start, Clock::now()) - prep < o.min_seconds || reps < 2);
    const double total = Seconds(start, Clock::now()) - prep;  // the timed Score calls include their own prep
    row.seconds_per_batch = total / reps;
    row.prep_seconds_per_batch = prep / reps;
    row.candidate_views_per_second = n * o.views / row.seconds_per_batch;
    row.tests_per_batch = static_cast<double>(stats.tests_performed);
    row.brute_force_tests_per_batch = static_cast<double>(stats.tests_brute_force);
    row.tests_per_second = row.tests_per_batch / row.seconds_per_batch;
    row.fraction_of_peak = row.tests_per_second / report.peak.tests_per_second;
    return row;
  };
  for (int n : o.batch_sizes) {
    report.rows.push_back(time_engine(gpu, n, true));
    if (o.run_cpu) report.rows.push_back(time_engine(cpu, n, true));
  }
  for (int n : o.brute_force_batch_sizes) {
    if (n <= 0) continue;  // 0: none
    report.rows.push_back(time_engine(gpu, n, false));
    if (o.run_cpu) report.rows.push_back(time_engine(cpu, n, false));
  }
  return report;
}

nlohmann::json BenchmarkReport::ToJson() const {
  nlohmann::json j;
  j["device"] = device;
  j["image_fraction_covered"] = image_fraction_covered;
  j["bbox_fraction"] = bbox_fraction;
  j["culled_over_brute_force_tests"] = culled_over_brute;
  j["culling_scores_identical"] = culling_scores_identical;
  j["gpu_vs_cpu_max_rel_diff"] = gpu_vs_cpu_max_rel_diff;
  j["peak"] = {{"cores", peak.cores},         {"simd_lanes", peak.simd_lanes},
               {"fma_units", peak.fma_units}, {"clock_ghz", peak.clock_ghz},
               {"tests_per_second", peak.tests_per_second}, {"how", peak.how}};
  for (const BenchmarkRow& r : rows)
    j["rows"].push_back({{"engine", r.engine},
                         {"batch", r.batch},
                         {"culling", r.culling},
                         {"seconds_per_batch", r.seconds_per_batch},
                         {"prep_seconds_per_batch", r.prep_seconds_per_batch},
                         {"candidate_views_per_second", r.candidate_views_per_second},
                         {"tests_per_batch", r.tests_per_batch},
                         {"brute_force_tests_per_batch", r.brute_force_tests_per_batch},
                         {"tests_per_second", r.tests_per_second},
                         {"fraction_of_peak", r.fraction_of_peak}});
  return j;
}

std::string BenchmarkReport::ToText() const {
  std::ostringstream s;
  char line[512];
  s << "device: " << device << "\n";
  std::snprintf(line, sizeof line,
                "scene: model covers %.1f%% of each image (bounding box %.1f%%); culled tests / brute force = 1/%.0f; "
                "culled == brute-force scores: %s; GPU vs CPU twin max rel diff %.2g\n",
                100 * image_fraction_covered, 100 * bbox_fraction, 1.0 / culled_over_brute,
                culling_scores_identical ? "yes" : "NO", gpu_vs_cpu_max_rel_diff);
  s << line << "peak: " << peak.tests_per_second / 1e9 << " G tests/s (" << peak.how << ")\n";
  std::snprintf(line, sizeof line, "%-34s %6s %7s %12s %10s %14s %14s %14s %12s %8s\n", "engine", "batch", "culling",
                "s/batch", "prep s", "cand-views/s", "tests/batch", "brute/batch", "G tests/s", "peak");
  s << line;
  for (const BenchmarkRow& r : rows) {
    std::snprintf(line, sizeof line, "%-34s %6d %7s %12.5f %10.5f %14.1f %14.3g %14.3g %12.3f %7.1f%%\n",
                  r.engine.substr(0, 34).c_str(), r.batch, r.culling ? "on" : "off", r.seconds_per_batch, r.prep_seconds_per_batch,
                  r.candidate_views_per_second, r.tests_per_batch, r.brute_force_tests_per_batch,
                  r.tests_per_second / 1e9, 100 * r.fraction_of_peak);
    s << line;
  }
  // Ratios measured in this run.
  auto find = [&](bool gpu_engine, int batch) -> const BenchmarkRow* {
    for (const BenchmarkRow& r : rows)
      if (r.culling && r.batch == batch && (r.engine != "cpu") == gpu_engine) return &r;
    return nullptr;
  };
  const BenchmarkRow *g1 = find(true, 1), *g256 = find(true, 256);
  if (g1 && g256)
    s << "batch 256 vs batch 1 per candidate: " << g256->candidate_views_per_second / g1->candidate_views_per_second
      << "x\n";
  for (int b : {256, 1024}) {
    const BenchmarkRow *g = find(true, b), *c = find(false, b);
    if (g && c) s << "GPU engine vs CPU twin at batch " << b << ": " << c->seconds_per_batch / g->seconds_per_batch << "x\n";
  }
  return s.str();
}

}  // namespace ellitrack::engine
