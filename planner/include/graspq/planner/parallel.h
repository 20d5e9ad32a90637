#pragma once
/// \file
/// Deterministic parallelism for the planner: per-index seeds and a parallel for-loop whose results do
/// not depend on the number of threads (each index writes only its own slot; the caller merges by index).

#include <cstddef>
#include <cstdint>
#include <functional>

namespace graspq::planner {

/// A 32-bit seed for stream `stream`, item `index` of a run seeded with `seed`. Pure function of its
/// arguments (SplitMix64 finaliser over the three values), so candidate i gets the same random numbers
/// whatever thread evaluates it and whatever the thread count is.
std::uint32_t DeriveSeed(std::uint64_t seed, std::uint64_t index, std::uint64_t stream = 0);

/// Number of worker threads for a requested count: `requested` if ≥ 1, else
/// std::thread::hardware_concurrency() (at least 1). Throws InputError if requested < 0.
int ResolveThreads(int requested);

/// Runs body(index, worker) exactly once for every index in [0, n), on min(threads, n) worker threads
/// (worker in [0, threads), usable to pick per-thread scratch). Indices are handed out in increasing
/// order from a shared counter. When `body` throws, no further indices are started, all workers are
/// joined and the exception of the lowest failing index is rethrown. threads ≤ 1 runs inline.
/// `body` must be safe to call concurrently for different indices.
void ParallelFor(std::size_t n, int threads, const std::function<void(std::size_t index, int worker)>& body);

}  // namespace graspq::planner
