#pragma once
/// \file
/// The one parallel for-loop of graspq, used by quality (PGR search) and planner (sampling, refinement,
/// measures) alike: results do not depend on the number of threads when each index writes only its own
/// slot and the caller merges by index. Header-only because graspq::common is an interface library.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

namespace graspq {

/// Runs body(index, worker) exactly once for every index in [0, n), on min(threads, n) worker threads
/// (worker in [0, threads), usable to pick per-thread scratch). Indices are handed out in increasing
/// order from a shared counter. When `body` throws, no further indices are started, all workers are
/// joined and the exception of the lowest failing index is rethrown. threads ≤ 1 runs inline.
/// `body` must be safe to call concurrently for different indices.
inline void ParallelFor(std::size_t n, int threads,
                        const std::function<void(std::size_t index, int worker)>& body) {
  if (n == 0) return;
  const std::size_t workers =
      std::min<std::size_t>(n, threads < 1 ? 1 : static_cast<std::size_t>(threads));
  if (workers <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i, 0);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::size_t failed_index = std::numeric_limits<std::size_t>::max();
  std::exception_ptr error;
  auto run = [&](int worker) {
    while (!failed.load(std::memory_order_relaxed)) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) break;
      try {
        body(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (i < failed_index) {
          failed_index = i;
          error = std::current_exception();
        }
        failed.store(true);
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(run, static_cast<int>(w));
  run(0);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace graspq
