// Cost of the worst-case Q_ε under contact uncertainty (quality/uncertainty.h) relative to the nominal Q_ε,
// on the same grasps, in one run: BM_Nominal, BM_WorstCaseBound (the certified bound alone: samples = 0),
// BM_WorstCase (bound + 8 sampled extreme grasps for the upper bound), BM_WorstCaseIcr (+ the ICR radius).
// Args: {nc, space (0 = S, 1 = U)}. Read the ratio of rows with the same args (bench/README.md).
#include <benchmark/benchmark.h>

#include "bench_grasps.h"
#include "graspq/quality/uncertainty.h"

namespace graspq::quality {
namespace {

/// bench_quality's grasp of nc contacts (bench_grasps.h) with 6-edge cones, about the sphere's centre.
Grasp UncertaintyGrasp(int nc) {
  Grasp g = bench::BenchGrasp(nc, 6);
  g.reference_point = Eigen::Vector3d::Zero();
  g.torque_radius = 0.04;
  return g;
}

WrenchSpace Space(int64_t k) { return k == 0 ? WrenchSpace::kS : WrenchSpace::kU; }

std::vector<ContactUncertainty> Uncertainty(int nc) {
  return std::vector<ContactUncertainty>(static_cast<std::size_t>(nc), ContactUncertainty{0.0005, 0.01});
}

void BM_Nominal(benchmark::State& state) {
  const Grasp g = UncertaintyGrasp(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(ComputeEpsilon(g, Space(state.range(1))).lower);
}

void RunWorstCase(benchmark::State& state, int samples, bool icr) {
  const int nc = static_cast<int>(state.range(0));
  const Grasp g = UncertaintyGrasp(nc);
  WorstCaseOptions o;
  o.samples = samples;
  o.icr = icr;
  WorstCaseResult last;
  for (auto _ : state) {
    last = ComputeWorstCaseEpsilon(g, Space(state.range(1)), Uncertainty(nc), o);
    benchmark::DoNotOptimize(last.lower);
  }
  state.counters["lower_over_nominal"] = last.nominal.lower > 0 ? last.lower / last.nominal.lower : 0.0;
}

void BM_WorstCaseBound(benchmark::State& state) { RunWorstCase(state, 0, false); }
void BM_WorstCase(benchmark::State& state) { RunWorstCase(state, 8, false); }
void BM_WorstCaseIcr(benchmark::State& state) { RunWorstCase(state, 0, true); }

void Args(benchmark::internal::Benchmark* b) {
  for (int nc : {6, 12, 20}) {
    for (int s : {0, 1}) b->Args({nc, s});
  }
}

BENCHMARK(BM_Nominal)->Apply(Args)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WorstCaseBound)->Apply(Args)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WorstCaseIcr)->Apply(Args)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WorstCase)->Apply(Args)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace graspq::quality
