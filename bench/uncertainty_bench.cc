// Cost of the worst-case Q_ε under contact uncertainty (quality/uncertainty.h) relative to the nominal Q_ε,
// on the same grasps, in one run: BM_Nominal, BM_WorstCaseBound (the certified bound alone: samples = 0),
// BM_WorstCase (bound + 8 sampled extreme grasps for the upper bound), BM_WorstCaseIcr (+ the ICR radius).
// Args: {nc, space (0 = S, 1 = U)}. Read the ratio of rows with the same args (bench/README.md).
#include <random>

#include <benchmark/benchmark.h>

#include "graspq/quality/uncertainty.h"

namespace graspq::quality {
namespace {

/// nc contacts on a 40 mm sphere, inward normals tilted at random, μ = 0.5, f_max = 10 N, 6-edge cones, two
/// contacts per actuator: the first force-closure draw for a seed fixed by nc.
Grasp BenchGrasp(int nc) {
  std::mt19937 rng(2000 + nc);
  std::normal_distribution<double> g;
  for (;;) {
    Grasp grasp;
    for (int i = 0; i < nc; ++i) {
      Contact c;
      const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      c.p_WC = 0.04 * d;
      c.n_WC = (-d + 0.2 * Eigen::Vector3d(g(rng), g(rng), g(rng))).normalized();
      c.friction = 0.5;
      c.max_force = 10.0;
      grasp.contacts.push_back(c);
    }
    const int na = std::max(1, (nc + 1) / 2);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(na, nc);
    for (int j = 0; j < nc; ++j) A(std::min(j / 2, na - 1), j) = 1.0;
    grasp.actuation = A;
    grasp.cone.edges = 6;
    grasp.reference_point = Eigen::Vector3d::Zero();
    grasp.torque_radius = 0.04;
    if (ComputeEpsilon(grasp, WrenchSpace::kS).status == EpsilonStatus::kForceClosure) return grasp;
  }
}

WrenchSpace Space(int64_t k) { return k == 0 ? WrenchSpace::kS : WrenchSpace::kU; }

std::vector<ContactUncertainty> Uncertainty(int nc) {
  return std::vector<ContactUncertainty>(static_cast<std::size_t>(nc), ContactUncertainty{0.0005, 0.01});
}

void BM_Nominal(benchmark::State& state) {
  const Grasp g = BenchGrasp(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(ComputeEpsilon(g, Space(state.range(1))).lower);
}

void RunWorstCase(benchmark::State& state, int samples, bool icr) {
  const int nc = static_cast<int>(state.range(0));
  const Grasp g = BenchGrasp(nc);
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
