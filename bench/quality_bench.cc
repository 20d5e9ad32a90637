// Benchmarks of graspq::quality. Compare methods in one run and read the ratios (bench/README.md).
//
// BM_Epsilon/nc/m/space: Q_ε by support-function queries (m = 0: exact cones; space 0 = S, 1 = F, 2
// = U).
//   Counters: queries (support queries), hull_vertices, Q [N]; for F also F_over_S =
//   time(Q_F)/time(Q_S) on the same contacts (the target: ≤ 20 at nc = 20).
// BM_Explicit/nc/m/space: the explicit method (all Minkowski points + qhull), where it fits, one
//   iteration. Counters: points, Q, speedup = time(explicit)/time(support queries) on the same
//   grasp (the target: ≥ 1000 for F at nc = 6, m = 8), agree = |Q_explicit − Q_support|.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "graspq/quality/epsilon.h"
#include "graspq/quality/explicit_epsilon.h"
#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/wrench_space.h"

namespace graspq::quality {
namespace {

constexpr int kContactCounts[] = {3, 4, 5, 6, 8, 10, 15, 20, 30};
constexpr int kEdges[] = {4, 8, 16, 0};  // 0: exact cones

// A seeded force-closure grasp: nc contacts near a 40 mm sphere, inward normals perturbed, μ = 0.5,
// f_max = 10 N, two or three contacts per actuator ("fingers"). The same nc gives the same contacts
// for every m and space, so rows of one run compare methods on the same grasp.
Grasp BenchGrasp(int nc, int m) {
  std::mt19937 rng(1000 + nc);
  std::normal_distribution<double> g;
  for (;;) {
    Grasp grasp;
    for (int i = 0; i < nc; ++i) {
      Contact c;
      Eigen::Vector3d d(g(rng), g(rng), g(rng));
      d.normalize();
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
    grasp.cone.model = ConeModel::kExact;
    if (ComputeEpsilon(grasp, WrenchSpace::kS).status != EpsilonStatus::kForceClosure) continue;
    if (m > 0) {
      grasp.cone.model = ConeModel::kLinear;
      grasp.cone.edges = m;
    }
    return grasp;
  }
}

WrenchSpace Space(int64_t k) {
  return k == 0 ? WrenchSpace::kS : k == 1 ? WrenchSpace::kF : WrenchSpace::kU;
}

// Median wall time of ComputeEpsilon over `reps` runs [s].
double TimeSupport(const WrenchSpaceModel& model, int reps) {
  std::vector<double> t;
  for (int k = 0; k < reps; ++k) {
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(ComputeEpsilon(model));
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::nth_element(t.begin(), t.begin() + reps / 2, t.end());
  return t[reps / 2];
}

void BM_Epsilon(benchmark::State& state) {
  const int nc = static_cast<int>(state.range(0)), m = static_cast<int>(state.range(1));
  const WrenchSpace space = Space(state.range(2));
  const Grasp grasp = BenchGrasp(nc, m);
  const WrenchSpaceModel model = BuildWrenchSpace(grasp, space);
  EpsilonResult r;
  for (auto _ : state) {
    r = ComputeEpsilon(model);
    benchmark::DoNotOptimize(r);
  }
  state.counters["queries"] = r.support_queries;
  state.counters["hull_vertices"] = r.hull_vertices;
  state.counters["Q"] = r.value;
  if (space == WrenchSpace::kF) {
    const WrenchSpaceModel s = BuildWrenchSpace(grasp, WrenchSpace::kS);
    state.counters["F_over_S"] = TimeSupport(model, 15) / TimeSupport(s, 15);
  }
  state.SetLabel(std::string(MeasureName(space)) + (m == 0 ? " exact" : " m=" + std::to_string(m)));
}

void BM_Explicit(benchmark::State& state) {
  const int nc = static_cast<int>(state.range(0)), m = static_cast<int>(state.range(1));
  const WrenchSpace space = Space(state.range(2));
  const WrenchSpaceModel model = BuildWrenchSpace(BenchGrasp(nc, m), space);
  ExplicitEpsilonResult e;
  for (auto _ : state) {
    e = ComputeEpsilonExplicit(model);
    benchmark::DoNotOptimize(e);
  }
  const double t_support = TimeSupport(model, 15);
  state.counters["points"] = static_cast<double>(e.num_points);
  state.counters["Q"] = e.value;
  state.counters["speedup"] = e.seconds / t_support;
  state.counters["agree"] = std::abs(e.value - ComputeEpsilon(model).value);
  state.SetLabel(std::string(MeasureName(space)) + " m=" + std::to_string(m));
}

void EpsilonArgs(benchmark::internal::Benchmark* b) {
  for (int nc : kContactCounts) {
    for (int m : kEdges) {
      for (int s = 0; s < 3; ++s) b->Args({nc, m, s});
    }
  }
}

// The explicit method where it fits: every S; F and U up to 60000 points, plus F at nc = 6, m = 8
// (531441 points, minutes) for the speed-up target.
void ExplicitArgs(benchmark::internal::Benchmark* b) {
  for (int nc : kContactCounts) {
    for (int m : {4, 8, 16}) {
      const Grasp grasp = BenchGrasp(nc, m);
      for (int s = 0; s < 3; ++s) {
        const std::int64_t points = ExplicitPointCount(BuildWrenchSpace(grasp, Space(s)));
        if (s == 0 || points <= 60000 || (nc == 6 && m == 8 && s == 1)) b->Args({nc, m, s});
      }
    }
  }
}

BENCHMARK(BM_Epsilon)->Apply(EpsilonArgs)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Explicit)->Apply(ExplicitArgs)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace graspq::quality
