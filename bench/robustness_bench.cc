// Benchmarks of the robustness measures (PCR per solve, PGR search) — bench/README.md.
//
// BM_PgrSynGrasp runs the PGR over nz = 1..6 on the SynGrasp reference grasps (the workload the
// toolbox needs 8 s (nc = 3), 45 s (nc = 4), 4–6 min (nc = 5) for on this machine; the nc = 4 grasp
// is the precision5 grasp without its little finger). Counters: evaluated / pruned combinations.
// BM_PgrRandom: random synergy grasps with nc ∈ {3, …, 12}.
#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include <Eigen/QR>

#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/robustness.h"

namespace graspq::quality {
namespace {

Eigen::MatrixXd Rand(std::mt19937& rng, int r, int c, double s) {
  std::normal_distribution<double> g(0.0, s);
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = g(rng);
  return m;
}

// Contacts on a 4 cm sphere, random J (nq = 20), Kq = I, Ks = 1000 N/m, S random nq × nz.
RobustnessModel RandomModel(int nc, int nz, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  RobustnessModel m;
  for (int i = 0; i < nc; ++i) {
    Eigen::Vector3d d(g(rng), g(rng), g(rng));
    d.normalize();
    Contact c;
    c.p_WC = 0.04 * d;
    c.n_WC = -d;
    c.friction = 0.8;
    c.max_force = 30.0;
    m.contacts.push_back(c);
  }
  m.reference_point = ContactCentroid(m.contacts);
  m.torque_scale = 0.04;
  m.hand_jacobian = Rand(rng, 3 * nc, 20, 0.03);
  m.synergies = Rand(rng, 20, nz, 1.0);
  m.activated_synergies = nz;
  m.min_force = 1.0;
  return m;
}

struct Golden {
  std::vector<Contact> contacts;
  Eigen::Vector3d center;
  Eigen::MatrixXd J, S;
};

Eigen::MatrixXd Mat(const nlohmann::json& j) {
  Eigen::MatrixXd m(j.size(), j[0].size());
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) m(r, c) = j[r][c].get<double>();
  return m;
}

// SynGrasp reference grasp in SI units (see tests/quality/golden_syngrasp_test.cc); keeps the
// first `nc` contacts (0 = all).
Golden LoadGolden(const std::string& name, int nc) {
  const std::string path = std::string(GRASPQ_DATA_DIR) + "/../../shared/golden/syngrasp/" + name +
                           ".json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  const nlohmann::json j = nlohmann::json::parse(in);
  const Eigen::MatrixXd P = Mat(j["contact_points"]) / 1000.0;
  const Eigen::MatrixXd N = Mat(j["contact_normals"]);
  const Eigen::MatrixXd J = Mat(j["J"]) / 1000.0;
  Golden g;
  const int n = nc > 0 ? nc : static_cast<int>(P.rows());
  for (int i = 0; i < n; ++i) {
    Contact c;
    c.p_WC = P.row(i).transpose();
    c.friction = 0.8;
    c.max_force = 30.0;
    g.contacts.push_back(c);
  }
  // Virtual object as SGmakeObject: centre = centroid, normals towards it.
  g.center = ContactCentroid(g.contacts);
  for (auto& c : g.contacts) c.n_WC = (g.center - c.p_WC).normalized();
  if (nc == 0) {
    for (int i = 0; i < n; ++i) g.contacts[i].n_WC = N.row(i).transpose();
  }
  g.J = J.topRows(3 * n);
  g.S = Mat(j["S_full"]);
  return g;
}

RobustnessModel GoldenModel(const Golden& g, int nz) {
  RobustnessModel m;
  m.contacts = g.contacts;
  m.reference_point = g.center;
  m.hand_jacobian = g.J;
  m.joint_stiffness = 1e-3 * Eigen::MatrixXd::Identity(g.J.cols(), g.J.cols());
  m.contact_stiffness =
      ContactStiffness::Full(1000.0 * Eigen::MatrixXd::Identity(g.J.rows(), g.J.rows()));
  m.synergies = g.S;
  m.activated_synergies = nz;
  m.min_force = 1.0;
  return m;
}

void BM_PcrExact(benchmark::State& state) {
  const RobustnessModel m = RandomModel(static_cast<int>(state.range(0)), 20, 1);
  for (auto _ : state) benchmark::DoNotOptimize(ComputePcr(m).value);
}
BENCHMARK(BM_PcrExact)->Arg(3)->Arg(5)->Arg(8)->Arg(12)->Unit(benchmark::kMicrosecond);

void BM_PcrBicchi(benchmark::State& state) {
  const RobustnessModel m = RandomModel(static_cast<int>(state.range(0)), 20, 1);
  PcrOptions o;
  o.method = PcrMethod::kBicchiCost;
  for (auto _ : state) benchmark::DoNotOptimize(ComputePcr(m, o).value);
}
BENCHMARK(BM_PcrBicchi)->Arg(3)->Arg(5)->Arg(8)->Arg(12)->Unit(benchmark::kMicrosecond);

// PGR over nz = 1..6 on a SynGrasp grasp; args: case (0: precision3, 1: precision5 without the little
// finger, 2: precision5), method (0 exact, 1 bicchi_cost), prune (1) or exhaustive (0).
void BM_PgrSynGrasp(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const Golden g = which == 0 ? LoadGolden("precision3_ftip", 0)
                              : LoadGolden("precision5_ftip", which == 1 ? 4 : 0);
  PgrOptions o;
  o.pcr.method = state.range(1) ? PcrMethod::kBicchiCost : PcrMethod::kExact;
  o.prune = state.range(2) != 0;
  std::int64_t evaluated = 0, pruned = 0, total = 0;
  for (auto _ : state) {
    evaluated = pruned = total = 0;
    for (int nz = 1; nz <= 6; ++nz) {
      const PgrResult r = ComputePgr(GoldenModel(g, nz), o);
      benchmark::DoNotOptimize(r.value);
      evaluated += r.evaluated;
      pruned += r.pruned_rank + r.pruned_bound;
      total += r.total;
    }
  }
  state.counters["nc"] = static_cast<double>(g.contacts.size());
  state.counters["evaluated"] = static_cast<double>(evaluated);
  state.counters["pruned"] = static_cast<double>(pruned);
  state.counters["total"] = static_cast<double>(total);
}
BENCHMARK(BM_PgrSynGrasp)
    ->ArgsProduct({{0, 1, 2}, {0, 1}, {1, 0}})
    ->Unit(benchmark::kMillisecond);

// PGR (exact) on random grasps with nz = 6 synergies; args: nc, threads.
void BM_PgrRandom(benchmark::State& state) {
  const int nc = static_cast<int>(state.range(0));
  const RobustnessModel m = RandomModel(nc, 6, 7);
  PgrOptions o;
  o.threads = static_cast<int>(state.range(1));
  PgrResult r;
  for (auto _ : state) {
    r = ComputePgr(m, o);
    benchmark::DoNotOptimize(r.value);
  }
  state.counters["evaluated"] = static_cast<double>(r.evaluated);
  state.counters["pruned_rank"] = static_cast<double>(r.pruned_rank);
  state.counters["pruned_bound"] = static_cast<double>(r.pruned_bound);
  state.counters["total"] = static_cast<double>(r.total);
  state.counters["pgr"] = r.value;
  state.counters["pcr"] = ComputePcr(m).value;
}
BENCHMARK(BM_PgrRandom)
    ->ArgsProduct({{3, 4, 5, 6, 8, 10, 12}, {1}})
    ->Args({12, 2})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace graspq::quality
