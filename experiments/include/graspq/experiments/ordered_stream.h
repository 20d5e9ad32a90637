#pragma once
/// \file
/// A bounded window of work items in flight across worker threads, with the results handed back in input
/// order: the engine of `graspq rank`'s streaming. Memory is O(window) whatever the number of items; the
/// sequence of emitted results depends only on the inputs (not on the thread count or the scheduling),
/// provided `work` is a pure function of its item.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "graspq/common/error.h"

namespace graspq::experiments {

/// Options of StreamInOrder.
struct OrderedStreamOptions {
  int threads = 1;          ///< Worker threads (≥ 1); 1 runs everything on the calling thread.
  std::size_t window = 0;   ///< Items in flight at most (read, queued, running or awaiting emission); 0: 4·threads, ≥ 8.

  std::size_t ResolvedWindow() const {
    if (window > 0) return window;
    const std::size_t w = 4 * static_cast<std::size_t>(threads < 1 ? 1 : threads);
    return w < 8 ? 8 : w;
  }
  /// Throws InputError if threads < 1.
  void Validate() const { GRASPQ_THROW_UNLESS(threads >= 1, "ordered stream: threads must be >= 1, got ", threads); }
};

/// Pulls items from `next` (called on the calling thread only; returns std::nullopt at the end), runs
/// `work(item)` on the worker threads and calls `emit(result)` on the calling thread in the order the
/// items were pulled, each result as soon as it and all before it are done. At most `window` items exist at
/// once. If `work` throws, the exception is rethrown from StreamInOrder when that item's turn to be emitted
/// comes (so the earliest failing item decides, deterministically); the results before it have been
/// emitted, no further item is started, and all workers are joined first. If `next` or `emit` throws, the
/// workers are stopped and joined and the exception propagates. `work` must be safe to call concurrently.
template <typename In, typename Out>
void StreamInOrder(const std::function<std::optional<In>()>& next, const std::function<Out(In&)>& work,
                   const std::function<void(Out&&)>& emit, const OrderedStreamOptions& options) {
  options.Validate();
  const std::size_t window = options.ResolvedWindow();
  if (options.threads == 1) {
    while (std::optional<In> item = next()) emit(work(*item));
    return;
  }
  struct Slot {
    std::optional<Out> out;
    std::exception_ptr error;
  };
  std::mutex mutex;
  std::condition_variable work_ready, result_ready;
  std::deque<std::pair<std::size_t, In>> queue;  // pulled, not yet started
  std::map<std::size_t, Slot> done;              // finished, not yet emitted
  bool stop = false;

  auto worker = [&]() {
    for (;;) {
      std::pair<std::size_t, In> job;
      {
        std::unique_lock<std::mutex> lock(mutex);
        work_ready.wait(lock, [&] { return stop || !queue.empty(); });
        if (queue.empty()) return;  // stop and nothing left
        job = std::move(queue.front());
        queue.pop_front();
      }
      Slot slot;
      try {
        slot.out.emplace(work(job.second));
      } catch (...) {
        slot.error = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        done.emplace(job.first, std::move(slot));
      }
      result_ready.notify_one();
    }
  };
  std::vector<std::thread> workers;
  auto shut_down = [&]() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
      queue.clear();
    }
    work_ready.notify_all();
    for (auto& t : workers) t.join();
    workers.clear();
  };
  try {
    for (int t = 0; t < options.threads; ++t) workers.emplace_back(worker);
    std::size_t pulled = 0, emitted = 0;
    bool exhausted = false;
    for (;;) {
      while (!exhausted && pulled - emitted < window) {
        std::optional<In> item = next();
        if (!item) {
          exhausted = true;
          break;
        }
        {
          std::lock_guard<std::mutex> lock(mutex);
          queue.emplace_back(pulled++, std::move(*item));
        }
        work_ready.notify_one();
      }
      if (emitted == pulled) break;
      Slot slot;
      {
        std::unique_lock<std::mutex> lock(mutex);
        result_ready.wait(lock, [&] { return done.count(emitted) > 0; });
        auto it = done.find(emitted);
        slot = std::move(it->second);
        done.erase(it);
      }
      ++emitted;
      if (slot.error) std::rethrow_exception(slot.error);
      emit(std::move(*slot.out));
    }
  } catch (...) {
    shut_down();
    throw;
  }
  shut_down();
}

}  // namespace graspq::experiments
