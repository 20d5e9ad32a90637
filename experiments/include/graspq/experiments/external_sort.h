#pragma once
/// \file
/// Sorting a stream of text lines too large for memory (`graspq rank --sort`): sorted runs of at most
/// `max_lines_in_memory` lines are written to temporary files and merged (k-way, in passes of at most
/// `fan_in` runs). Order: RanksBefore of the caller's (score, index) key (experiments/top_k.h), i.e.
/// decreasing score, ties by index, NaN last. Lines must not contain "\n".

#include <cstddef>
#include <functional>
#include <string>
#include <utility>

namespace graspq::experiments {

/// Options of ExternalSortLines.
struct ExternalSortOptions {
  std::size_t max_lines_in_memory = 50000;  ///< Lines per sorted run (≥ 1).
  std::size_t fan_in = 64;                  ///< Runs merged at once (≥ 2).
  std::string temp_dir;                     ///< Where the runs go ("" = std::filesystem::temp_directory_path()).
  /// Throws InputError for a zero run size, fan_in < 2 or a temp_dir that is not a directory.
  void Validate() const;
};

/// Counters of one sort.
struct ExternalSortStats {
  std::size_t lines = 0;        ///< Lines sorted.
  std::size_t runs = 0;         ///< Initial sorted runs written to temporary files (0: sorted in memory).
  std::size_t merge_passes = 0; ///< Merge passes over temporary files.
};

/// Reads every line from `next` (false at the end), sorts them by `key(line)` = (score, index) and calls
/// `emit(line)` in sorted order. Temporary files are removed on return and on exceptions. Throws
/// InputError if a temporary file cannot be written or read, or whatever `next`, `key` or `emit` throw.
ExternalSortStats ExternalSortLines(const std::function<bool(std::string*)>& next,
                                    const std::function<std::pair<double, std::size_t>(const std::string&)>& key,
                                    const std::function<void(const std::string&)>& emit,
                                    const ExternalSortOptions& options = {});

}  // namespace graspq::experiments
