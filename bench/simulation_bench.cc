// Simulated grasps per second per core (graspq::simulation::SimulateGrasp, one thread): the parallel jaw
// grasping a box from above with the default protocol (0.6 s closing + 6 tests of 0.5 s at 2 ms steps:
// 1800 mj_step calls), against the same grasp's model building and compilation alone (the fixed cost per
// grasp) and against the closing alone (no tests). bench/README.md.
#include <benchmark/benchmark.h>

#include "graspq/kinematics/urdf_loader.h"
#include "graspq/objects/primitives.h"
#include "graspq/simulation/grasp_simulation.h"

namespace {

using namespace graspq::simulation;

struct Problem {
  graspq::kinematics::HandModel hand =
      graspq::kinematics::LoadHand(std::string(GRASPQ_DATA_DIR) + "/hands/parallel_jaw/parallel_jaw.urdf");
  SimulationObject object;
  GraspConfiguration grasp;
  Problem() {
    const auto box = graspq::objects::MakeBox(Eigen::Vector3d(0.06, 0.07, 0.05));
    object.name = "box";
    object.vertices_O = box.mesh().vertices;
    object.triangles = box.mesh().triangles;
    object.mass = box.mass_properties().mass;
    object.p_OCm = box.mass_properties().p_OCm;
    object.I_Cm_O = box.mass_properties().I_Cm_O;
    grasp.X_WH.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    object.X_WO.translation() = grasp.X_WH * Eigen::Vector3d(0, 0, 0.03);
    grasp.q_start = hand.open_posture;
  }
};

const Problem& TheProblem() {
  static const Problem p;
  return p;
}

// The whole protocol: items = grasps, so items_per_second = simulated grasps per second on one core.
void BM_SimulateGrasp(benchmark::State& state) {
  const Problem& p = TheProblem();
  const MjcfCompiler compiler;
  SimulationOptions o;
  long steps = 0;
  for (auto _ : state) {
    const SimulationResult r = SimulateGrasp(p.hand, p.object, {}, p.grasp, o, compiler);
    benchmark::DoNotOptimize(r.success);
    steps = r.steps;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["steps_per_grasp"] = static_cast<double>(steps);
}
BENCHMARK(BM_SimulateGrasp)->Unit(benchmark::kMillisecond);

// Closing only (no test): what the six tests add is the difference.
void BM_CloseOnly(benchmark::State& state) {
  const Problem& p = TheProblem();
  const MjcfCompiler compiler;
  SimulationOptions o;
  o.tests = {"+x"};
  o.test_time = o.timestep;  // one step
  for (auto _ : state) {
    benchmark::DoNotOptimize(SimulateGrasp(p.hand, p.object, {}, p.grasp, o, compiler).steps);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CloseOnly)->Unit(benchmark::kMillisecond);

// The fixed cost: MJCF text of the scene and its compilation by MuJoCo.
void BM_BuildAndCompile(benchmark::State& state) {
  const Problem& p = TheProblem();
  const MjcfCompiler compiler;
  const MjcfOptions mjcf = SimulationMjcfOptions(p.hand, SimulationOptions());
  for (auto _ : state) {
    MjModelPtr m = compiler.Compile(GraspSceneMjcf(p.hand, p.grasp.X_WH, p.object, {}, mjcf));
    benchmark::DoNotOptimize(m.get());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_BuildAndCompile)->Unit(benchmark::kMillisecond);

}  // namespace
