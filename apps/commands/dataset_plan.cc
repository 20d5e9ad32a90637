// `graspq dataset plan MANIFEST --out DIR [--shard I/N] [--threads n]`: the manifest is read and checked in
// full (objects, hands, planner options, shard) before any job runs; then dataset::RunDataset plans the
// shard's jobs, one HDF5 file each. One line per job on stderr, a JSON summary on stdout; exit 3 when a job
// failed (it is recorded as such; rerunning plans it again), 2 on bad input.
#include <chrono>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "commands/dataset_commands.h"
#include "commands/dataset_record.h"
#include "commands/dataset_request.h"
#include "commands/hand_options.h"
#include "commands/object_options.h"
#include "graspq/common/error.h"
#include "graspq/common/version.h"
#include "graspq/dataset/jobs.h"
#include "graspq/dataset/run.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/planner/planner.h"
#include "io/reproducer.h"
#include "io/cli_checks.h"

namespace graspq::app {
namespace {

struct DatasetPlanArgs {
  std::string manifest;
  std::string out;
  std::string shard = "0/1";
  int threads = 1;
  std::string test_fail_job;  // hidden: this job throws (tests of the failure handling)
  double test_delay = 0;      // hidden: seconds to sleep at the end of each job (tests that kill a run mid-job)
};

dataset::JobRecord PlanJob(const dataset::Manifest& m, const dataset::Job& job, const PlanRequest& base,
                           const DatasetPlanArgs& a) {
  GRASPQ_THROW_UNLESS(job.key != a.test_fail_job, "injected failure of job ", job.key);
  const dataset::ObjectEntry& o = m.objects[job.object];
  const dataset::HandEntry& h = m.hands[job.hand];
  const kinematics::HandModel hand = kinematics::LoadHand(h.urdf, HandLoadOptions(h.sidecar, {}));
  const HandScale hand_scale = ComputeHandScale(hand);
  const ObjectLoadArgs load{o.repair, o.size};
  const objects::ObjectModel object = LoadObjectWithOptions(o.path, load, o.scale, &hand_scale, m.file + ": " + o.where);
  PlanRequest request = base;
  request.seed = job.seed;
  request.threads = a.threads;
  const planner::PlanningScene scene = MakePlanningScene(object, request);
  const planner::PlannerOptions options = MakePlannerOptions(request);
  const planner::PlanResult result = planner::PlanGrasps(hand, object, scene, options);
  dataset::JobRecord record = MakeJobRecord({hand, object, scene, options, result, h.urdf_as_written, o.path_as_written}, o, h);
  if (a.test_delay > 0) std::this_thread::sleep_for(std::chrono::duration<double>(a.test_delay));
  return record;
}

}  // namespace

void AddDatasetPlanCommand(CLI::App& dataset, CommandAction* selected) {
  auto* cmd = dataset.add_subcommand(
      "plan", "Plan every (object, hand) job of a manifest (or of one shard) into DIR/jobs/<key>.h5; skips done jobs");
  auto a = std::make_shared<DatasetPlanArgs>();
  cmd->add_option("manifest", a->manifest, "Dataset manifest (JSON, docs/formats/dataset.md)")->required();
  cmd->add_option("--out", a->out, "Dataset directory (created; job files in DIR/jobs/)")->required();
  cmd->add_option("--shard", a->shard,
                  "Run only shard I of N (0-based: jobs whose index mod N = I), e.g. $SLURM_ARRAY_TASK_ID/N");
  cmd->add_option("--threads", a->threads, "Planner worker threads per job (0 = all cores; results do not depend on it)")
      ->check(app::NonNegative());
  cmd->add_option("--test-fail-job", a->test_fail_job, "Fault injection for tests: this job throws")->group("");
  cmd->add_option("--test-delay", a->test_delay, "For tests: seconds to sleep at the end of each job")->group("");
  cmd->callback([selected, a]() {
    *selected = [a](const CommandContext& ctx) -> int {
      // Everything is checked before the first job runs.
      const experiments::ShardSpec shard = experiments::ParseShard(a->shard, "--shard");
      const dataset::Manifest manifest = dataset::ParseManifest(a->manifest);
      const std::vector<dataset::Job> jobs = dataset::ExpandJobs(manifest);
      const PlanRequest request =
          PlanRequestFromManifest(nlohmann::json::parse(manifest.planner_json), manifest.file + ": planner");
      dataset::PrepareDatasetDir(a->out, manifest, jobs);

      dataset::RunOptions options;
      options.out_dir = a->out;
      options.shard = shard;
      options.graspq_version = kVersion;
      const std::size_t shard_jobs = dataset::ShardJobs(jobs, shard).size();
      std::size_t seen = 0;
      auto on_event = [&](const dataset::JobEvent& e) {
        ++seen;
        *ctx.err << "graspq dataset plan: [" << seen << "/" << shard_jobs << "] " << e.job->key << " " << e.outcome;
        if (e.outcome != "skipped") *ctx.err << ", " << e.grasps << " grasp(s), " << e.seconds << " s";
        if (!e.error.empty()) *ctx.err << ": " << e.error;
        *ctx.err << "\n" << std::flush;
      };
      const dataset::RunSummary s = dataset::RunDataset(
          manifest, jobs, options, [&](const dataset::Job& job) { return PlanJob(manifest, job, request, *a); },
          on_event);
      const nlohmann::json doc = {{"manifest", manifest.file},
                                  {"manifest_id", dataset::ManifestId(manifest, jobs)},
                                  {"out", a->out},
                                  {"shard", shard.ToString()},
                                  {"jobs", s.jobs},
                                  {"skipped", s.skipped},
                                  {"done", s.done},
                                  {"failed", s.failed},
                                  {"grasps", s.grasps},
                                  {"seconds", s.seconds}};
      *ctx.out << doc.dump(2) << "\n";
      return s.failed > 0 ? kExitCompletedWithFailures : 0;
    };
  });
}

}  // namespace graspq::app
