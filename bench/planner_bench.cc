// Planner benchmarks: candidates evaluated per second (closing with FCL, kinematics, quality) vs mesh size
// and hand, with the split of the time between the three; thread scaling of a whole PlanGrasps run; the
// planner's yield (distinct force-closure grasps per second) on real meshes, per hand, sampler and thread
// count (BM_PlanYield), and the best Q_U at a fixed time budget (BM_PlanTimeBudget).
//
//   build/bench/bench_planner                          # everything
//   build/bench/bench_planner --benchmark_filter=Evaluate
//   build/bench/bench_planner --benchmark_filter=PlanYield
//   GRASPQ_BENCH_PLAN_SAMPLES=1000 build/bench/bench_planner --benchmark_filter=PlanYield   # longer runs
//   GRASPQ_BENCH_PLAN_TIME=10 build/bench/bench_planner --benchmark_filter=PlanTimeBudget  # issue 17's 10 s
//
// Counters: candidates/s (wall), closing/kinematics/quality = fractions of the evaluation time spent in
// FCL + surface queries, FK + Jacobians + grasp model, and the objective (Q_U with early rejection).
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "graspq/kinematics/urdf_loader.h"
#include "graspq/objects/object_model.h"
#include "graspq/objects/primitives.h"
#include "graspq/planner/planner.h"

