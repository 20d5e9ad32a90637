// Closing benchmarks: closings per second of the fixed-step closing and of conservative advancement
// (ClosingOptions::method) side by side, on the same seeded pre-grasps, with FCL call counts.
//
//   build/bench/bench_closing                                  # everything
//   build/bench/bench_closing --benchmark_filter=BM_ClosingSpeedup
//
// Args {hand, object}: hand 0 = adaptive_gripper_3f, 1 = anthropomorphic20, 2 = barrett_like; object 0 =
// data/objects/mug.obj, 1 = CGAL's bunny (libcgal-demo bunny00.off, 75k triangles, scaled 0.15, as in
// docs/planner.md). The pre-grasps are the planner's first 48 samples (seed 1), each moved back along the
// approach axis until the open hand is free of the object (the planner's retreat); pre-grasps that hit
// the table are closed too (they are rejected at once, as in a run).
// Counters: closings/s (wall), fcl_collide and fcl_distance = narrow-phase FCL calls per closing, steps per
// closing; BM_ClosingSpeedup times both methods in each iteration: fixed/s, ca/s and speedup = their ratio;
// BM_AdaptiveClosingCost times ClosingOptions::adaptive block_link and quasi_static the same way (cost ratio).
#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/objects/object_model.h"
#include "graspq/planner/closing.h"
#include "graspq/planner/planner.h"

