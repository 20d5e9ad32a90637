// Planner benchmarks: candidates evaluated per second (closing with FCL, kinematics, quality) vs mesh size
// and hand, with the split of the time between the three; thread scaling of a whole PlanGrasps run.
//
//   build/bench/bench_planner                          # everything
//   build/bench/bench_planner --benchmark_filter=Evaluate
//
// Counters: candidates/s (wall), closing/kinematics/quality = fractions of the evaluation time spent in
// FCL + surface queries, FK + Jacobians + grasp model, and the objective (Q_U with early rejection).
#include <map>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "graspq/kinematics/urdf_loader.h"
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

}  // namespace
