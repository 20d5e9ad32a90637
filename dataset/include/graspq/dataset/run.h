#pragma once
/// \file
/// The resumable run loop of `graspq dataset plan`: runs the jobs of one shard one after another, each
/// writing its own job file atomically; skips jobs whose file is already complete (done, readable, of this
/// manifest); a job that throws is recorded as failed (its file says why) and the run goes on. The
/// planning itself is the caller's JobFunction, so this loop needs no planner.

#include <functional>
#include <string>
#include <vector>

#include "graspq/dataset/job_record.h"
#include "graspq/dataset/jobs.h"
#include "graspq/dataset/manifest.h"

namespace graspq::dataset {

/// Plans one job: fills the object, hand, grasp and run parts of a record (RunDataset sets the identity,
/// status and timing). May throw: the job is then recorded as failed with what() as its error.
using JobFunction = std::function<JobRecord(const Job&)>;

/// What happened to one job of the run.
struct JobEvent {
  const Job* job = nullptr;
  std::string outcome;          ///< "skipped" (already done), "done" or "failed".
  std::size_t grasps = 0;
  double seconds = 0;
  std::string error;            ///< "failed": why.
};

/// Counters of a run.
struct RunSummary {
  std::size_t jobs = 0;         ///< Jobs of the shard.
  std::size_t skipped = 0, done = 0, failed = 0;
  std::size_t grasps = 0;       ///< Grasps of the jobs planned now.
  double seconds = 0;           ///< Wall time of the jobs planned now.
};

/// Options of RunDataset.
struct RunOptions {
  std::string out_dir;          ///< The dataset directory (job files go to out_dir/jobs/).
  experiments::ShardSpec shard; ///< Which jobs (default: all).
  std::string graspq_version;   ///< Recorded in every file.
};

/// The job file of `key` in `out_dir`: out_dir/jobs/<key>.h5.
std::string JobFilePath(const std::string& out_dir, const std::string& key);

/// Writes out_dir/dataset.json (the manifest's identity and job table, which status and merge read) unless
/// it exists with the same manifest id; creates out_dir/jobs/. Throws InputError naming the directory if it
/// holds the dataset of another manifest (never mixes two datasets), or cannot be written.
void PrepareDatasetDir(const std::string& out_dir, const Manifest& manifest, const std::vector<Job>& jobs);

/// Runs the shard's jobs (see the file comment); `on_event` (may be empty) hears about each job as it ends.
/// Throws only when a job file cannot be written at all (InputError naming it).
RunSummary RunDataset(const Manifest& manifest, const std::vector<Job>& jobs, const RunOptions& options,
                      const JobFunction& plan, const std::function<void(const JobEvent&)>& on_event = nullptr);

}  // namespace graspq::dataset
