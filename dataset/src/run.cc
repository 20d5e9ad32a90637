// The resumable run loop (graspq/dataset/run.h).
#include "graspq/dataset/run.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "graspq/common/error.h"
#include "graspq/dataset/dataset_index.h"
#include "graspq/dataset/job_file.h"

namespace graspq::dataset {
namespace {

namespace fs = std::filesystem;

void WriteTextAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    GRASPQ_THROW_UNLESS(out.good(), path, ": cannot write");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot rename " + tmp + " into place");
  }
}

// A job is complete when its file reads back, is done and belongs to this manifest; anything else
// (missing, failed, corrupted, another manifest's) is planned again.
bool IsComplete(const std::string& path, const std::string& manifest_id) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  try {
    const JobRecord r = ReadJobFile(path);
    return r.status == JobStatus::kDone && r.manifest_id == manifest_id;
  } catch (const InputError&) {
    return false;
  }
}

// Leftover temporaries of killed runs of this job (never of a running one: a job belongs to one shard).
void RemoveStaleTemporaries(const std::string& path) {
  const fs::path target(path);
  const std::string prefix = TempPrefix(target.filename().string());
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(target.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0) fs::remove(entry.path(), ec);
  }
}

}  // namespace

std::string JobFilePath(const std::string& out_dir, const std::string& key) {
  return (fs::path(out_dir) / "jobs" / (key + ".h5")).string();
}

void PrepareDatasetDir(const std::string& out_dir, const Manifest& manifest, const std::vector<Job>& jobs) {
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "jobs", ec);
  GRASPQ_THROW_UNLESS(!ec && fs::is_directory(fs::path(out_dir) / "jobs"), out_dir,
                      ": cannot create the dataset directory (", ec.message(), ")");
  const DatasetIndex index = MakeIndex(manifest, jobs);
  if (fs::exists(IndexPath(out_dir))) {
    const DatasetIndex existing = ReadIndex(out_dir);
    GRASPQ_THROW_UNLESS(existing.manifest_id == index.manifest_id, out_dir, " holds the dataset of another manifest (",
                        existing.manifest_file, ", id ", existing.manifest_id, "; ", manifest.file, " has id ",
                        index.manifest_id, "): use another --out directory");
    return;
  }
  WriteTextAtomically(IndexPath(out_dir), IndexToJson(index));
}

RunSummary RunDataset(const Manifest& manifest, const std::vector<Job>& jobs, const RunOptions& options,
                      const JobFunction& plan, const std::function<void(const JobEvent&)>& on_event) {
  const std::string manifest_id = ManifestId(manifest, jobs);
  RunSummary summary;
  for (const Job& job : ShardJobs(jobs, options.shard)) {
    ++summary.jobs;
    const std::string path = JobFilePath(options.out_dir, job.key);
    JobEvent event;
    event.job = &job;
    if (IsComplete(path, manifest_id)) {
      ++summary.skipped;
      event.outcome = "skipped";
      if (on_event) on_event(event);
      continue;
    }
    RemoveStaleTemporaries(path);
    const auto start = std::chrono::steady_clock::now();
    JobRecord record;
    try {
      record = plan(job);
      record.status = JobStatus::kDone;
      record.Check();
    } catch (const std::exception& e) {
      record = JobRecord();  // a failed job has no grasps: empty, consistent arrays
      record.status = JobStatus::kFailed;
      record.error = e.what();
      const ObjectEntry& o = manifest.objects[job.object];
      const HandEntry& h = manifest.hands[job.hand];
      record.object_file = o.path_as_written;
      record.object_scale = o.scale;
      record.object_size = o.size;
      record.object_repair = o.repair;
      record.hand_urdf = h.urdf_as_written;
      record.hand_sidecar = h.sidecar_as_written;
      record.hand_name = h.name;
    }
    if (record.status == JobStatus::kFailed) {
      record.transforms = {{0, 4, 4}, {}};
      record.pregrasp_transforms = {{0, 4, 4}, {}};
      record.joint_values = {{0, 0}, {}};
      record.activation = {{0, 0}, {}};
      record.joint_names.clear();
      record.activation_labels.clear();
      record.score.clear();
      record.force_closure.clear();
      record.qualities.clear();
      record.contact_offsets = {0};
      record.contact_points = {{0, 3}, {}};
      record.contact_normals = {{0, 3}, {}};
      record.contact_links.clear();
      record.contact_max_force.clear();
      record.object_pose = {{4, 4}, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}};
      if (record.options_json.empty()) record.options_json = manifest.planner_json;
      if (record.summary_json.empty()) record.summary_json = "{}";
      if (record.object_record_json.empty()) record.object_record_json = "{}";
    }
    record.manifest_id = manifest_id;
    record.key = job.key;
    record.job_index = job.index;
    record.seed = job.seed;
    record.dataset_seed = manifest.seed;
    record.shard = options.shard.ToString();
    record.graspq_version = options.graspq_version;
    record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    WriteJobFile(path, record);
    event.outcome = JobStatusName(record.status);
    event.grasps = record.grasps();
    event.seconds = record.seconds;
    event.error = record.error;
    summary.grasps += record.grasps();
    summary.seconds += record.seconds;
    ++(record.status == JobStatus::kDone ? summary.done : summary.failed);
    if (on_event) on_event(event);
  }
  return summary;
}

}  // namespace graspq::dataset
