// FK and hand-Jacobian cost for the bundled 20-DOF anthropomorphic hand (the planner's inner loop).
// Compare rows of one run: allocating vs buffer-reusing versions, and the Jacobian vs FK cost.
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "graspq/kinematics/kinematics.h"

namespace {

using namespace graspq::kinematics;

// Loaded once (a function-local constant, not mutable state).
const HandModel& Hand() {
  static const HandModel anthropomorphic =
      LoadHand(std::string(GRASPQ_DATA_DIR) + "/hands/anthropomorphic20/anthropomorphic20.urdf");
  return anthropomorphic;
}

std::vector<Eigen::VectorXd> Postures(const HandModel& m, int n) {
  std::mt19937 rng(1);
  std::vector<Eigen::VectorXd> out;
  const Eigen::VectorXd lo = LowerLimits(m), hi = UpperLimits(m);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd q(m.nq());
    for (int k = 0; k < m.nq(); ++k) q[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
    out.push_back(q);
  }
  return out;
}

// Fingertip contacts (nc = 5) or, for nc = 10, also the middle phalanges.
std::vector<LinkPoint> Contacts(const HandModel& m, int nc) {
  std::vector<LinkPoint> c;
  for (const char* f : {"thumb", "index", "middle", "ring", "little"}) {
    c.push_back({m.LinkIndex(std::string(f) + "_link4"), Eigen::Vector3d(0.008, 0, 0)});
    if (nc > 5) c.push_back({m.LinkIndex(std::string(f) + "_link3"), Eigen::Vector3d(0.01, 0, 0)});
  }
  return c;
}

void BM_ForwardKinematicsBuffer(benchmark::State& state) {
  const HandModel& m = Hand();
  const auto qs = Postures(m, 64);
  LinkPoses X;
  size_t i = 0;
  for (auto _ : state) {
    ForwardKinematics(m, Eigen::Isometry3d::Identity(), qs[i++ % qs.size()], &X);
    benchmark::DoNotOptimize(X.data());
  }
  state.counters["links"] = static_cast<double>(m.links.size());
}
BENCHMARK(BM_ForwardKinematicsBuffer);

void BM_ForwardKinematicsAllocating(benchmark::State& state) {
  const HandModel& m = Hand();
  const auto qs = Postures(m, 64);
  size_t i = 0;
  for (auto _ : state) {
    LinkPoses X = ForwardKinematics(m, Eigen::Isometry3d::Identity(), qs[i++ % qs.size()]);
    benchmark::DoNotOptimize(X.data());
  }
}
BENCHMARK(BM_ForwardKinematicsAllocating);

// FK + stacked hand Jacobian, buffers reused (what a planner's scoring loop does).
void BM_FkPlusHandJacobianInto(benchmark::State& state) {
  const HandModel& m = Hand();
  const auto qs = Postures(m, 64);
  const auto contacts = Contacts(m, static_cast<int>(state.range(0)));
  LinkPoses X;
  std::vector<WorldLinkPoint> world(contacts.size());
  Eigen::MatrixXd J;
  size_t i = 0;
  for (auto _ : state) {
    ForwardKinematics(m, Eigen::Isometry3d::Identity(), qs[i++ % qs.size()], &X);
    for (size_t c = 0; c < contacts.size(); ++c) {
      world[c] = {contacts[c].link, X[static_cast<size_t>(contacts[c].link)] * contacts[c].p_L};
    }
    HandJacobianInto(m, X, world, &J);
    benchmark::DoNotOptimize(J.data());
  }
  state.counters["contacts"] = static_cast<double>(contacts.size());
}
BENCHMARK(BM_FkPlusHandJacobianInto)->Arg(5)->Arg(10);

// The convenience call (validates q, allocates poses and J).
void BM_HandJacobianConvenience(benchmark::State& state) {
  const HandModel& m = Hand();
  const auto qs = Postures(m, 64);
  const auto contacts = Contacts(m, static_cast<int>(state.range(0)));
  size_t i = 0;
  for (auto _ : state) {
    Eigen::MatrixXd J = HandJacobian(m, Eigen::Isometry3d::Identity(), qs[i++ % qs.size()], contacts);
    benchmark::DoNotOptimize(J.data());
  }
  state.counters["contacts"] = static_cast<double>(contacts.size());
}
BENCHMARK(BM_HandJacobianConvenience)->Arg(5)->Arg(10);

// Jacobian only (poses given).
void BM_HandJacobianOnly(benchmark::State& state) {
  const HandModel& m = Hand();
  const auto contacts = Contacts(m, static_cast<int>(state.range(0)));
  const LinkPoses X = ForwardKinematics(m, Eigen::Isometry3d::Identity(), Postures(m, 1)[0]);
  std::vector<WorldLinkPoint> world;
  for (const auto& c : contacts) world.push_back({c.link, X[static_cast<size_t>(c.link)] * c.p_L});
  Eigen::MatrixXd J;
  for (auto _ : state) {
    HandJacobianInto(m, X, world, &J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_HandJacobianOnly)->Arg(5)->Arg(10);

}  // namespace
