#pragma once
/// \file
/// The jobs of a manifest: one per (object, hand), in manifest order (objects outer, hands inner), each with
/// a key ("<object>__<hand>", also its file name), and a seed derived from the dataset seed and the key
/// alone, so that a job's result does not depend on the sharding, on the order jobs run in, or on the
/// thread count.

#include <cstdint>
#include <string>
#include <vector>

#include "graspq/dataset/manifest.h"
#include "graspq/experiments/shard.h"

namespace graspq::dataset {

/// One (object, hand) job.
struct Job {
  std::size_t index = 0;     ///< Position in the manifest's job list (object-major).
  std::string key;           ///< "<object name>__<hand name>": unique within the manifest.
  std::size_t object = 0;    ///< Index into Manifest::objects.
  std::size_t hand = 0;      ///< Index into Manifest::hands.
  std::uint64_t seed = 0;    ///< DeriveJobSeed(manifest.seed, key).
};

/// The planner seed of a job: SplitMix64's finaliser over the dataset seed and the FNV-1a 64 hash of the
/// key. A pure function of its arguments.
std::uint64_t DeriveJobSeed(std::uint64_t dataset_seed, const std::string& key);

/// Every job of the manifest, in manifest order. Throws InputError naming both entries if two jobs share a
/// key (possible only through the "__" separator inside names, e.g. objects "a__b" × hand "c" and "a" × "b__c").
std::vector<Job> ExpandJobs(const Manifest& manifest);

/// The jobs of shard `shard` (job index mod N = I, experiments/shard.h), in manifest order.
std::vector<Job> ShardJobs(const std::vector<Job>& jobs, const experiments::ShardSpec& shard);

/// The identity of a manifest's dataset: 16 hex digits of FNV-1a 64 over the manifest format version, the
/// seed, the canonical planner options and every job (key, object path as written, scale, size, repair,
/// hand URDF and sidecar as written). Recorded in every job file, so that status and merge recognise files
/// of another manifest. Independent of where the manifest lives (paths as written, not resolved).
std::string ManifestId(const Manifest& manifest, const std::vector<Job>& jobs);

/// FNV-1a 64 of `text`.
std::uint64_t Fnv1a64(const std::string& text);

}  // namespace graspq::dataset
