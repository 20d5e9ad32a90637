// `graspq study validation --out DIR`: the measures against physics (issue 19, docs/validation.md).
// Per object, the planner's K distinct force-closure grasps (objective qu, no refinement, no
// approach check), every measure of each (graspq::experiments::ComputeValidationMeasures), each
// simulated in MuJoCo (graspq::simulation::SimulateGrasp); then each measure's Spearman ρ against
// the fraction of directions held and the success of its top-k. grasps.csv, topk.csv, summary.json
// and a plot in DIR.
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "commands/command.h"
#include "commands/hand_options.h"
#include "commands/object_options.h"
#include "commands/plan_request.h"
#include "graspq/common/error.h"
#include "graspq/common/parallel.h"
#include "graspq/experiments/object_spec.h"
#include "graspq/experiments/resources.h"
#include "graspq/experiments/validation_study.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/planner/parallel.h"
#include "graspq/simulation/grasp_simulation.h"
#include "graspq/simulation/mujoco_model.h"
#include "io/output.h"
#include "io/plots.h"
#include "io/reproducer.h"
#include "io/simulation_json.h"
#include "io/validation_json.h"

namespace graspq::app {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kDefaultObjects = "box_60x40x80mm.obj,cylinder_r30mm_h100mm.obj,bottle.obj";

struct ValidationArgs {
  std::string out_dir;
  std::string hand;
  std::string sidecar;
  std::vector<std::string> package_path;
  std::vector<std::string> objects;
  ObjectLoadArgs object_load;
  PlanRequest request;
  std::vector<int> top_k = {1, 5, 10};
  std::vector<std::string> tests;
  std::int64_t pgr_budget = 400;
  simulation::SimulationOptions simulation;
  bool no_plots = false;
  bool passive_posture = false;
  std::string plot_script;
  std::string start = "open";  // open (as `graspq simulate`) or preshape (the planner's pre-shape)
  int test_fail_grasp = -1;    // fault injection: this grasp index's simulation throws
  OutputFormat format = OutputFormat::kJson;
};

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// One object of --objects: its spec, label (the CSV's object column) and model.
struct StudyObject {
  std::string spec, label;
  std::unique_ptr<objects::ObjectModel> model;
};

std::vector<StudyObject> LoadObjects(const ValidationArgs& a, const kinematics::HandModel& hand) {
  std::vector<std::string> specs = a.objects;
  if (specs.empty()) {
    for (const std::string& name : experiments::ExpandObjectList(kDefaultObjects)) {
      specs.push_back(experiments::FindDataFile("objects/" + name));
    }
  }
  const HandScale scale = ComputeHandScale(hand);
  std::vector<StudyObject> out;
  for (const std::string& spec : specs) {
    GRASPQ_THROW_UNLESS(
        experiments::IsGeneratedObjectSpec(spec) || fs::is_regular_file(spec), "--objects: '", spec,
        "' is neither a mesh file nor a generated object (sphere:R, box:XxYxZ, ...)");
    StudyObject o;
    o.spec = spec;
    o.label = experiments::ObjectLabel(spec);
    for (const StudyObject& p : out) {
      GRASPQ_THROW_UNLESS(p.label != o.label, "--objects: two objects are labelled '", o.label,
                          "'");
    }
    o.model = std::make_unique<objects::ObjectModel>(
        LoadObjectWithOptions(spec, a.object_load, 1.0, &scale, "--objects"));
    out.push_back(std::move(o));
  }
  return out;
}

simulation::SimulationObject SimObject(const StudyObject& o, const Eigen::Isometry3d& X_WO) {
  simulation::SimulationObject so;
  so.name = o.spec;
  so.vertices_O = o.model->mesh().vertices;
  so.triangles = o.model->mesh().triangles;
  so.mass = o.model->mass_properties().mass;
  so.p_OCm = o.model->mass_properties().p_OCm;
  so.I_Cm_O = o.model->mass_properties().I_Cm_O;
  so.X_WO = X_WO;
  return so;
}

std::vector<simulation::SimulationObstacle> SimObstacles(const planner::PlanningScene& scene) {
  std::vector<simulation::SimulationObstacle> out;
  for (const planner::Obstacle& ob : scene.obstacles) {
    simulation::SimulationObstacle s;
    s.name = ob.name;
    s.type = ob.type == planner::Obstacle::Type::kBox
                 ? simulation::SimulationObstacle::Type::kBox
                 : simulation::SimulationObstacle::Type::kHalfspace;
    s.normal_W = ob.normal_W;
    s.offset = ob.offset;
    s.size = ob.size;
    s.X_WB = ob.X_WB;
    out.push_back(s);
  }
  return out;
}

// Simulates the planned grasp and fills the row's outcome.
void Simulate(const kinematics::HandModel& hand, const simulation::SimulationObject& object,
              const std::vector<simulation::SimulationObstacle>& obstacles,
              const planner::PlannedGrasp& g, const simulation::SimulationOptions& options,
              const simulation::MjcfCompiler& compiler, bool from_preshape,
              experiments::ValidationRow* row) {
  simulation::GraspConfiguration config;
  config.X_WH = g.X_WH;
  config.q_start = from_preshape ? g.q_preshape : hand.open_posture;
  const simulation::SimulationResult r =
      simulation::SimulateGrasp(hand, object, obstacles, config, options, compiler);
  row->tests = static_cast<int>(r.tests.size());
  for (const simulation::SimulationTest& t : r.tests) {
    row->held += t.success ? 1 : 0;
    row->max_displacement = std::max(row->max_displacement, t.displacement);
  }
  row->success = r.success;
  row->settle_displacement = r.settle_displacement;
  row->simulated = true;
}

struct ObjectRun {
  ValidationObjectRecord record;
  std::vector<experiments::ValidationRow> rows;
};

// Plans, measures and simulates one object.
ObjectRun RunObject(const ValidationArgs& a, const kinematics::HandModel& hand,
                    const StudyObject& o, const planner::PlannerOptions& options,
                    const simulation::SimulationOptions& sim_options,
                    const simulation::MjcfCompiler& compiler) {
  const auto t0 = Clock::now();
  const planner::PlanningScene scene = MakePlanningScene(*o.model, a.request);
  const planner::PlanResult plan = planner::PlanGrasps(hand, *o.model, scene, options);
  ObjectRun run;
  run.record = {o.spec,
                o.label,
                o.model->triangle_count(),
                planner::PlanStatusName(plan.status),
                static_cast<int>(plan.grasps.size()),
                plan.summary.samples,
                plan.summary.distinct_force_closure,
                plan.summary.stop_reason,
                Since(t0)};
  const planner::PlanningContext context(hand, *o.model, scene, options);
  const simulation::SimulationObject sim_object = SimObject(o, scene.X_WO);
  const std::vector<simulation::SimulationObstacle> obstacles = SimObstacles(scene);
  run.rows.resize(plan.grasps.size());
  graspq::ParallelFor(
      plan.grasps.size(), planner::ResolveThreads(options.threads), [&](std::size_t i, int) {
        const planner::PlannedGrasp& g = plan.grasps[i];
        experiments::ValidationRow& row = run.rows[i];
        row.object = o.label;
        row.grasp = static_cast<int>(i);
        row.candidate = g.candidate;
        row.contacts = static_cast<int>(g.contacts.size());
        const auto tm = Clock::now();
        row.measures =
            experiments::ComputeValidationMeasures(hand, *o.model, scene, options, context, g);
        row.measure_seconds = Since(tm);
        row.error = row.measures.error;
        const auto ts = Clock::now();
        try {
          if (static_cast<int>(i) == a.test_fail_grasp)
            throw std::runtime_error("injected simulation failure (test)");
          Simulate(hand, sim_object, obstacles, g, sim_options, compiler, a.start == "preshape",
                   &row);
        } catch (const std::exception& e) {
          row.simulated = false;
          if (row.error.empty()) row.error = std::string("simulation: ") + e.what();
        }
        row.simulation_seconds = Since(ts);
      });
  return run;
}

std::string TableText(const experiments::ValidationStatistics& s, const std::string& dir) {
  std::ostringstream t;
  t << "Validation study: " << s.usable << " usable grasps of " << s.rows << ", success rate "
    << s.success_rate << ", mean held fraction " << s.mean_held_fraction << "\nOutput: " << dir
    << "\n\n";
  t << std::left << std::setw(14) << "measure" << std::setw(12) << "spearman";
  for (int k : s.top_k) t << std::setw(10) << ("top" + std::to_string(k));
  t << "\n";
  for (const experiments::MeasureStatistics& m : s.measures) {
    t << std::left << std::setw(14) << m.measure << std::setw(12) << std::setprecision(3)
      << m.spearman;
    for (double v : m.top_k_success) t << std::setw(10) << std::setprecision(3) << v;
    t << "\n";
  }
  return t.str();
}

json PlotFiles(const ValidationArgs& a, const fs::path& dir, const CommandContext& ctx,
               const std::string& hand) {
  if (a.no_plots) return {{"made", false}};
  const std::string script =
      a.plot_script.empty() ? experiments::FindScriptFile("plot_validation.gp") : a.plot_script;
  const std::vector<std::string> expected = {(dir / "topk.png").string(),
                                             (dir / "topk.svg").string()};
  const experiments::PlotRun run = experiments::RunGnuplot(
      script, {{"dir", dir.string()}, {"hand", hand}}, (dir / "plot.log").string(), expected);
  return PlotReport(run, expected.size(), *ctx.err, "(CSV files are written)");
}

// Every check of the arguments, before anything is planned or written.
void ValidateArgs(const ValidationArgs& a, const simulation::SimulationOptions& sim) {
  GRASPQ_THROW_UNLESS(a.request.grasps >= 1, "--grasps: must be >= 1, got ", a.request.grasps);
  GRASPQ_THROW_UNLESS(a.request.samples >= 1, "--samples: must be >= 1, got ", a.request.samples);
  GRASPQ_THROW_UNLESS(a.pgr_budget >= 0, "--pgr-budget: must be >= 0, got ", a.pgr_budget);
  GRASPQ_THROW_UNLESS(!a.top_k.empty(), "--top-k: give at least one k");
  for (int k : a.top_k) GRASPQ_THROW_UNLESS(k >= 1, "--top-k: every k must be >= 1, got ", k);
  sim.Validate();
}

int RunValidation(const ValidationArgs& a, const CommandContext& ctx) {
  const auto t0 = Clock::now();
  const std::string hand_path =
      a.hand.empty()
          ? experiments::FindDataFile("hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf")
          : a.hand;
  GRASPQ_THROW_UNLESS(fs::is_regular_file(hand_path), "--hand: no such file '", hand_path, "'");
  simulation::SimulationOptions sim = a.simulation;
  sim.hold_posture = !a.passive_posture;
  sim.friction = a.request.friction;
  sim.condim = 3;  // hard-finger contacts, as the measures
  if (!a.tests.empty()) sim.tests = a.tests;
  ValidateArgs(a, sim);
  planner::PlannerOptions options = MakePlannerOptions(a.request);
  options.scoring.pgr_max_evaluations = a.pgr_budget;
  options.Validate();
  const kinematics::HandModel hand =
      kinematics::LoadHand(hand_path, HandLoadOptions(a.sidecar, a.package_path));
  const std::vector<StudyObject> objects = LoadObjects(a, hand);

  const simulation::MjcfCompiler compiler;
  std::vector<ObjectRun> runs;
  for (const StudyObject& o : objects)
    runs.push_back(RunObject(a, hand, o, options, sim, compiler));
  std::vector<experiments::ValidationRow> rows;
  json objects_json = json::array(), failures = json::array();
  double plan_s = 0, measure_s = 0, sim_s = 0;
  for (const ObjectRun& r : runs) {
    const ValidationObjectRecord& o = r.record;
    objects_json.push_back({{"spec", o.spec},
                            {"label", o.label},
                            {"triangles", o.triangles},
                            {"plan",
                             {{"status", o.plan_status},
                              {"grasps", o.grasps},
                              {"samples", o.samples},
                              {"distinct_force_closure", o.distinct_force_closure},
                              {"stop_reason", o.stop_reason}}}});
    plan_s += o.plan_seconds;
    for (const experiments::ValidationRow& row : r.rows) {
      rows.push_back(row);
      measure_s += row.measure_seconds;
      sim_s += row.simulation_seconds;
      if (!row.error.empty())
        failures.push_back({{"object", row.object}, {"grasp", row.grasp}, {"error", row.error}});
    }
  }
  const experiments::ValidationStatistics stats =
      experiments::ComputeValidationStatistics(rows, a.top_k);

  std::error_code ec;
  fs::create_directories(a.out_dir, ec);
  GRASPQ_THROW_UNLESS(!ec && fs::is_directory(a.out_dir), "--out '", a.out_dir,
                      "': cannot create the directory (", ec.message(), ")");
  const fs::path dir(a.out_dir);
  WriteFileAtomically((dir / "grasps.csv").string(), experiments::ValidationCsv(rows));
  WriteFileAtomically((dir / "topk.csv").string(), experiments::ValidationTopKCsv(stats));
  json summary = {{"format", "graspq.study.validation"}, {"version", 1}};
  summary["hand"] = {{"name", hand.name}, {"urdf", hand_path}};
  summary["objects"] = objects_json;
  summary["conventions"] = ValidationConventionsJson(options);
  // The protocol's conventions as `graspq simulate` records them in its reports, plus what the study adds.
  summary["simulation"] = SimulationConventionsJson(sim);
  summary["simulation"]["outcome"] = "held_fraction = tests passed / tests; success = every test passed";
  summary["simulation"]["start"] =
      a.start == "preshape"
          ? "the hand welded at the planned wrist pose, joints at the planner's pre-shape, "
            "closed by its actuators"
          : "the hand welded at the planned wrist pose, joints at the open posture, closed "
            "by its actuators";
  summary["simulation"]["start_posture"] = a.start;
  summary.update(ValidationStatisticsJson(stats));
  summary["failures"] = failures;
  summary["result"] = CompletionName(!failures.empty());
  summary["plots"] = PlotFiles(a, dir, ctx, hand.name);
  summary["files"] = {(dir / "grasps.csv").string(), (dir / "topk.csv").string(),
                      (dir / "summary.json").string()};
  const double total = Since(t0);
  summary["timings_s"] = {
      {"plan", plan_s},
      {"measures_cpu", measure_s},
      {"simulation_cpu", sim_s},
      {"total", total},
      {"per_grasp", rows.empty() ? 0.0 : total / static_cast<double>(rows.size())},
      {"threads", planner::ResolveThreads(options.threads)}};
  const std::string text = summary.dump(2) + "\n";
  WriteFileAtomically((dir / "summary.json").string(), text);
  *ctx.out << (a.format == OutputFormat::kTable ? TableText(stats, dir.string()) : text);
  if (!failures.empty()) {
    *ctx.err << "graspq study validation: " << failures.size()
             << " grasp(s) failed (rows with an error in " << (dir / "grasps.csv").string()
             << ", left out of the statistics)\n";
  }
  return failures.empty() ? 0 : kExitCompletedWithFailures;
}

void AddSimulationOptions(CLI::App& cmd, ValidationArgs* a) {
  simulation::SimulationOptions& o = a->simulation;
  cmd.add_option("--tests", a->tests,
                 "Simulated tests, comma-separated: +x,-x,+y,-y,+z,-z, gravity (default: the 6 "
                 "directions)")
      ->delimiter(',');
  cmd.add_option("--k", o.force_factor, "Test force = k x the object's weight")
      ->capture_default_str();
  cmd.add_flag("--passive-posture", a->passive_posture,
               "Posture actuators (closing_sign 0: a spread, a scissor) passive instead of holding the start posture");
  cmd.add_flag("--obstacles-in-tests", o.obstacles_in_tests,
               "Keep the table/obstacles colliding during the tests (default: only while closing), as `graspq "
               "simulate --obstacles-in-tests`: tells grasps that pin the object on the table from grasps that hold it");
  cmd.add_option("--max-displacement", o.max_displacement, "Success: displacement below this [m]")
      ->capture_default_str();
  cmd.add_option("--max-rotation", o.max_rotation, "Success: rotation below this [rad]")
      ->capture_default_str();
  cmd.add_option("--close-time", o.close_time, "Closing time, gravity off [s]")
      ->capture_default_str();
  cmd.add_option("--settle-time", o.settle_time, "Settling time after closing [s]")
      ->capture_default_str();
  cmd.add_option("--test-time", o.test_time, "Duration of each test [s]")->capture_default_str();
  cmd.add_option("--timestep", o.timestep, "MuJoCo timestep [s]")->capture_default_str();
}

}  // namespace

