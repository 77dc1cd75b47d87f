#include "engine/benchmark.h"

#include <catch2/catch.hpp>

#include "core/error.h"

namespace ellitrack::engine {
namespace {

// A small, quick benchmark: the figures are not judged here (the machines are
// noisy), only that every configuration is timed and its counts are consistent.
BenchmarkOptions SmallOptions() {
  BenchmarkOptions o;
  o.width = 96;
  o.height = 72;
  o.views = 2;
  o.batch_sizes = {1, 3};
  o.brute_force_batch_sizes = {2};
  o.min_seconds = 0.0;
  return o;
}

TEST_CASE("The benchmark times culled and brute-force batches on both engines", "[engine][benchmark]") {
  VulkanContext context;
  const BenchmarkReport report = RunBenchmark(context, SmallOptions());
  CHECK(report.culling_scores_identical);
  CHECK(report.gpu_vs_cpu_max_rel_diff <= 1e-4);
  REQUIRE(report.rows.size() == 6);  // (1, 3 culled; 2 brute force) x (GPU, CPU twin)
  int brute_rows = 0;
  for (const BenchmarkRow& r : report.rows) {
    INFO(r.engine << " batch " << r.batch << (r.culling ? " culled" : " brute force"));
    CHECK(r.seconds_per_batch > 0);
    CHECK(r.candidate_views_per_second == Approx(r.batch * 2 / r.seconds_per_batch));
    CHECK(r.tests_per_batch > 0);
    if (r.culling) {
      CHECK(r.tests_per_batch < r.brute_force_tests_per_batch);
    } else {
      ++brute_rows;
      CHECK(r.batch == 2);
      CHECK(r.tests_per_batch == r.brute_force_tests_per_batch);
    }
  }
  CHECK(brute_rows == 2);
  const auto j = report.ToJson();
  REQUIRE(j["rows"].size() == 6);
  CHECK(j["rows"][5]["culling"] == false);
  CHECK(report.ToText().find(" off ") != std::string::npos);
  CHECK(context.TakeValidationMessages().empty());
}

TEST_CASE("The benchmark refuses batch sizes below one", "[engine][benchmark]") {
  VulkanContext context;
  BenchmarkOptions o = SmallOptions();
  o.batch_sizes = {1, 0};
  CHECK_THROWS_AS(RunBenchmark(context, o), InvalidArgument);
  CHECK_THROWS_WITH(RunBenchmark(context, o), Catch::Contains("--batches"));
}

}  // namespace
}  // namespace ellitrack::engine
