// The engine benchmark behind `ellitrack bench`: a body-sized cluster of 33
// ellipsoids seen by 3 cameras at 768x576, scored in batches of perturbed
// candidates by the GPU engine and by the CPU twin with the same culling.
// Results are checked (GPU == CPU twin, culled == brute force) before timing.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/context.h"

namespace ellitrack::engine {

struct BenchmarkOptions {
  int width = 768, height = 576, views = 3;
  std::vector<int> batch_sizes{1, 16, 256, 1024};
  // Also timed without culling (every pixel of every view tests every
  // ellipsoid): the coverage-test loop's own rate, against the peak.
  std::vector<int> brute_force_batch_sizes{1, 16};
  double min_seconds = 1.0;  // time each configuration for at least this long
  bool run_cpu = true;
};

struct BenchmarkRow {
  std::string engine;  // "vulkan:<device>" or "cpu"
  int batch = 0;
  bool culling = true;  // false: brute force (every ellipsoid tested on every pixel)
  double seconds_per_batch = 0;
  double prep_seconds_per_batch = 0;  // host projection + tiling, included in seconds_per_batch
  double candidate_views_per_second = 0;
  double tests_per_batch = 0, brute_force_tests_per_batch = 0;
  double tests_per_second = 0;
  double fraction_of_peak = 0;
};

// Peak ray-ellipsoid test rate of this CPU: cores x SIMD lanes x clock x FMA
// units x 2 flops / kFlopsPerTest, read from /proc/cpuinfo.
struct PeakEstimate {
  int cores = 0, simd_lanes = 0, fma_units = 0;
  double clock_ghz = 0, tests_per_second = 0;
  std::string how;
};
inline constexpr double kFlopsPerTest = 10.0;  // CoverAt: 2 subtractions, 4 multiplies, 4 adds (shaders/include/raycast.glsl)
PeakEstimate EstimateCpuPeak();

struct BenchmarkReport {
  std::string device;
  double image_fraction_covered = 0;  // mean model mask area / image area
  double bbox_fraction = 0;           // mean area of the model's bounding box / image area
  double culled_over_brute = 0;       // tests performed / brute-force tests
  bool culling_scores_identical = false;
  double gpu_vs_cpu_max_rel_diff = 0;
  PeakEstimate peak;
  std::vector<BenchmarkRow> rows;
  nlohmann::json ToJson() const;
  std::string ToText() const;
};

BenchmarkReport RunBenchmark(VulkanContext& context, const BenchmarkOptions& options);

}  // namespace ellitrack::engine
