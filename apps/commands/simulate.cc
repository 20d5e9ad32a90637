// `graspq simulate RESULT`: physical validation of planned grasps in MuJoCo (graspq::simulation,
// docs/simulation.md). Reads a `graspq plan` output (commands/simulate_input.h), simulates the selected
// grasps one after another and writes the report (io/simulation_json.h).
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "commands/command.h"
#include "commands/simulate_input.h"
#include "graspq/common/error.h"
#include "graspq/simulation/grasp_simulation.h"
#include "graspq/simulation/mujoco_model.h"
#include "io/output.h"
#include "io/simulation_json.h"
#include "io/cli_checks.h"

namespace graspq::app {
namespace {

struct SimulateArgs {
  std::string result;
  std::string grasp = "all";
  std::string out;
  std::vector<std::string> tests;
  std::optional<double> friction;
  std::optional<int> condim;
  bool no_close = false;
  std::string start = "open";  ///< open | preshape
  bool passive_posture = false;
  simulation::SimulationOptions options;
  OutputFormat format = OutputFormat::kJson;
};

}  // namespace

void RegisterSimulateCommand(CLI::App& app, CommandAction* selected) {
  auto* cmd = app.add_subcommand(
      "simulate", "Validate planned grasps in MuJoCo: close the hand with its actuators' efforts, then push the "
                  "object along 6 directions (docs/simulation.md)");
  auto a = std::make_shared<SimulateArgs>();
  simulation::SimulationOptions& o = a->options;
  cmd->add_option("result", a->result, "A `graspq plan` output, a `graspq rank` ranked list with hand configurations (JSON; - for stdin) or a "
                  "dataset job file (DIR/jobs/KEY.h5)")->required();
  cmd->add_option("--grasp", a->grasp, "Grasp index (0-based, in the document's order) or all")->capture_default_str();
  cmd->add_option("--out", a->out, "Also write the JSON report to this file (atomically)");
  cmd->add_option("--friction", a->friction, "Contact friction mu (default: the plan's conventions.friction)")
      ->check(app::NonNegative());
  cmd->add_option("--condim", a->condim,
                  "MuJoCo contact dimension: 3 (friction cone) or 4 (+ torsional friction); default 4 for a "
                  "soft-finger plan, else 3")
      ->check(CLI::IsMember({3, 4}));
  cmd->add_option("--torsional-friction", o.torsional_friction, "condim 4: MuJoCo's torsional friction [m]")
      ->check(app::NonNegative())
      ->capture_default_str();
  cmd->add_option("--tests", a->tests, "Tests, comma-separated: +x,-x,+y,-y,+z,-z (force along a world axis), gravity")
      ->delimiter(',');
  cmd->add_option("--k", o.force_factor, "Test force = k x the object's weight")
      ->check(app::NonNegative())
      ->capture_default_str();
  cmd->add_option("--max-displacement", o.max_displacement, "Success: centre-of-mass displacement below this [m]")
      ->check(app::Positive())
      ->capture_default_str();
  cmd->add_option("--max-rotation", o.max_rotation, "Success: rotation below this [rad]")
      ->check(app::Positive())
      ->capture_default_str();
  cmd->add_option("--start", a->start,
                  "Start posture: open (the hand's open posture at the wrist pose) or preshape (the planner's "
                  "pre-shape, q_preshape, which its closing started from)")
      ->check(CLI::IsMember({"open", "preshape"}));
  cmd->add_flag("--passive-posture", a->passive_posture,
                "Posture actuators (closing_sign 0: a spread, a scissor) passive instead of holding the start posture");
  cmd->add_option("--close-time", o.close_time, "Closing time, gravity off [s]")
      ->check(app::NonNegative())
      ->capture_default_str();
  cmd->add_option("--settle-time", o.settle_time, "Settling time after closing [s]")
      ->check(app::NonNegative())
      ->capture_default_str();
  cmd->add_option("--test-time", o.test_time, "Duration of each test [s]")
      ->check(app::Positive())
      ->capture_default_str();
  cmd->add_option("--timestep", o.timestep, "MuJoCo timestep [s]")->check(app::Positive())->capture_default_str();
  cmd->add_option("--iterations", o.iterations, "MuJoCo solver iterations")
      ->check(app::Positive())
      ->capture_default_str();
  cmd->add_option("--cone", o.cone, "Friction cone: elliptic or pyramidal")
      ->check(CLI::IsMember({"elliptic", "pyramidal"}))
      ->capture_default_str();
  cmd->add_option("--hand-density", o.hand_density, "Density of the hand's links [kg/m^3]")
      ->check(app::Positive())
      ->capture_default_str();
  cmd->add_flag("--no-close", a->no_close, "Do not close the hand (open-hand test: every control 0)");
  cmd->add_flag("--obstacles-in-tests", o.obstacles_in_tests,
                "Keep the table/obstacles colliding during the tests (default: only while closing)");
  AddFormatOption(*cmd, &a->format);
  cmd->callback([selected, a]() {
    *selected = [a](const CommandContext& ctx) -> int {
      const auto t0 = std::chrono::steady_clock::now();
      const SimulationProblem problem = ReadSimulationInput(a->result, a->grasp);
      simulation::SimulationOptions options = a->options;
      options.hold_posture = !a->passive_posture;
      options.friction = a->friction.value_or(problem.friction);
      options.condim = a->condim.value_or(problem.contact_model == "soft_finger" ? 4 : 3);
      options.close = !a->no_close;
      if (!a->tests.empty()) options.tests = a->tests;
      options.Validate();  // before any simulation
      const simulation::MjcfCompiler compiler;  // serialises mj_loadXML (mujoco_model.h)
      std::vector<simulation::SimulationResult> results;
      for (const PlannedHandConfiguration& g : problem.grasps) {
        simulation::GraspConfiguration config;
        config.X_WH = g.X_WH;
        if (a->start == "preshape") {
          GRASPQ_THROW_UNLESS(g.q_preshape.size() == problem.hand->nq(), a->result, ": grasp ", g.index,
                              " has no q_preshape (a dataset job records none): --start preshape needs one");
          config.q_start = g.q_preshape;
        } else {
          config.q_start = problem.hand->open_posture;
        }
        results.push_back(simulation::SimulateGrasp(*problem.hand, problem.sim_object, problem.obstacles, config,
                                                    options, compiler));
      }
      const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      nlohmann::json report = SimulationReportJson(problem, options, results, total);
      if (a->start == "preshape") {
        report["conventions"]["start_posture"] = "the planner's pre-shape (each grasp's q_preshape) at the wrist pose";
      }
      const std::string text = report.dump(2) + "\n";
      if (!a->out.empty()) WriteFileAtomically(a->out, text);
      *ctx.out << (a->format == OutputFormat::kTable ? SimulationReportTable(report) : text);
      return 0;
    };
  });
}

}  // namespace graspq::app
