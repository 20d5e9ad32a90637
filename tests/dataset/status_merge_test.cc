// graspq/dataset/status.h and merge.h: every job's state, stray files, the resubmit list, and a merge that
// refuses gaps, duplicates, corrupted files and files of another manifest, naming them.
#include <filesystem>

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "graspq/dataset/job_file.h"
#include "graspq/dataset/merge.h"
#include "graspq/dataset/run.h"
#include "graspq/dataset/status.h"
#include "test_util.h"

namespace graspq::dataset {
namespace {

namespace fs = std::filesystem;
using testing::Hand;
using testing::ManifestText;
using testing::Obj;
using testing::SyntheticRecord;

struct Dataset {
  Manifest manifest = ParseManifestText(ManifestText(Obj("mug.obj") + "," + Obj("banana.obj"),
                                                     Hand("parallel_jaw") + "," + Hand("barrett_like")),
                                        "m.json");
  std::vector<Job> jobs = ExpandJobs(manifest);
  std::string dir;
  explicit Dataset(const std::string& name, experiments::ShardSpec shard = {}, const std::string& fail = "")
      : dir(test_support::ScratchDir() + name) {
    fs::remove_all(dir);
    PrepareDatasetDir(dir, manifest, jobs);
    RunOptions o;
    o.out_dir = dir;
    o.shard = shard;
    RunDataset(manifest, jobs, o, [&](const Job& j) {
      if (j.key == fail) throw InputError("boom");
      return SyntheticRecord(j.index + 1, static_cast<double>(j.index));
    });
  }
  std::string File(std::size_t i) const { return JobFilePath(dir, jobs[i].key); }
};

std::string MergeError(const std::string& dir, MergeOptions options = {}) {
  try {
    MergeDataset(dir, dir + "/merged.h5", options);
  } catch (const InputError& e) {
    EXPECT_FALSE(fs::exists(dir + "/merged.h5"));
    return e.what();
  }
  return "(merged)";
}

TEST(DatasetStatus, CompleteDataset) {
  Dataset d("st_complete", {0, 1});
  const DatasetStatus s = ScanDataset(d.dir);
  EXPECT_TRUE(s.Complete());
  EXPECT_EQ(s.done, 4u);
  EXPECT_EQ(s.grasps, 1u + 2 + 3 + 4);
  EXPECT_EQ(s.tasks, 1u);
  EXPECT_TRUE(s.resubmit.empty());
}

TEST(DatasetStatus, MissingShardsGiveTheArrayIndicesToResubmit) {
  Dataset d("st_missing", {1, 3});  // jobs 1 only (indices 0..3, shard 1/3)
  const DatasetStatus s = ScanDataset(d.dir);
  EXPECT_EQ(s.done, 1u);
  EXPECT_EQ(s.missing, 3u);
  EXPECT_EQ(s.tasks, 3u);  // from the files' shard attribute
  EXPECT_EQ(s.resubmit, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(ScanDataset(d.dir, 2).resubmit, (std::vector<std::size_t>{0, 1}));  // jobs 0, 2, 3 with N = 2
  const std::string error = MergeError(d.dir);
  EXPECT_NE(error.find("3 problem(s)"), std::string::npos) << error;
  EXPECT_NE(error.find("job '" + d.jobs[0].key + "' (index 0) is missing: no file " + d.File(0)), std::string::npos)
      << error;
}

TEST(DatasetStatus, FailedJobsBlockTheMergeUnlessAllowed) {
  Dataset d("st_failed", {0, 1}, "mug__barrett_like");
  const DatasetStatus s = ScanDataset(d.dir);
  EXPECT_EQ(s.failed, 1u);
  EXPECT_EQ(s.jobs[1].detail, "boom");
  EXPECT_NE(MergeError(d.dir).find("job 'mug__barrett_like' (index 1) is failed: boom"), std::string::npos);
  MergeOptions allow;
  allow.allow_failed = true;
  EXPECT_EQ(MergeError(d.dir, allow), "(merged)");
  EXPECT_EQ(ReadMergedJob(d.dir + "/merged.h5", "mug__barrett_like").status, JobStatus::kFailed);
}

TEST(DatasetStatus, CorruptedDuplicateAndForeignFilesAreNamed) {
  Dataset d("st_problems");
  fs::resize_file(d.File(3), fs::file_size(d.File(3)) / 2);                 // corrupted
  fs::copy_file(d.File(0), d.dir + "/jobs/copy of job 0.h5");               // duplicate
  JobRecord other = SyntheticRecord(1);                                     // another manifest's file
  other.manifest_id = "ffffffffffffffff";
  other.key = "teapot__hand";
  WriteJobFile(d.dir + "/jobs/teapot__hand.h5", other);
  other.key = d.jobs[2].key;                                                // another manifest's, under a job's name
  WriteJobFile(d.File(2), other);
  const DatasetStatus s = ScanDataset(d.dir);
  EXPECT_EQ(s.jobs[3].state, "corrupted");
  EXPECT_EQ(s.jobs[2].state, "foreign");
  EXPECT_EQ(s.strays.size(), 2u);
  EXPECT_FALSE(s.Complete());
  const std::string error = MergeError(d.dir);
  EXPECT_NE(error.find("4 problem(s)"), std::string::npos) << error;
  EXPECT_NE(error.find("job '" + d.jobs[3].key + "' (index 3) is corrupted: " + d.File(3)), std::string::npos) << error;
  EXPECT_NE(error.find("is foreign: written for manifest ffffffffffffffff"), std::string::npos) << error;
  EXPECT_NE(error.find("copy of job 0.h5: duplicate of job '" + d.jobs[0].key + "'"), std::string::npos) << error;
  EXPECT_NE(error.find("teapot__hand.h5: a job file of another manifest (id ffffffffffffffff"), std::string::npos)
      << error;
}

TEST(DatasetMerge, CopiesEveryJobUnchanged) {
  Dataset d("mg_ok");
  const MergeSummary m = MergeDataset(d.dir, d.dir + "/merged.h5");
  EXPECT_EQ(m.jobs, 4u);
  EXPECT_EQ(m.grasps, 10u);
  for (std::size_t i = 0; i < d.jobs.size(); ++i) {
    const JobRecord a = ReadJobFile(d.File(i));
    const JobRecord b = ReadMergedJob(d.dir + "/merged.h5", d.jobs[i].key);
    EXPECT_EQ(a.transforms, b.transforms);
    EXPECT_EQ(a.qualities, b.qualities);
    EXPECT_EQ(a.contact_points, b.contact_points);
    EXPECT_EQ(a.key, b.key);
  }
  EXPECT_THROW(ReadMergedJob(d.dir + "/merged.h5", "nope"), InputError);
}

TEST(DatasetStatus, NotADatasetDirectory) {
  try {
    ScanDataset(test_support::ScratchDir() + "nothing_here");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a dataset directory"), std::string::npos);
  }
}

}  // namespace
}  // namespace graspq::dataset
