// `graspq dataset plan` over a manifest vs a loop of `graspq plan` processes over the same jobs (same seeds,
// options and threads): the dataset's overhead (manifest, one HDF5 file per job, resume checks) against
// what a user's own scheduling script would do. Both run the graspq binary as subprocesses, one thread per
// job. Counters: grasps per second (one core), and in BM_DatasetPlan `overhead` = its time / the loop's
// time measured just before it in the same run (so run both rows: the default filter does).
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "graspq/dataset/job_file.h"
#include "graspq/dataset/jobs.h"
#include "graspq/dataset/run.h"

namespace {

namespace fs = std::filesystem;
using namespace graspq::dataset;

const std::string kManifest = GRASPQ_DATA_DIR "/datasets/bundled_small.json";
double g_loop_seconds = 0;  // mean wall time of a BM_PlanLoop iteration, for the ratio

std::string Scratch() {
  const std::string d = (fs::temp_directory_path() / ("graspq_bench_dataset_" + std::to_string(::getpid()))).string();
  fs::create_directories(d);
  return d;
}

void Run(const std::string& cmd) {
  if (std::system((cmd + " >/dev/null 2>&1").c_str()) != 0) throw std::runtime_error("failed: " + cmd);
}

// The `graspq plan` command line of a job: the bundled manifest's options ({"grasps": 2, "samples": 128,
// "approach": false}, dataset time budget 3600 s) and the job's seed.
std::string PlanCommand(const Manifest& m, const Job& j, const std::string& out) {
  const ObjectEntry& o = m.objects[j.object];
  const HandEntry& h = m.hands[j.hand];
  std::string cmd = std::string(GRASPQ_CLI) + " plan --hand " + h.urdf + " --object " + o.path +
                    " --objective qu --grasps 2 --samples 128 --time 3600 --no-approach --quiet --threads 1 --seed " +
                    std::to_string(j.seed) + " --out " + out;
  if (!h.sidecar.empty()) cmd += " --sidecar " + h.sidecar;
  return cmd;
}

void BM_PlanLoop(benchmark::State& state) {
  const Manifest m = ParseManifest(kManifest);
  const std::vector<Job> jobs = ExpandJobs(m);
  const std::string dir = Scratch();
  double total = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const Job& j : jobs) Run(PlanCommand(m, j, dir + "/" + j.key + ".json"));
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  g_loop_seconds = total / static_cast<double>(state.iterations());
  state.counters["jobs"] = static_cast<double>(jobs.size());
  fs::remove_all(dir);
}

void BM_DatasetPlan(benchmark::State& state) {
  const Manifest m = ParseManifest(kManifest);
  const std::vector<Job> jobs = ExpandJobs(m);
  const std::string dir = Scratch();
  std::size_t grasps = 0;
  double seconds = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(dir + "/ds");
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    Run(std::string(GRASPQ_CLI) + " dataset plan " + kManifest + " --out " + dir + "/ds --threads 1");
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.PauseTiming();
    grasps = 0;
    for (const Job& j : jobs) grasps += ReadJobFile(JobFilePath(dir + "/ds", j.key)).grasps();
    state.ResumeTiming();
  }
  state.counters["jobs"] = static_cast<double>(jobs.size());
  state.counters["grasps"] = static_cast<double>(grasps);
  seconds /= static_cast<double>(state.iterations());
  state.counters["grasps_per_s_core"] = seconds > 0 ? static_cast<double>(grasps) / seconds : 0;
  if (g_loop_seconds > 0) {
    state.counters["loop_grasps_per_s_core"] = static_cast<double>(grasps) / g_loop_seconds;
    state.counters["overhead"] = seconds / g_loop_seconds;
  }
  fs::remove_all(dir);
}

BENCHMARK(BM_PlanLoop)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_DatasetPlan)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
