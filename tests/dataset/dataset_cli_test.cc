// `graspq dataset plan|status|merge|slurm` end to end on the bundled manifest (data/datasets/bundled_small.json).
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/cli_runner.h"
#include "graspq/dataset/job_file.h"
#include "graspq/dataset/jobs.h"
#include "graspq/dataset/run.h"
#include "scratch_dir.h"

namespace graspq::dataset {
namespace {

namespace fs = std::filesystem;
using graspq::testing::RunCli;

const std::string kManifest = GRASPQ_DATA_DIR "/datasets/bundled_small.json";

std::string Dir(const std::string& name) {
  const std::string d = test_support::ScratchDir() + name;
  fs::remove_all(d);
  return d;
}

void ExpectSameGrasps(const JobRecord& a, const JobRecord& b) {
  EXPECT_EQ(a.seed, b.seed) << a.key;
  EXPECT_EQ(a.transforms, b.transforms) << a.key;
  EXPECT_EQ(a.pregrasp_transforms, b.pregrasp_transforms) << a.key;
  EXPECT_EQ(a.joint_values, b.joint_values) << a.key;
  EXPECT_EQ(a.activation, b.activation) << a.key;
  EXPECT_EQ(a.score, b.score) << a.key;
  EXPECT_EQ(a.qualities, b.qualities) << a.key;
  EXPECT_EQ(a.contact_offsets, b.contact_offsets) << a.key;
  EXPECT_EQ(a.contact_points, b.contact_points) << a.key;
  EXPECT_EQ(a.contact_normals, b.contact_normals) << a.key;
  EXPECT_EQ(a.contact_links, b.contact_links) << a.key;
}

TEST(DatasetCli, ShardsOrderAndThreadsDoNotChangeTheGrasps) {
  const std::string whole = Dir("whole"), sharded = Dir("sharded");
  auto r = RunCli("dataset plan " + kManifest + " --out " + whole + " --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["done"], 6);
  for (const char* shard : {"2/3", "0/3", "1/3"}) {  // other order, other thread count
    r = RunCli("dataset plan " + kManifest + " --out " + sharded + " --shard " + shard + " --threads 2");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const Manifest m = ParseManifest(kManifest);
  std::size_t grasps = 0;
  for (const Job& j : ExpandJobs(m)) {
    const JobRecord a = ReadJobFile(JobFilePath(whole, j.key));
    const JobRecord b = ReadJobFile(JobFilePath(sharded, j.key));
    ExpectSameGrasps(a, b);
    EXPECT_EQ(b.shard, std::to_string(j.index % 3) + "/3");
    grasps += a.grasps();
  }
  EXPECT_GT(grasps, 0u);  // the comparison is not vacuous
  // A rerun is a no-op.
  r = RunCli("dataset plan " + kManifest + " --out " + whole);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["skipped"], 6);
}

TEST(DatasetCli, AJobEqualsGraspqPlanWithItsSeed) {
  // Independent path: `graspq plan` with the job's seed and the manifest's options gives the same grasps.
  const std::string dir = Dir("vs_plan");
  const Manifest m = ParseManifest(kManifest);
  const Job job = ExpandJobs(m)[0];  // sphere × parallel jaw
  auto r = RunCli("dataset plan " + kManifest + " --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const JobRecord rec = ReadJobFile(JobFilePath(dir, job.key));
  ASSERT_GT(rec.grasps(), 0u);
  r = RunCli("plan --hand " GRASPQ_DATA_DIR "/hands/parallel_jaw/parallel_jaw.urdf --object " GRASPQ_DATA_DIR
             "/objects/sphere_r40mm.obj --grasps 2 --samples 128 --time 3600 --no-approach --quiet --seed " +
             std::to_string(job.seed));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["grasps"].size(), rec.grasps());
  const std::size_t nq = rec.joint_names.size();
  for (std::size_t i = 0; i < rec.grasps(); ++i) {
    for (std::size_t k = 0; k < nq; ++k) {
      EXPECT_EQ(doc["grasps"][i]["q"][k].get<double>(), rec.joint_values.values[i * nq + k]);
    }
    EXPECT_EQ(doc["grasps"][i]["score"].get<double>(), rec.score[i]);
    EXPECT_EQ(doc["grasps"][i]["measures"]["Q_U"]["value"].get<double>(), rec.qualities[2].value[i]);  // Q_F, Q_S, Q_U
  }
}

// The sampler and closing options reach every job: a manifest that names them plans what `graspq plan` plans
// with the same flags and the job's seed.
TEST(DatasetCli, ManifestSamplerAndClosingOptionsReachTheJobs) {
  const std::string dir = Dir("sampler_options");
  const std::string path = test_support::ScratchDir() + "sampler_manifest.json";
  std::ofstream(path) << "{\"graspq_dataset\": 1, \"seed\": 3, \"objects\": [{\"path\": \"" GRASPQ_DATA_DIR
                         "/objects/cylinder_r30mm_h100mm.obj\"}], \"hands\": [{\"urdf\": \"" GRASPQ_DATA_DIR
                         "/hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf\"}], \"planner\": {\"samples\": 96, "
                         "\"grasps\": 2, \"approach\": false, \"refine\": false, \"opposition_ratio\": 1, "
                         "\"local_search\": 0.25, \"adaptive_closing\": \"block_link\", \"placement\": \"clearance\"}}";
  auto r = RunCli("dataset plan " + path + " --out " + dir + " --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Job job = ExpandJobs(ParseManifest(path))[0];
  const JobRecord rec = ReadJobFile(JobFilePath(dir, job.key));
  ASSERT_GT(rec.grasps(), 0u);
  r = RunCli("plan --hand " GRASPQ_DATA_DIR "/hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf --object " GRASPQ_DATA_DIR
             "/objects/cylinder_r30mm_h100mm.obj --grasps 2 --samples 96 --time 3600 --no-approach --no-refine --quiet "
             "--opposition-ratio 1 --local-search 0.25 --seed " + std::to_string(job.seed));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["grasps"].size(), rec.grasps());
  for (std::size_t i = 0; i < rec.grasps(); ++i) EXPECT_EQ(doc["grasps"][i]["score"].get<double>(), rec.score[i]);
  // The independent sampler plans other grasps: the options are not ignored.
  r = RunCli("plan --hand " GRASPQ_DATA_DIR "/hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf --object " GRASPQ_DATA_DIR
             "/objects/cylinder_r30mm_h100mm.obj --grasps 2 --samples 96 --time 3600 --no-approach --no-refine --quiet "
             "--opposition-ratio 0 --local-search 0 --seed " + std::to_string(job.seed));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(nlohmann::json::parse(r.out)["grasps"], doc["grasps"]);
}

TEST(DatasetCli, BadInputIsRefusedBeforeAnyWork) {
  const std::string dir = Dir("bad");
  const struct {
    std::string args, expected;
  } cases[] = {
      {"dataset plan " + kManifest + " --out " + dir + " --shard 5/4", "--shard"},
      {"dataset plan " + kManifest + " --out " + dir + " --shard x", "--shard"},
      {"dataset plan /nonexistent.json --out " + dir, "/nonexistent.json: cannot read the manifest"},
      {"dataset slurm " + kManifest + " --out " + dir + " --tasks 0", "--tasks"},
  };
  for (const auto& c : cases) {
    const auto r = RunCli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir)) << c.args;  // nothing created
  }
  // Unknown and refused planner keys, bad values: named, nothing created.
  for (const auto& [planner, expected] : std::vector<std::pair<std::string, std::string>>{
           {"{\"sample\": 3}", "planner.sample: unknown key"},
           {"{\"seed\": 3}", "planner.seed: not a manifest option"},
           {"{\"grasps\": \"two\"}", "planner.grasps: expected an integer"},
           {"{\"local_search\": 1}", "planner: local_search.ratio must be in [0, 1)"},
           {"{\"placement\": \"sideways\"}", "planner: "},
           {"{\"objective\": \"best\"}", "planner: "}}) {
    const std::string path = test_support::ScratchDir() + "bad_planner.json";
    std::ofstream(path) << "{\"graspq_dataset\": 1, \"seed\": 1, \"objects\": [{\"path\": \"" GRASPQ_DATA_DIR
                           "/objects/mug.obj\"}], \"hands\": [{\"urdf\": \"" GRASPQ_DATA_DIR
                           "/hands/parallel_jaw/parallel_jaw.urdf\"}], \"planner\": "
                        << planner << "}";
    const auto r = RunCli("dataset plan " + path + " --out " + dir);
    EXPECT_EQ(r.exit_code, 2) << planner << "\n" << r.err;
    EXPECT_NE(r.err.find("bad_planner.json: " + expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << planner;
  }
}

TEST(DatasetCli, FailedJobStatusResubmitAndMerge) {
  const std::string dir = Dir("fail");
  auto r = RunCli("dataset plan " + kManifest + " --out " + dir + " --shard 0/2 --test-fail-job sphere_r40mm__parallel_jaw");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("sphere_r40mm__parallel_jaw failed, 0 grasp(s)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("injected failure of job sphere_r40mm__parallel_jaw"), std::string::npos) << r.err;
  r = RunCli("dataset status " + dir);
  EXPECT_EQ(r.exit_code, 3);
  auto s = nlohmann::json::parse(r.out);
  EXPECT_EQ(s["done"], 2);
  EXPECT_EQ(s["failed"], 1);
  EXPECT_EQ(s["missing"], 3);
  EXPECT_EQ(s["tasks"], 2);
  EXPECT_EQ(s["resubmit_array_indices"], nlohmann::json::array({0, 1}));
  r = RunCli("dataset status " + dir + " --format table");
  EXPECT_NE(r.out.find("resubmit: sbatch --array=0,1"), std::string::npos) << r.out;
  r = RunCli("dataset merge " + dir + " --out " + dir + "/all.h5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("job 'sphere_r40mm__parallel_jaw' (index 0) is failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("job 'sphere_r40mm__adaptive_gripper_3f' (index 1) is missing"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/all.h5"));
  // Resubmit both shards: the failed job runs again, the done ones are skipped.
  for (const char* shard : {"0/2", "1/2"}) {
    r = RunCli("dataset plan " + kManifest + " --out " + dir + " --shard " + shard);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  r = RunCli("dataset status " + dir);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  r = RunCli("dataset merge " + dir + " --out " + dir + "/all.h5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["jobs"], 6);
}

TEST(DatasetCli, SlurmScript) {
  const std::string dir = Dir("slurm");
  const auto r = RunCli("dataset slurm " + kManifest + " --out " + dir + " --tasks 4 --cpus 2 --time 01:00:00 --mem 2G");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string script = nlohmann::json::parse(r.out)["script"];
  std::ifstream in(script);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* line : {"#!/bin/bash\n", "#SBATCH --array=0-3\n", "#SBATCH --cpus-per-task=2\n",
                           "#SBATCH --time=01:00:00\n", "#SBATCH --mem=2G\n", "#SBATCH --requeue\n",
                           " dataset plan ", "--shard \"${SLURM_ARRAY_TASK_ID}/4\"", "#SBATCH --job-name=graspq-bundled-small\n"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  }
  EXPECT_TRUE(fs::exists(dir + "/dataset.json"));
  const auto bad = RunCli("dataset slurm " + kManifest + " --out " + dir + " --tasks 2 --partition 'a b'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--partition: 'a b' is not a single Slurm value"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace graspq::dataset
