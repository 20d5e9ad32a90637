#pragma once
/// \file
/// The state of a dataset directory (`graspq dataset status`): every job of its manifest is done, failed,
/// missing, corrupted (its file does not read back) or foreign (its file belongs to another manifest);
/// every other file under jobs/ is a stray (a duplicate of a job, a file of another manifest, a leftover
/// temporary of a killed job, an unreadable file). Also the grasps so far, the throughput, and the Slurm
/// array indices whose shards must run again.

#include <cstddef>
#include <string>
#include <vector>

#include "graspq/dataset/dataset_index.h"

namespace graspq::dataset {

/// One job of the manifest.
struct JobState {
  IndexedJob job;
  std::string state;      ///< "done", "failed", "missing", "corrupted" or "foreign".
  std::string file;       ///< The job's file (exists unless missing).
  std::size_t grasps = 0;
  double seconds = 0;     ///< Wall time the job took [s].
  std::string shard;      ///< "I/N" of the run that wrote it.
  std::string detail;     ///< failed: the job's error; corrupted: why it does not read; foreign: its manifest id.
};

/// A file under jobs/ that is not one of the manifest's job files.
struct StrayFile {
  std::string file;
  std::string problem;    ///< "duplicate of job K", "another manifest (id X)", "leftover temporary", ...
};

/// The whole directory.
struct DatasetStatus {
  DatasetIndex index;
  std::vector<JobState> jobs;        ///< In manifest order.
  std::vector<StrayFile> strays;
  std::size_t done = 0, failed = 0, missing = 0, corrupted = 0, foreign = 0;
  std::size_t grasps = 0;            ///< Over the done jobs.
  double seconds = 0;                ///< Sum of the done and failed jobs' wall times [s].
  double grasps_per_second = 0;      ///< grasps / seconds (per job process; 0 if nothing ran).
  std::size_t tasks = 0;             ///< N of the shards (given, else as recorded in the files; 0: unknown).
  std::vector<std::size_t> resubmit; ///< Array indices I < tasks whose shard has a job that is not done.
  /// True when every job is done and no stray file is there.
  bool Complete() const { return done == jobs.size() && strays.empty(); }
};

/// Scans `dir` (dataset.json + jobs/). `tasks` > 0 sets N for the resubmit list; 0 takes it from the shard
/// attribute of the job files when they agree. Throws InputError if `dir` is not a dataset directory.
DatasetStatus ScanDataset(const std::string& dir, std::size_t tasks = 0);

}  // namespace graspq::dataset
