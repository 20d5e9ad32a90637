#pragma once
/// \file
/// `graspq dataset merge`: one HDF5 file holding every job of a complete dataset directory (each job's file
/// copied unchanged, HDF5 object copy, under /jobs/<key>) and an /index table. Refuses, naming every
/// problem, a directory with missing, corrupted or foreign jobs, duplicates or files of another manifest
/// (status.h), and failed jobs unless they are allowed. The merged file is written atomically.

#include <cstddef>
#include <string>

namespace graspq::dataset {

/// The "format" attribute of a merged file.
inline constexpr const char* kMergedFileFormat = "graspq-dataset";

/// Options of MergeDataset.
struct MergeOptions {
  bool allow_failed = false;  ///< Merge failed jobs too (as /jobs/<key> with status "failed" and no grasps).
};

/// What was merged.
struct MergeSummary {
  std::size_t jobs = 0, failed = 0, grasps = 0;
};

/// Merges `dir` into `out_file` (see the file comment). Throws InputError listing every problem.
MergeSummary MergeDataset(const std::string& dir, const std::string& out_file, const MergeOptions& options = {});

}  // namespace graspq::dataset
