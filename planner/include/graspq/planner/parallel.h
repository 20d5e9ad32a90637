#pragma once
/// \file
/// Deterministic parallelism for the planner: per-index seeds and a parallel for-loop whose results do
/// not depend on the number of threads (each index writes only its own slot; the caller merges by index).

#include <cstddef>
#include <cstdint>
#include <functional>

#include "graspq/common/parallel.h"

namespace graspq::planner {

/// A 32-bit seed for stream `stream`, item `index` of a run seeded with `seed`. Pure function of its
/// arguments (SplitMix64 finaliser over the three values), so candidate i gets the same random numbers
/// whatever thread evaluates it and whatever the thread count is.
std::uint32_t DeriveSeed(std::uint64_t seed, std::uint64_t index, std::uint64_t stream = 0);

/// Number of worker threads for a requested count: `requested` if ≥ 1, else
/// std::thread::hardware_concurrency() (at least 1). Throws InputError if requested < 0.
int ResolveThreads(int requested);

/// The shared parallel for-loop (graspq/common/parallel.h), also used by quality's PGR search.
using graspq::ParallelFor;

}  // namespace graspq::planner
