#pragma once
/// \file
/// Splitting a candidate stream into N shards for independent jobs (Slurm array tasks): shard I of N
/// takes the candidates whose input index i satisfies i mod N = I (round robin, so every shard sees the
/// same mix whatever the order of the input, and no shard needs the total count).

#include <cstddef>
#include <string>

namespace graspq::experiments {

/// Shard `index` of `count` (0 ≤ index < count); the default {0, 1} is the whole stream.
struct ShardSpec {
  std::size_t index = 0;
  std::size_t count = 1;

  /// True if input index `i` belongs to this shard.
  bool Contains(std::size_t i) const { return i % count == index; }
  /// "I/N".
  std::string ToString() const { return std::to_string(index) + "/" + std::to_string(count); }
};

/// Parses "I/N" (0-based I, as SLURM_ARRAY_TASK_ID with --array=0-(N-1)). Throws InputError naming
/// `option` and the text unless it is two non-negative integers with I < N.
ShardSpec ParseShard(const std::string& text, const std::string& option = "--shard");

}  // namespace graspq::experiments
