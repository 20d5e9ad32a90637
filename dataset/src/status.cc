// The state of a dataset directory (graspq/dataset/status.h).
#include "graspq/dataset/status.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "graspq/common/error.h"
#include "graspq/dataset/job_file.h"
#include "graspq/dataset/run.h"
#include "graspq/experiments/shard.h"

namespace graspq::dataset {
namespace {

namespace fs = std::filesystem;

// N of "I/N", 0 if it does not parse.
std::size_t ShardCount(const std::string& shard) {
  try {
    return experiments::ParseShard(shard).count;
  } catch (const InputError&) {
    return 0;
  }
}

bool IsTemporary(const std::string& name) { return !name.empty() && name[0] == '.' && name.find(".tmp-") != std::string::npos; }

}  // namespace

DatasetStatus ScanDataset(const std::string& dir, std::size_t tasks) {
  DatasetStatus s;
  s.index = ReadIndex(dir);
  std::map<std::string, std::size_t> by_key;
  for (const IndexedJob& job : s.index.jobs) by_key.emplace(job.key, by_key.size());
  std::set<std::size_t> shard_counts;

  for (const IndexedJob& job : s.index.jobs) {
    JobState st;
    st.job = job;
    st.file = JobFilePath(dir, job.key);
    std::error_code ec;
    if (!fs::exists(st.file, ec)) {
      st.state = "missing";
    } else {
      try {
        const JobRecord r = ReadJobFile(st.file);
        if (r.manifest_id != s.index.manifest_id || r.key != job.key) {
          st.state = "foreign";
          st.detail = "written for manifest " + r.manifest_id + " as job '" + r.key + "'";
        } else {
          st.state = JobStatusName(r.status);
          st.grasps = r.grasps();
          st.seconds = r.seconds;
          st.shard = r.shard;
          st.detail = r.error;
          if (const std::size_t n = ShardCount(r.shard)) shard_counts.insert(n);
        }
      } catch (const InputError& e) {
        st.state = "corrupted";
        st.detail = e.what();
      }
    }
    if (st.state == "done") {
      ++s.done;
      s.grasps += st.grasps;
    }
    if (st.state == "done" || st.state == "failed") s.seconds += st.seconds;
    s.failed += st.state == "failed";
    s.missing += st.state == "missing";
    s.corrupted += st.state == "corrupted";
    s.foreign += st.state == "foreign";
    s.jobs.push_back(st);
  }

  // Everything else under jobs/.
  std::set<std::string> job_files;
  for (const JobState& st : s.jobs) job_files.insert(fs::path(st.file).filename().string());
  std::vector<fs::path> others;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(fs::path(dir) / "jobs", ec)) {
    if (job_files.count(entry.path().filename().string()) == 0) others.push_back(entry.path());
  }
  std::sort(others.begin(), others.end());
  for (const fs::path& p : others) {
    const std::string name = p.filename().string();
    StrayFile stray{p.string(), ""};
    if (IsTemporary(name)) {
      stray.problem = "leftover temporary of a killed job (removed when the job runs again)";
    } else {
      try {
        const JobRecord r = ReadJobFile(p.string());
        if (r.manifest_id != s.index.manifest_id) {
          stray.problem = "a job file of another manifest (id " + r.manifest_id + ", job '" + r.key + "')";
        } else if (by_key.count(r.key) != 0) {
          stray.problem = "duplicate of job '" + r.key + "' (its file is " + JobFilePath(dir, r.key) + ")";
        } else {
          stray.problem = "job '" + r.key + "' is not in the manifest";
        }
      } catch (const InputError& e) {
        stray.problem = std::string("not a readable job file: ") + e.what();
      }
    }
    s.strays.push_back(stray);
  }

  s.grasps_per_second = s.seconds > 0 ? static_cast<double>(s.grasps) / s.seconds : 0.0;
  s.tasks = tasks > 0 ? tasks : (shard_counts.size() == 1 ? *shard_counts.begin() : 0);
  if (s.tasks > 0) {
    std::set<std::size_t> todo;
    for (const JobState& st : s.jobs) {
      if (st.state != "done") todo.insert(st.job.index % s.tasks);
    }
    s.resubmit.assign(todo.begin(), todo.end());
  }
  return s;
}

}  // namespace graspq::dataset
