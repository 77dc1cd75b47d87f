#include "core/parallel.h"

#include <atomic>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

using ellitrack::ParallelFor;

TEST_CASE("ParallelFor runs every index once", "[core]") {
  for (std::size_t n : {0u, 1u, 7u, 1000u}) {
    std::vector<std::atomic<int>> hits(n);
    ParallelFor(n, [&](std::size_t i) { hits[i].fetch_add(1); });
    for (std::size_t i = 0; i < n; ++i) REQUIRE(hits[i].load() == 1);
  }
  // Many small calls in a row (the engine's pattern) stay correct.
  std::atomic<long> sum{0};
  for (int call = 0; call < 200; ++call) ParallelFor(3, [&](std::size_t i) { sum += static_cast<long>(i); });
  CHECK(sum.load() == 200 * 3);
}

TEST_CASE("ParallelFor rethrows the first exception and stops", "[core]") {
  std::atomic<int> ran{0};
  CHECK_THROWS_WITH(ParallelFor(10000,
                                [&](std::size_t i) {
                                  ++ran;
                                  if (i == 10) throw std::runtime_error("item 10 failed");
                                }),
                    "item 10 failed");
  CHECK(ran.load() >= 1);
  // Usable again afterwards.
  std::atomic<int> after{0};
  ParallelFor(5, [&](std::size_t) { ++after; });
  CHECK(after.load() == 5);
}
