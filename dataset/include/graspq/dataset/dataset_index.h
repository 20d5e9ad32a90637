#pragma once
/// \file
/// DIR/dataset.json: the identity and job table of the manifest a dataset directory belongs to, written by
/// `graspq dataset plan` (every shard writes the same text), read by status and merge, so that they need
/// no manifest and no object files.

#include <cstdint>
#include <string>
#include <vector>

#include "graspq/dataset/jobs.h"
#include "graspq/dataset/manifest.h"

namespace graspq::dataset {

/// One job as recorded in dataset.json.
struct IndexedJob {
  std::size_t index = 0;
  std::string key;
  std::uint64_t seed = 0;
  std::string object;   ///< Object path as written in the manifest.
  std::string hand;     ///< Hand URDF as written.
};

/// The content of dataset.json.
struct DatasetIndex {
  std::string manifest_id;
  std::string manifest_file;   ///< The manifest's path as given to the first run.
  std::string name;
  std::uint64_t seed = 0;
  std::string planner_json;
  std::vector<IndexedJob> jobs;
};

/// The index of a manifest and its jobs.
DatasetIndex MakeIndex(const Manifest& manifest, const std::vector<Job>& jobs);

/// JSON text of an index (deterministic).
std::string IndexToJson(const DatasetIndex& index);

/// Reads out_dir/dataset.json. Throws InputError naming the file if it is missing (not a dataset
/// directory: run `graspq dataset plan` first), unreadable or malformed.
DatasetIndex ReadIndex(const std::string& out_dir);

/// out_dir/dataset.json.
std::string IndexPath(const std::string& out_dir);

}  // namespace graspq::dataset
