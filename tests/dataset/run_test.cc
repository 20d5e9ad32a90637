// graspq/dataset/run.h: the run loop resumes, isolates failures, and replans what is not complete.
#include "graspq/dataset/run.h"

#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "graspq/dataset/dataset_index.h"
#include "graspq/dataset/job_file.h"
#include "test_util.h"

namespace graspq::dataset {
namespace {

namespace fs = std::filesystem;
using testing::Hand;
using testing::ManifestText;
using testing::Obj;
using testing::SyntheticRecord;

struct Fixture {
  Manifest manifest = ParseManifestText(ManifestText(Obj("mug.obj") + "," + Obj("banana.obj") + "," + Obj("bottle.obj"),
                                                     Hand("parallel_jaw") + "," + Hand("barrett_like")),
                                        "m.json");
  std::vector<Job> jobs = ExpandJobs(manifest);
  std::string dir;
  std::set<std::string> fail;        // keys whose plan throws
  std::vector<std::string> planned;  // keys planned, in order
  explicit Fixture(const std::string& name) : dir(test_support::ScratchDir() + name) {
    fs::remove_all(dir);
    PrepareDatasetDir(dir, manifest, jobs);
  }
  RunSummary Run(experiments::ShardSpec shard = {}) {
    RunOptions o;
    o.out_dir = dir;
    o.shard = shard;
    o.graspq_version = "test";
    return RunDataset(manifest, jobs, o, [this](const Job& j) {
      planned.push_back(j.key);
      if (fail.count(j.key) != 0) throw InputError("bad mesh in " + j.key);
      return SyntheticRecord(j.index % 3, static_cast<double>(j.index));
    });
  }
};

TEST(DatasetRun, PlansEveryJobOnceAndRecordsIdentity) {
  Fixture f("run_all");
  const RunSummary s = f.Run();
  EXPECT_EQ(s.jobs, 6u);
  EXPECT_EQ(s.done, 6u);
  EXPECT_EQ(f.planned.size(), 6u);
  for (const Job& j : f.jobs) {
    const JobRecord r = ReadJobFile(JobFilePath(f.dir, j.key));
    EXPECT_EQ(r.key, j.key);
    EXPECT_EQ(r.job_index, j.index);
    EXPECT_EQ(r.seed, j.seed);
    EXPECT_EQ(r.manifest_id, ManifestId(f.manifest, f.jobs));
    EXPECT_EQ(r.status, JobStatus::kDone);
    EXPECT_EQ(r.grasps(), j.index % 3);
  }
  EXPECT_EQ(ReadIndex(f.dir).jobs.size(), 6u);
}

TEST(DatasetRun, RerunSkipsCompletedJobs) {
  Fixture f("run_resume");
  f.Run({0, 2});
  EXPECT_EQ(f.planned.size(), 3u);
  f.planned.clear();
  const RunSummary s = f.Run();  // the whole manifest: only shard 1/2's jobs are left
  EXPECT_EQ(s.skipped, 3u);
  EXPECT_EQ(s.done, 3u);
  std::vector<std::string> odd;
  for (const Job& j : f.jobs) {
    if (j.index % 2 == 1) odd.push_back(j.key);
  }
  EXPECT_EQ(f.planned, odd);
  f.planned.clear();
  EXPECT_EQ(f.Run().skipped, 6u);
  EXPECT_TRUE(f.planned.empty());
}

TEST(DatasetRun, AFailingJobIsRecordedAndTheRunGoesOn) {
  Fixture f("run_fail");
  f.fail = {f.jobs[1].key};
  const RunSummary s = f.Run();
  EXPECT_EQ(s.done, 5u);
  EXPECT_EQ(s.failed, 1u);
  const JobRecord r = ReadJobFile(JobFilePath(f.dir, f.jobs[1].key));
  EXPECT_EQ(r.status, JobStatus::kFailed);
  EXPECT_EQ(r.error, "bad mesh in " + f.jobs[1].key);
  EXPECT_EQ(r.grasps(), 0u);
  // A rerun plans the failed job again (and only it).
  f.fail.clear();
  f.planned.clear();
  const RunSummary again = f.Run();
  EXPECT_EQ(again.done, 1u);
  EXPECT_EQ(f.planned, std::vector<std::string>{f.jobs[1].key});
  EXPECT_EQ(ReadJobFile(JobFilePath(f.dir, f.jobs[1].key)).status, JobStatus::kDone);
}

TEST(DatasetRun, CorruptedFilesAndLeftoverTemporariesAreReplanned) {
  Fixture f("run_corrupt");
  f.Run();
  const std::string path = JobFilePath(f.dir, f.jobs[2].key);
  fs::resize_file(path, fs::file_size(path) / 3);
  const std::string temp = f.dir + "/jobs/" + TempPrefix(f.jobs[2].key + ".h5") + "99999";
  std::ofstream(temp) << "partial";
  f.planned.clear();
  EXPECT_EQ(f.Run().done, 1u);
  EXPECT_EQ(f.planned, std::vector<std::string>{f.jobs[2].key});
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_NO_THROW(ReadJobFile(path));
}

TEST(DatasetRun, ADirectoryOfAnotherManifestIsRefused) {
  Fixture f("run_other");
  const Manifest other = ParseManifestText(ManifestText(Obj("mug.obj"), Hand("parallel_jaw")), "other.json");
  try {
    PrepareDatasetDir(f.dir, other, ExpandJobs(other));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds the dataset of another manifest"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspq::dataset