void RegisterStudyValidationCommand(CLI::App& study, CommandAction* selected) {
  auto* cmd = study.add_subcommand("validation",
                                   "The measures against physics: plan K diverse force-closure "
                                   "grasps per object, simulate each in MuJoCo, and "
                                   "report each measure's Spearman rho with the directions held "
                                   "and its top-k success (docs/validation.md)");
  auto a = std::make_shared<ValidationArgs>();
  a->request.grasps = 30;
  a->request.time = 600.0;  // the sample budget ends the search (reproducible)
  a->request.refine = false;
  a->request.approach = false;
  cmd->add_option("--out", a->out_dir, "Output directory (created if needed)")->required();
  cmd->add_option("--hand", a->hand, "Hand URDF (default: the bundled adaptive_gripper_3f)");
  cmd->add_option("--sidecar", a->sidecar, "Actuation sidecar YAML (default: beside the URDF)");
  AddPackagePathOption(*cmd, &a->package_path);
  cmd->add_option("--objects", a->objects,
                  std::string("Objects, comma-separated: mesh files or generated objects "
                              "(sphere:R, box:XxYxZ, ...); default: the bundled ") +
                      kDefaultObjects)
      ->delimiter(',');
  AddObjectLoadOptions(*cmd, &a->object_load);
  cmd->add_option("--grasps", a->request.grasps, "Distinct grasps planned per object")
      ->capture_default_str();
  cmd->add_option("--samples", a->request.samples, "Planner sample budget per object")
      ->capture_default_str();
  cmd->add_option("--time", a->request.time,
                  "Planner time limit per object [s] (a backstop: the sample budget "
                  "should end the search)")
      ->capture_default_str();
  cmd->add_option("--seed", a->request.seed, "Planner seed")->capture_default_str();
  cmd->add_option("--threads", a->request.threads,
                  "Worker threads (0: all cores; results do not depend on it)");
  cmd->add_option("--friction", a->request.friction,
                  "Friction coefficient of the measures and the simulation")
      ->capture_default_str();
  cmd->add_option("--top-k", a->top_k, "k values of the top-k success rates (default 1,5,10)")
      ->delimiter(',');
  cmd->add_option("--pgr-budget", a->pgr_budget, "PCR evaluations of each PGR search (0: no cap)")
      ->capture_default_str();
  AddSimulationOptions(*cmd, a.get());
  cmd->add_option("--start", a->start,
                  "Simulation start posture: open (the hand's open posture, as `graspq simulate`) "
                  "or preshape (the planner's pre-shape of each grasp)")
      ->check(CLI::IsMember({"open", "preshape"}))
      ->capture_default_str();
  cmd->add_flag("--no-plots", a->no_plots, "Write the CSV and JSON files only");
  cmd->add_option("--plot-script", a->plot_script,
                  "gnuplot script (default: the bundled scripts/plot_validation.gp)");
  cmd->add_option("--test-fail-grasp", a->test_fail_grasp,
                  "Fault injection for tests: grasp N's simulation fails")
      ->group("");  // hidden
  AddFormatOption(*cmd, &a->format);
  cmd->callback([selected, a]() {
    *selected = [a](const CommandContext& ctx) { return RunValidation(*a, ctx); };
  });
}

}  // namespace graspq::app
