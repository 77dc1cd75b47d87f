// ParallelFor: runs fn(i) for i in [0, n) on all hardware threads (OpenCV's
// persistent pool: no thread is started per call), in contiguous stripes.
// fn must be safe to call concurrently for different i. The first exception
// thrown by fn is rethrown once every stripe has stopped (the remaining
// items are skipped).
#pragma once

#include <cstddef>
#include <functional>

namespace ellitrack {

// Number of worker threads ParallelFor uses (hardware concurrency, >= 1), or
// the value of ELLITRACK_THREADS when set.
unsigned WorkerThreads();

void ParallelFor(std::size_t n, const std::function<void(std::size_t)>& fn);

}  // namespace ellitrack
