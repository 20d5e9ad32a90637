// Benchmarks of graspq::quality. Compare methods in one run and read the ratios (bench/README.md).
#include <benchmark/benchmark.h>

#include <random>

#include "graspq/quality/grasp_matrix.h"

namespace graspq::quality {
namespace {

std::vector<Contact> RandomContacts(int nc, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Contact> contacts(nc);
  for (auto& c : contacts) {
    c.p_WC = Eigen::Vector3d(g(rng), g(rng), g(rng));
    c.n_WC = -c.p_WC.normalized();
  }
  return contacts;
}

void BM_GraspMatrix(benchmark::State& state) {
  const auto contacts = RandomContacts(static_cast<int>(state.range(0)), 1);
  const Eigen::Vector3d c = ContactCentroid(contacts);
  for (auto _ : state) benchmark::DoNotOptimize(ComputeGraspMatrix(contacts, c));
}
BENCHMARK(BM_GraspMatrix)->Arg(3)->Arg(6)->Arg(20);

}  // namespace
}  // namespace graspq::quality
