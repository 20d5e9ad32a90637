// graspq/dataset/jobs.h: job order and keys, seeds independent of order and sharding, shards partition the
// jobs, the manifest identity.
#include "graspq/dataset/jobs.h"

#include <set>

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "test_util.h"

namespace graspq::dataset {
namespace {

using testing::Hand;
using testing::ManifestText;
using testing::Obj;

Manifest Parse(const std::string& text) { return ParseManifestText(text, "m.json"); }

TEST(DatasetJobs, Fnv1aMatchesThePublishedTestVectors) {
  // FNV-1a 64 test vectors (Fowler, Noll, Vo; draft-eastlake-fnv).
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(DatasetJobs, ObjectMajorOrderAndKeys) {
  const Manifest m = Parse(ManifestText(Obj("mug.obj") + "," + Obj("banana.obj"), Hand("parallel_jaw") + "," +
                                                                                     Hand("barrett_like")));
  const std::vector<Job> jobs = ExpandJobs(m);
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_EQ(jobs[0].key, "mug__parallel_jaw");
  EXPECT_EQ(jobs[1].key, "mug__barrett_like");
  EXPECT_EQ(jobs[2].key, "banana__parallel_jaw");
  EXPECT_EQ(jobs[3].key, "banana__barrett_like");
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(jobs[i].index, i);
    EXPECT_EQ(jobs[i].seed, DeriveJobSeed(5, jobs[i].key));
  }
}

TEST(DatasetJobs, SeedDependsOnTheKeyAndDatasetSeedOnly) {
  const std::string hands = Hand("parallel_jaw") + "," + Hand("barrett_like");
  const auto a = ExpandJobs(Parse(ManifestText(Obj("mug.obj") + "," + Obj("banana.obj"), hands)));
  const auto b = ExpandJobs(Parse(ManifestText(Obj("banana.obj") + "," + Obj("mug.obj") + "," + Obj("bottle.obj"), hands)));
  for (const Job& ja : a) {
    bool found = false;
    for (const Job& jb : b) {
      if (jb.key == ja.key) {
        found = true;
        EXPECT_EQ(jb.seed, ja.seed) << ja.key;       // other order, other jobs: same seed
        EXPECT_NE(jb.index, ja.index) << ja.key;
      }
    }
    EXPECT_TRUE(found) << ja.key;
  }
  std::set<std::uint64_t> seeds;
  for (const Job& j : b) seeds.insert(j.seed);
  EXPECT_EQ(seeds.size(), b.size());  // distinct keys, distinct seeds (here)
  EXPECT_NE(DeriveJobSeed(5, "mug__parallel_jaw"), DeriveJobSeed(6, "mug__parallel_jaw"));
}

TEST(DatasetJobs, ShardsPartitionTheJobs) {
  const auto jobs = ExpandJobs(Parse(ManifestText(Obj("mug.obj") + "," + Obj("banana.obj") + "," + Obj("bottle.obj"),
                                                  Hand("parallel_jaw") + "," + Hand("barrett_like"))));
  for (std::size_t n = 1; n <= 8; ++n) {
    std::multiset<std::string> seen;
    for (std::size_t i = 0; i < n; ++i) {
      for (const Job& j : ShardJobs(jobs, {i, n})) {
        EXPECT_EQ(j.index % n, i);
        seen.insert(j.key);
      }
    }
    EXPECT_EQ(seen.size(), jobs.size()) << n;
    for (const Job& j : jobs) EXPECT_EQ(seen.count(j.key), 1u) << n << " " << j.key;
  }
}

TEST(DatasetJobs, KeyCollisionThroughTheSeparatorIsADuplicateJob) {
  const std::string objects = "{\"path\": \"" GRASPQ_DATA_DIR "/objects/mug.obj\", \"name\": \"a__b\"}," +
                              std::string("{\"path\": \"" GRASPQ_DATA_DIR "/objects/banana.obj\", \"name\": \"a\"}");
  const std::string hands = "{\"urdf\": \"" GRASPQ_DATA_DIR "/hands/parallel_jaw/parallel_jaw.urdf\", \"name\": \"c\"}," +
                            std::string("{\"urdf\": \"" GRASPQ_DATA_DIR "/hands/barrett_like/barrett_like.urdf\", \"name\": \"b__c\"}");
  try {
    ExpandJobs(Parse(ManifestText(objects, hands)));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate job 'a__b__c': objects[0] × hands[0] and objects[1] × hands[1]"),
              std::string::npos)
        << e.what();
  }
}

TEST(DatasetJobs, ManifestIdTracksWhatTheResultsDependOn) {
  const std::string objects = Obj("mug.obj"), hands = Hand("parallel_jaw");
  const auto id = [](const std::string& text) {
    const Manifest m = ParseManifestText(text, "m.json");
    return ManifestId(m, ExpandJobs(m));
  };
  const std::string base = id(ManifestText(objects, hands));
  EXPECT_EQ(base.size(), 16u);
  EXPECT_EQ(id(ManifestText(objects, hands)), base);
  EXPECT_EQ(id(ManifestText(objects, hands, ", \"name\": \"renamed\"")), base);  // free text only
  EXPECT_NE(id(ManifestText(objects, hands, ", \"planner\": {\"samples\": 10}")), base);
  EXPECT_NE(id(ManifestText(objects + "," + Obj("banana.obj"), hands)), base);
  std::string reseeded = ManifestText(objects, hands);
  reseeded.replace(reseeded.find("\"seed\": 5"), 9, "\"seed\": 6");
  EXPECT_NE(id(reseeded), base);
  EXPECT_NE(id(ManifestText("{\"path\": \"" GRASPQ_DATA_DIR "/objects/mug.obj\", \"scale\": 0.5}", hands)), base);
  // Same manifest read from another directory: the same id (paths as written).
  const Manifest elsewhere = ParseManifestText(ManifestText(objects, hands), "/tmp/other/m.json");
  EXPECT_EQ(ManifestId(elsewhere, ExpandJobs(elsewhere)), base);
}

}  // namespace
}  // namespace graspq::dataset