namespace {

using namespace graspq;

const char* const kHands[] = {"adaptive_gripper_3f", "anthropomorphic20", "barrett_like"};

struct Problem {
  std::unique_ptr<kinematics::HandModel> hand;
  std::unique_ptr<objects::ObjectModel> object;
  std::unique_ptr<planner::PlanningContext> ctx;
  std::vector<Eigen::Isometry3d> X_WH;
  std::vector<Eigen::VectorXd> q;
};

const Problem& GetProblem(int hand, int object) {
  static std::map<std::pair<int, int>, std::unique_ptr<Problem>> cache;
  auto& p = cache[{hand, object}];
  if (p) return *p;
  p = std::make_unique<Problem>();
  const std::string name = kHands[hand];
  p->hand = std::make_unique<kinematics::HandModel>(
      kinematics::LoadHand(std::string(GRASPQ_DATA_DIR) + "/hands/" + name + "/" + name + ".urdf"));
  objects::LoadOptions lo;
  if (object == 1) {
    lo.scale = 0.15;
    lo.repair.check_self_intersections = false;  // CGAL finds none (objects tests); keeps loading short
  }
  p->object = std::make_unique<objects::ObjectModel>(
      objects::LoadObject(object == 0 ? std::string(GRASPQ_DATA_DIR) + "/objects/mug.obj" : GRASPQ_BUNNY_MESH, lo));
  const planner::PlanningScene scene = planner::ObjectOnTable(*p->object, 0.0);
  planner::PlannerOptions options;
  p->ctx = std::make_unique<planner::PlanningContext>(*p->hand, *p->object, scene, options);
  const planner::CollisionScene& collision = p->ctx->collision();
  for (std::uint64_t i = 0; i < 48; ++i) {
    const planner::GraspSample s = p->ctx->Sample(i);
    const Eigen::VectorXd q = p->ctx->preshape().JointValues(s.activation);
    const auto Xh = kinematics::ForwardKinematics(*p->hand, Eigen::Isometry3d::Identity(), q);
    const Eigen::Vector3d a_W = s.X_WH.linear() * p->ctx->approach_frame().a_H;
    for (double t = 0; t <= p->ctx->reach() + 1e-12; t += 0.005) {
      Eigen::Isometry3d X = s.X_WH;
      X.translation() -= t * a_W;
      bool hit = false;
      for (int l = 0; l < static_cast<int>(Xh.size()) && !hit; ++l) {
        hit = collision.HasGeometry(l) && collision.CollidesWithObject(l, X * Xh[static_cast<std::size_t>(l)]);
      }
      if (!hit) {
        p->X_WH.push_back(X);
        p->q.push_back(q);
        break;
      }
    }
  }
  return *p;
}

struct Totals {
  long long closings = 0, collide = 0, distance = 0, steps = 0, contacts = 0, sliding_steps = 0, fallbacks = 0;
  void Add(const planner::ClosingResult& r) {
    ++closings;
    collide += r.stats.fcl.collide;
    distance += r.stats.fcl.distance;
    steps += r.stats.steps;
    contacts += static_cast<long long>(r.contacts.size());
    sliding_steps += r.stats.sliding_steps;
    fallbacks += r.stats.sliding_fallbacks;
  }
};

Totals CloseAll(const Problem& p, const planner::ClosingOptions& o) {
  Totals t;
  for (std::size_t i = 0; i < p.X_WH.size(); ++i) {
    const planner::ClosingResult r = planner::CloseHand(*p.hand, *p.object, p.ctx->collision(), p.X_WH[i], p.q[i], o);
    benchmark::DoNotOptimize(r.q.data());
    t.Add(r);
  }
  return t;
}

Totals CloseAll(const Problem& p, planner::ClosingMethod method) {
  planner::ClosingOptions o;
  o.method = method;
  return CloseAll(p, o);
}

void SetCounters(benchmark::State& state, const Totals& t, const std::string& prefix) {
  const double n = static_cast<double>(t.closings);
  state.counters[prefix + "fcl_collide"] = static_cast<double>(t.collide) / n;
  state.counters[prefix + "fcl_distance"] = static_cast<double>(t.distance) / n;
  state.counters[prefix + "steps"] = static_cast<double>(t.steps) / n;
}

// Args {hand, object, method}: method 0 = fixed step, 1 = conservative advancement.
void BM_Closing(benchmark::State& state) {
  const Problem& p = GetProblem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const auto method = state.range(2) == 0 ? planner::ClosingMethod::kFixedStep
                                          : planner::ClosingMethod::kConservativeAdvancement;
  Totals all;
  for (auto _ : state) {
    const Totals t = CloseAll(p, method);
    all.closings += t.closings, all.collide += t.collide, all.distance += t.distance, all.steps += t.steps;
  }
  state.counters["closings/s"] = benchmark::Counter(static_cast<double>(all.closings), benchmark::Counter::kIsRate);
  SetCounters(state, all, "");
}
BENCHMARK(BM_Closing)
    ->ArgsProduct({{0, 1, 2}, {0, 1}, {0, 1}})
    ->ArgNames({"hand", "object", "method"})
    ->Unit(benchmark::kMillisecond);

// Args {hand, object}: both methods in each iteration on the same pre-grasps; speedup = fixed time / CA time.
void BM_ClosingSpeedup(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  const Problem& p = GetProblem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  double t_fixed = 0, t_ca = 0;
  Totals fixed, ca;
  for (auto _ : state) {
    auto t0 = Clock::now();
    fixed = CloseAll(p, planner::ClosingMethod::kFixedStep);
    auto t1 = Clock::now();
    ca = CloseAll(p, planner::ClosingMethod::kConservativeAdvancement);
    auto t2 = Clock::now();
    t_fixed += std::chrono::duration<double>(t1 - t0).count();
    t_ca += std::chrono::duration<double>(t2 - t1).count();
  }
  const double n = static_cast<double>(state.iterations()) * static_cast<double>(p.X_WH.size());
  state.counters["fixed/s"] = n / t_fixed;
  state.counters["ca/s"] = n / t_ca;
  state.counters["speedup"] = t_fixed / t_ca;
  SetCounters(state, fixed, "fixed_");
  SetCounters(state, ca, "ca_");
}
BENCHMARK(BM_ClosingSpeedup)
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->ArgNames({"hand", "object"})
    ->Unit(benchmark::kMillisecond);

// Args {hand, object}: the adaptive closing models on the same pre-grasps, each iteration both;
// cost = quasi_static time / block_link time (docs/planner.md, "Quasi-static adaptive closing"), with the
// steps, contacts, sliding steps and fallbacks per closing of each.
void BM_AdaptiveClosingCost(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  const Problem& p = GetProblem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  planner::ClosingOptions block, qs;
  qs.adaptive = planner::AdaptiveClosing::kQuasiStatic;
  double t_block = 0, t_qs = 0;
  Totals b, q;
  for (auto _ : state) {
    auto t0 = Clock::now();
    b = CloseAll(p, block);
    auto t1 = Clock::now();
    q = CloseAll(p, qs);
    auto t2 = Clock::now();
    t_block += std::chrono::duration<double>(t1 - t0).count();
    t_qs += std::chrono::duration<double>(t2 - t1).count();
  }
  const double n = static_cast<double>(p.X_WH.size());
  state.counters["cost"] = t_qs / t_block;
  state.counters["block_steps"] = static_cast<double>(b.steps) / n;
  state.counters["qs_steps"] = static_cast<double>(q.steps) / n;
  state.counters["block_contacts"] = static_cast<double>(b.contacts) / n;
  state.counters["qs_contacts"] = static_cast<double>(q.contacts) / n;
  state.counters["qs_sliding_steps"] = static_cast<double>(q.sliding_steps) / n;
  state.counters["qs_fallbacks"] = static_cast<double>(q.fallbacks) / n;
}
BENCHMARK(BM_AdaptiveClosingCost)
    ->ArgsProduct({{0, 2}, {0, 1}})
    ->ArgNames({"hand", "object"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
