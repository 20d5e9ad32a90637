// Benchmarks of graspq::quality. Compare methods in one run and read the ratios (bench/README.md).
//
// BM_Epsilon/nc/m/space: Q_ε by support-function queries (m = 0: exact cones; space 0 = S, 1 = F, 2
// = U).
//   Counters: queries (support queries), hull_vertices, Q [N]; for F also F_over_S =
//   time(Q_F)/time(Q_S) on the same contacts (the target: ≤ 20 at nc = 20).
// BM_Explicit/nc/m/space: the explicit method (all Minkowski points + qhull), where it fits, one
//   iteration. Counters: points, Q, speedup = time(explicit)/time(support queries) on the same
//   grasp (the target: ≥ 1000 for F at nc = 6, m = 8), agree = |Q_explicit − Q_support|.
// BM_Statics/nc/space (issue 22): force_limits statics vs paper on the same contacts and hand
//   (fingers of 3 joints and 2 contacts, one adaptive tendon per finger, m = 8). Counters: Q_statics,
//   Q_paper, queries, lp_per_query, cost_ratio = time(build + Q, statics)/time(build + Q, paper)
//   (target ≤ 10 for U at nc = 12).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "graspq/quality/epsilon.h"
#include "graspq/quality/explicit_epsilon.h"
#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/realizable_forces.h"
#include "graspq/quality/statics_force_set.h"
#include "graspq/quality/wrench_space.h"
#include "bench_grasps.h"

namespace graspq::quality {
namespace {

constexpr int kContactCounts[] = {3, 4, 5, 6, 8, 10, 15, 20, 30};
constexpr int kEdges[] = {4, 8, 16, 0};  // 0: exact cones

using bench::BenchGrasp;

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

// The bench grasp with a hand: finger j/2 owns joints 3·(j/2) … +2; seeded Jacobians; limits
// 1 N·m; one adaptive tendon per finger (ratios 1, 0.7, 0.5; effort 5 N·m); links capped at 20 N.
struct StaticsBench {
  Grasp statics;
  Grasp paper;
};

StaticsBench MakeStaticsBench(int nc) {
  StaticsBench b;
  const Grasp base = BenchGrasp(nc, 8);
  const int nf = std::max(1, (nc + 1) / 2);
  const int nq = 3 * nf;
  std::mt19937 rng(77 + nc);
  std::normal_distribution<double> g;
  HandStatics s;
  s.joint_torque_limits = Eigen::VectorXd::Ones(nq);
  s.transmission = Eigen::MatrixXd::Zero(nq, nf);
  for (int f = 0; f < nf; ++f) {
    for (int q = 0; q < 3; ++q) s.transmission(3 * f + q, f) = 1.0 / (1.0 + 0.4 * q);
  }
  s.effort_upper = Eigen::VectorXd::Constant(nf, 5.0);
  s.effort_lower = -s.effort_upper;
  s.contact_caps = Eigen::VectorXd::Constant(nc, 20.0);
  std::vector<Contact> contacts = base.contacts;
  for (int j = 0; j < nc; ++j) {
    const int f = std::min(j / 2, nf - 1);
    contacts[j].finger = "f" + std::to_string(f);
    contacts[j].link = "l" + std::to_string(j);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, nq);
    for (int q = 0; q < 3; ++q) J.col(3 * f + q) = 0.03 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    s.jacobians.push_back(J);
  }
  b.statics = base;
  b.statics.contacts = contacts;
  b.statics.actuation.reset();
  b.statics.force_limits = ForceLimitModel::kStatics;
  b.statics.statics = s;
  b.paper = base;
  b.paper.contacts = contacts;
  b.paper.force_limits = ForceLimitModel::kPaper;
  ApplyRealizableForces(ComputeRealizableForces(contacts, s.jacobians, s.joint_torque_limits),
                        &b.paper.contacts);
  return b;
}

double TimeBuildAndEpsilon(const Grasp& grasp, WrenchSpace space, int reps) {
  std::vector<double> t;
  for (int k = 0; k < reps; ++k) {
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(ComputeEpsilon(grasp, space));
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::nth_element(t.begin(), t.begin() + reps / 2, t.end());
  return t[reps / 2];
}

void BM_Statics(benchmark::State& state) {
  const int nc = static_cast<int>(state.range(0));
  const WrenchSpace space = Space(state.range(1));
  const StaticsBench b = MakeStaticsBench(nc);
  EpsilonResult r;
  long lp = 0;
  for (auto _ : state) {
    const WrenchSpaceModel model = BuildWrenchSpace(b.statics, space);
    r = ComputeEpsilon(model);
    lp = model.statics->lp_solves.load();
    benchmark::DoNotOptimize(r);
  }
  state.counters["Q_statics"] = r.value;
  state.counters["Q_paper"] = ComputeEpsilon(b.paper, space).value;
  state.counters["queries"] = r.support_queries;
  state.counters["lp_per_query"] = r.support_queries > 0 ? double(lp) / r.support_queries : 0.0;
  state.counters["cost_ratio"] =
      TimeBuildAndEpsilon(b.statics, space, 5) / TimeBuildAndEpsilon(b.paper, space, 5);
  state.SetLabel(std::string(MeasureName(space)) + " statics vs paper, m=8");
}

BENCHMARK(BM_Statics)
    ->ArgsProduct({{6, 12, 20}, {1, 2}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Epsilon)->Apply(EpsilonArgs)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Explicit)->Apply(ExplicitArgs)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace graspq::quality
