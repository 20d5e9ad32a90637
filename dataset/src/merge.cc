// Merging a complete dataset directory into one HDF5 file (graspq/dataset/merge.h).
#include "graspq/dataset/merge.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "graspq/common/error.h"
#include "graspq/dataset/status.h"
#include "hdf5_handles.h"

namespace graspq::dataset {
namespace {

// Every reason not to merge, one line each.
std::vector<std::string> Problems(const DatasetStatus& s, const MergeOptions& options) {
  std::vector<std::string> out;
  for (const JobState& j : s.jobs) {
    if (j.state == "done" || (j.state == "failed" && options.allow_failed)) continue;
    std::string line = "job '" + j.job.key + "' (index " + std::to_string(j.job.index) + ") is " + j.state;
    if (j.state == "missing") line += ": no file " + j.file;
    if (j.state == "failed") line += ": " + j.detail + " (--allow-failed merges it anyway)";
    if (j.state == "corrupted" || j.state == "foreign") line += ": " + j.detail;
    out.push_back(line);
  }
  for (const StrayFile& f : s.strays) {
    if (f.problem.rfind("leftover temporary", 0) == 0) continue;  // harmless: never merged
    out.push_back(f.file + ": " + f.problem);
  }
  return out;
}

void WriteMerged(const std::string& path, const DatasetStatus& s) {
  const h5::Where root{path, "/"};
  h5::Handle f = h5::CreateFile(path);
  h5::WriteAttr(f.get(), "format", std::string(kMergedFileFormat), root);
  h5::WriteAttr(f.get(), "format_version", std::uint64_t{1}, root);
  h5::WriteAttr(f.get(), "manifest_id", s.index.manifest_id, root);
  h5::WriteAttr(f.get(), "manifest_file", s.index.manifest_file, root);
  h5::WriteAttr(f.get(), "name", s.index.name, root);
  h5::WriteAttr(f.get(), "seed", s.index.seed, root);
  h5::WriteAttr(f.get(), "planner", s.index.planner_json, root);
  h5::Handle jobs = h5::CreateGroup(f.get(), "jobs", root);
  std::vector<std::string> keys, states, files;
  std::vector<std::int64_t> grasps;
  for (const JobState& j : s.jobs) {
    h5::Handle src = h5::OpenFileReadOnly(j.file);
    if (H5Ocopy(src.get(), "/", jobs.get(), j.job.key.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0) {
      throw InputError(path + ": cannot copy " + j.file + " into /jobs/" + j.job.key);
    }
    keys.push_back(j.job.key);
    states.push_back(j.state);
    files.push_back(std::filesystem::path(j.file).filename().string());
    grasps.push_back(static_cast<std::int64_t>(j.grasps));
  }
  const h5::Where wi{path, "/index"};
  h5::Handle index = h5::CreateGroup(f.get(), "index", root);
  h5::WriteStrings(index.get(), "key", keys, wi);
  h5::WriteStrings(index.get(), "status", states, wi);
  h5::WriteStrings(index.get(), "file", files, wi);
  h5::WriteInt64s(index.get(), "grasps", grasps, wi);
  GRASPQ_THROW_UNLESS(f.Reset(), path, ": cannot flush the merged file (disk full?)");
}

}  // namespace

MergeSummary MergeDataset(const std::string& dir, const std::string& out_file, const MergeOptions& options) {
  const DatasetStatus s = ScanDataset(dir);
  const std::vector<std::string> problems = Problems(s, options);
  if (!problems.empty()) {
    std::string msg = "cannot merge " + dir + ": " + std::to_string(problems.size()) + " problem(s):";
    for (const std::string& p : problems) msg += "\n  " + p;
    throw InputError(msg);
  }
  const std::string tmp = out_file + ".tmp-" + std::to_string(::getpid());
  try {
    WriteMerged(tmp, s);
    GRASPQ_THROW_UNLESS(std::rename(tmp.c_str(), out_file.c_str()) == 0, out_file, ": cannot rename ", tmp,
                        " into place");
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  MergeSummary m;
  m.jobs = s.jobs.size();
  m.failed = s.failed;
  m.grasps = s.grasps;
  return m;
}

}  // namespace graspq::dataset
