// graspq/dataset/job_file.h: round trips, atomic writes, corrupted files named.
#include "graspq/dataset/job_file.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "test_util.h"

namespace graspq::dataset {
namespace {

namespace fs = std::filesystem;
using testing::SyntheticRecord;

void ExpectSameRecord(const JobRecord& a, const JobRecord& b) {
  EXPECT_EQ(a.manifest_id, b.manifest_id);
  EXPECT_EQ(a.key, b.key);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.error, b.error);
  EXPECT_EQ(a.object_pose, b.object_pose);
  EXPECT_EQ(a.joint_names, b.joint_names);
  EXPECT_EQ(a.activation_labels, b.activation_labels);
  EXPECT_EQ(a.transforms, b.transforms);
  EXPECT_EQ(a.pregrasp_transforms, b.pregrasp_transforms);
  EXPECT_EQ(a.joint_values, b.joint_values);
  EXPECT_EQ(a.activation, b.activation);
  EXPECT_EQ(a.score, b.score);
  EXPECT_EQ(a.force_closure, b.force_closure);
  EXPECT_EQ(a.qualities, b.qualities);
  EXPECT_EQ(a.contact_offsets, b.contact_offsets);
  EXPECT_EQ(a.contact_points, b.contact_points);
  EXPECT_EQ(a.contact_normals, b.contact_normals);
  EXPECT_EQ(a.contact_links, b.contact_links);
  EXPECT_EQ(a.contact_max_force, b.contact_max_force);
  EXPECT_EQ(a.options_json, b.options_json);
  EXPECT_EQ(a.summary_json, b.summary_json);
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadJobFile(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DatasetJobFile, RoundTripIsExact) {
  for (std::size_t n : {0u, 1u, 3u}) {
    JobRecord r = SyntheticRecord(n, 0.1);
    r.seed = 0xfedcba9876543210ULL;  // needs all 64 bits
    r.seconds = 1.5;
    r.shard = "2/4";
    const std::string path = test_support::ScratchDir() + "rt" + std::to_string(n) + ".h5";
    WriteJobFile(path, r);
    const JobRecord back = ReadJobFile(path);
    ExpectSameRecord(r, back);
    EXPECT_EQ(back.grasps(), n);
    EXPECT_EQ(back.seconds, 1.5);
    EXPECT_EQ(back.shard, "2/4");
  }
}

TEST(DatasetJobFile, WriteLeavesNoTemporaryAndFailsCleanly) {
  const std::string dir = test_support::ScratchDir() + "atomic/";
  fs::create_directories(dir);
  WriteJobFile(dir + "a.h5", SyntheticRecord(2));
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename(), "a.h5");
  EXPECT_THROW(WriteJobFile(dir + "no/such/dir/b.h5", SyntheticRecord(1)), InputError);
  JobRecord bad = SyntheticRecord(2);
  bad.score.pop_back();  // inconsistent: refused before anything is written
  EXPECT_THROW(WriteJobFile(dir + "c.h5", bad), InternalError);
  EXPECT_FALSE(fs::exists(dir + "c.h5"));
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename(), "a.h5");
}

TEST(DatasetJobFile, CorruptedFilesAreNamed) {
  const std::string dir = test_support::ScratchDir();
  const std::string good = dir + "good.h5";
  WriteJobFile(good, SyntheticRecord(3));
  const auto size = fs::file_size(good);
  // Truncated (a copy cut in half), garbage, empty, missing.
  fs::copy_file(good, dir + "half.h5", fs::copy_options::overwrite_existing);
  fs::resize_file(dir + "half.h5", size / 2);
  std::ofstream(dir + "garbage.h5") << "not hdf5 at all";
  std::ofstream(dir + "empty.h5");
  for (const std::string name : {"half.h5", "garbage.h5", "empty.h5", "missing.h5"}) {
    const std::string error = ErrorOf(dir + name);
    EXPECT_EQ(error.rfind(dir + name + ":", 0), 0u) << error;
  }
  EXPECT_EQ(ErrorOf(dir + "missing.h5"), dir + "missing.h5: no such file");
  EXPECT_NE(ErrorOf(dir + "half.h5").find("corrupted or truncated"), std::string::npos);
}

}  // namespace
}  // namespace graspq::dataset
