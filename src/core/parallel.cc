#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>

#include <opencv2/core/utility.hpp>

namespace ellitrack {

unsigned WorkerThreads() {
  if (const char* env = std::getenv("ELLITRACK_THREADS")) {
    const int v = std::atoi(env);
    if (v > 0) return static_cast<unsigned>(v);
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

// On OpenCV's persistent thread pool (cv::parallel_for_): no threads are
// started per call, which matters for the engine's many small batches.
void ParallelFor(std::size_t n, const std::function<void(std::size_t)>& fn) {
  const unsigned threads = WorkerThreads();
  if (threads <= 1 || n <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  static std::once_flag configured;
  std::call_once(configured, [threads] { cv::setNumThreads(static_cast<int>(threads)); });
  std::exception_ptr error;  // the first exception; set once, under error_mutex
  std::mutex error_mutex;
  std::atomic<bool> failed{false};
  // Stripes of a few items each, so uneven work balances.
  const double stripes = static_cast<double>(std::min<std::size_t>(n, std::size_t{threads} * 8));
  cv::parallel_for_(
      cv::Range(0, static_cast<int>(n)),
      [&](const cv::Range& r) {
        for (int i = r.start; i < r.end && !failed.load(std::memory_order_relaxed); ++i) {
          try {
            fn(static_cast<std::size_t>(i));
          } catch (...) {
            std::lock_guard<std::mutex> lock(error_mutex);
            if (!error) error = std::current_exception();
            failed = true;
            return;
          }
        }
      },
      stripes);
  if (error) std::rethrow_exception(error);
}

}  // namespace ellitrack