namespace {

using namespace graspq;

const kinematics::HandModel& Hand(int fingers) {
  static std::map<int, std::unique_ptr<kinematics::HandModel>> cache;
  auto& h = cache[fingers];
  if (!h) {
    const std::string name = fingers == 2 ? "parallel_jaw" : fingers == 3 ? "adaptive_gripper_3f" : "anthropomorphic20";
    h = std::make_unique<kinematics::HandModel>(
        kinematics::LoadHand(std::string(GRASPQ_DATA_DIR) + "/hands/" + name + "/" + name + ".urdf"));
  }
  return *h;
}

/// A sphere of radius 4 cm with about `triangles` triangles (a UV sphere of n segments has n² triangles).
const objects::ObjectModel& Sphere(int triangles) {
  static std::map<int, std::unique_ptr<objects::ObjectModel>> cache;
  auto& o = cache[triangles];
  if (!o) {
    objects::PrimitiveOptions options;
    options.segments = static_cast<int>(std::lround(std::sqrt(static_cast<double>(triangles))));
    o = std::make_unique<objects::ObjectModel>(objects::MakeSphere(0.04, options));
  }
  return *o;
}

// Args: {triangles, fingers}. Evaluates the run's first 64 candidates (the same every iteration).
void BM_EvaluateCandidates(benchmark::State& state) {
  const auto& object = Sphere(static_cast<int>(state.range(0)));
  const auto& hand = Hand(static_cast<int>(state.range(1)));
  planner::PlannerOptions options;
  const planner::PlanningScene scene = planner::ObjectOnTable(object, 0.0);
  const planner::PlanningContext ctx(hand, object, scene, options);
  std::vector<planner::GraspSample> samples;
  for (std::uint64_t i = 0; i < 64; ++i) samples.push_back(ctx.Sample(i));
  planner::PhaseTimes times;
  std::int64_t candidates = 0, closed = 0, checks = 0;
  for (auto _ : state) {
    for (const auto& s : samples) {
      const planner::CandidateEvaluation e = ctx.Evaluate(s);
      benchmark::DoNotOptimize(e.value.score);
      times += e.times;
      ++candidates;
      closed += e.closing.contacts.empty() ? 0 : 1;
      checks += e.closing.stats.collision_checks;
    }
  }
  const double total = times.closing + times.kinematics + times.quality;
  state.counters["candidates/s"] = benchmark::Counter(static_cast<double>(candidates), benchmark::Counter::kIsRate);
  state.counters["triangles"] = static_cast<double>(object.triangle_count());
  state.counters["closing"] = total > 0 ? times.closing / total : 0;
  state.counters["kinematics"] = total > 0 ? times.kinematics / total : 0;
  state.counters["quality"] = total > 0 ? times.quality / total : 0;
  state.counters["touching"] = static_cast<double>(closed) / static_cast<double>(candidates);
  state.counters["fcl_checks/cand"] = static_cast<double>(checks) / static_cast<double>(candidates);
}
BENCHMARK(BM_EvaluateCandidates)
    ->ArgsProduct({{1000, 10000, 100000}, {2, 3, 5}})
    ->ArgNames({"triangles", "fingers"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

// Args: {threads}. A whole sampling phase (256 candidates of the 3-finger gripper on a 10k-triangle
// sphere, no refinement, no approach check); candidates/s is PlanGrasps' own evaluations per second.
void BM_PlanThreads(benchmark::State& state) {
  const auto& object = Sphere(10000);
  const auto& hand = Hand(3);
  planner::PlannerOptions options;
  options.max_samples = 256;
  options.time_limit = 600;
  options.threads = static_cast<int>(state.range(0));
  options.refinement.enabled = false;
  options.approach.enabled = false;
  const planner::PlanningScene scene = planner::ObjectOnTable(object, 0.0);
  double rate = 0;
  int runs = 0;
  for (auto _ : state) {
    const planner::PlanResult r = planner::PlanGrasps(hand, object, scene, options);
    benchmark::DoNotOptimize(r.grasps.size());
    rate += r.summary.evaluations_per_second;
    ++runs;
  }
  state.counters["candidates/s"] = rate / runs;
}
BENCHMARK(BM_PlanThreads)->Arg(1)->Arg(2)->ArgNames({"threads"})->Unit(benchmark::kMillisecond)->UseRealTime();

// ---- Yield on real meshes ----

const char* const kYieldHands[] = {"adaptive_gripper_3f", "barrett_like", "anthropomorphic20"};

const kinematics::HandModel& NamedHand(int index) {
  static std::map<int, std::unique_ptr<kinematics::HandModel>> cache;
  auto& h = cache[index];
  if (!h) {
    const std::string name = kYieldHands[index];
    h = std::make_unique<kinematics::HandModel>(
        kinematics::LoadHand(std::string(GRASPQ_DATA_DIR) + "/hands/" + name + "/" + name + ".urdf"));
  }
  return *h;
}

/// 0: CGAL's bunny00.off (75k triangles), 1: the bundled mug (2.7k), 2: CGAL's elephant.off (5.6k); the CGAL
/// meshes span ~1 unit and are scaled by 0.15 (a 15 cm bunny, as in issue 17). nullptr if the file is missing.
const objects::ObjectModel* RealObject(int index) {
  static std::map<int, std::unique_ptr<objects::ObjectModel>> cache;
  auto& o = cache[index];
  if (!o) {
    objects::LoadOptions lo;
    lo.repair.check_self_intersections = false;  // scanned meshes; keeps the set-up short
    std::string path;
    if (index == 1) {
      path = std::string(GRASPQ_DATA_DIR) + "/objects/mug.obj";
    } else {
      lo.scale = 0.15;
      path = std::string(GRASPQ_CGAL_MESH_DIR) + (index == 0 ? "/bunny00.off" : "/elephant.off");
    }
    try {
      o = std::make_unique<objects::ObjectModel>(objects::LoadObject(path, lo));
    } catch (const std::exception&) {
      return nullptr;
    }
  }
  return o.get();
}

int EnvInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && std::atoi(v) > 0 ? std::atoi(v) : fallback;
}

double EnvDouble(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && std::atof(v) > 0 ? std::atof(v) : fallback;
}

/// Options of the yield runs: objective Q_U, paper force limits (the defaults), no refinement, no approach;
/// sampler 0: PlacementMode::kRetreat (the sampler before issue 17), 1: kClearance, 2: kClearance with every
/// surface proposal an opposition proposal (SamplerOptions::opposition_ratio = 1), 3: kClearance with the local
/// search alone (LocalSearchOptions::ratio = 0.5), 4: the defaults (opposition 0.5 and local search 0.5).
/// Samplers 0–3 without the proposals they do not name.
planner::PlannerOptions YieldOptions(int threads, int sampler) {
  planner::PlannerOptions options;
  options.threads = threads;
  options.refinement.enabled = false;
  options.approach.enabled = false;
  options.placement = sampler == 0 ? planner::PlacementMode::kRetreat : planner::PlacementMode::kClearance;
  options.sampler.opposition_ratio = sampler == 2 ? 1.0 : sampler == 4 ? 0.5 : 0.0;
  options.local_search.ratio = sampler >= 3 ? 0.5 : 0.0;
  return options;
}

void ReportSummary(const planner::PlanResult& r, benchmark::State& state) {
  const planner::PlanSummary& s = r.summary;
  state.counters["samples"] = static_cast<double>(s.samples);
  state.counters["samples/s"] = s.evaluations_per_second;
  state.counters["dfc"] = static_cast<double>(s.distinct_force_closure);
  state.counters["dfc/s"] = s.distinct_force_closure_per_second;
  state.counters["fc"] = static_cast<double>(s.force_closure);
  state.counters["best_qu"] = r.grasps.empty() ? 0.0 : r.grasps.front().score;
  const double n = s.samples > 0 ? static_cast<double>(s.samples) : 1.0;
  for (const auto& [reason, count] : s.rejections) state.counters["r_" + reason] = static_cast<double>(count) / n;
  const double total = s.times.sampling + s.times.preshape + s.times.closing + s.times.kinematics + s.times.quality;
  if (total > 0) {
    state.counters["t_sampling"] = s.times.sampling / total;
    state.counters["t_preshape"] = s.times.preshape / total;
    state.counters["t_closing"] = s.times.closing / total;
    state.counters["t_kinematics"] = s.times.kinematics / total;
    state.counters["t_quality"] = s.times.quality / total;
  }
}

/// PlanGrasps of the object state.range(0) on a table with the hand state.range(1) and `options`, once per
/// iteration; the last run's summary becomes the counters (ReportSummary).
void RunPlan(benchmark::State& state, const planner::PlannerOptions& options) {
  const objects::ObjectModel* object = RealObject(static_cast<int>(state.range(0)));
  if (object == nullptr) {
    state.SkipWithError("mesh not found (libcgal-demo's data.tar.gz, extracted by bench/CMakeLists.txt)");
    return;
  }
  const auto& hand = NamedHand(static_cast<int>(state.range(1)));
  const planner::PlanningScene scene = planner::ObjectOnTable(*object, 0.0);
  planner::PlanResult r;
  for (auto _ : state) {
    r = planner::PlanGrasps(hand, *object, scene, options);
    benchmark::DoNotOptimize(r.grasps.size());
  }
  ReportSummary(r, state);
}

// Args: {object, hand, threads, sampler}. One PlanGrasps run of GRASPQ_BENCH_PLAN_SAMPLES samples (default 200),
// objective Q_U, no refinement or approach check. Counters: samples/s and dfc/s (distinct force-closure grasps
// per second of sampling wall time, PlanSummary), dfc and fc counts (deterministic: the same for 1 and 2
// threads), best_qu, r_<reason> = fraction of the samples rejected for that reason, t_<phase> = share of the
// summed thread time.
void BM_PlanYield(benchmark::State& state) {
  planner::PlannerOptions options = YieldOptions(static_cast<int>(state.range(2)), static_cast<int>(state.range(3)));
  options.max_samples = EnvInt("GRASPQ_BENCH_PLAN_SAMPLES", 200);
  options.time_limit = 3600;
  RunPlan(state, options);
}
BENCHMARK(BM_PlanYield)
    ->ArgsProduct({{0, 1, 2}, {0, 1, 2}, {1, 2}, {0, 1, 2, 3, 4}})
    ->ArgNames({"object", "hand", "threads", "sampler"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// Args: {object, hand, sampler}. A full PlanGrasps run (refinement on, no approach check) with a time budget of
// GRASPQ_BENCH_PLAN_TIME seconds (default 1) and no binding sample budget, 2 threads: best_qu is the best Q_U
// found in that time (issue 17: at 10 s it must not be lower than with the old sampler).
void BM_PlanTimeBudget(benchmark::State& state) {
  planner::PlannerOptions options = YieldOptions(2, static_cast<int>(state.range(2)));
  options.refinement.enabled = true;
  options.max_samples = 100000000;
  options.time_limit = EnvDouble("GRASPQ_BENCH_PLAN_TIME", 1.0);
  RunPlan(state, options);
}
BENCHMARK(BM_PlanTimeBudget)
    ->ArgsProduct({{0, 1, 2}, {0, 1, 2}, {0, 1, 2, 3, 4}})
    ->ArgNames({"object", "hand", "sampler"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
