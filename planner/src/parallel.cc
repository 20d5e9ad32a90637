#include "graspq/planner/parallel.h"

#include <thread>

#include "graspq/common/error.h"

namespace graspq::planner {
namespace {
std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
}  // namespace

std::uint32_t DeriveSeed(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  const std::uint64_t h = SplitMix64(SplitMix64(SplitMix64(seed) ^ index) ^ (stream * 0xD1B54A32D192ED03ull));
  return static_cast<std::uint32_t>(h ^ (h >> 32));
}

int ResolveThreads(int requested) {
  GRASPQ_THROW_UNLESS(requested >= 0, "threads must be >= 0 (0 = all cores), got ", requested);
  if (requested >= 1) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

}  // namespace graspq::planner
