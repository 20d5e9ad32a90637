// The graspq command-line tool: parses arguments, calls the libraries, prints.
#include <unistd.h>

#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "commands/command.h"
#include "graspq/common/error.h"
#include "graspq/common/version.h"
#include "graspq/kinematics/backend.h"
#include "graspq/objects/backend.h"
#include "graspq/planner/backend.h"
#include "graspq/quality/backend.h"

namespace {

std::string VersionText() {
  std::string text = std::string("graspq ") + graspq::kVersion + "\n";
  std::map<std::string, std::string> all;
  for (const auto& m : {graspq::quality::BackendVersions(), graspq::kinematics::BackendVersions(),
                        graspq::objects::BackendVersions(), graspq::planner::BackendVersions()}) {
    all.insert(m.begin(), m.end());
  }
  for (const auto& [name, version] : all) text += "  " + name + " " + version + "\n";
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "graspq: plan and rank grasps for underactuated and synergy-driven hands with physically "
      "meaningful quality measures (Q_S, Q_F, Q_U, PCR, PGR)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", VersionText());

  graspq::app::CommandAction selected;
  graspq::app::RegisterScoreCommand(app, &selected);
  graspq::app::RegisterObjectCommand(app, &selected);
  graspq::app::RegisterHandCommand(app, &selected);
  graspq::app::RegisterStudyCommand(app, &selected);
  graspq::app::RegisterRankCommand(app, &selected);
  graspq::app::RegisterCompareActuationCommand(app, &selected);
  graspq::app::RegisterPlanCommand(app, &selected);
  graspq::app::RegisterViewCommand(app, &selected);
  graspq::app::RegisterDatasetCommand(app, &selected);
  graspq::app::RegisterSimulateCommand(app, &selected);
  // @register-more

  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->check_name(argv[1]);
    if (!known) {
      std::cerr << "graspq: unknown subcommand '" << argv[1] << "'; see graspq --help\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  if (!selected) {
    std::cerr << "graspq: no subcommand given; see graspq --help\n";
    return 2;
  }
  graspq::app::CommandContext ctx;
  ctx.out = &std::cout;
  ctx.err = &std::cerr;
  ctx.err_is_tty = ::isatty(STDERR_FILENO) != 0;
  try {
    return selected(ctx);
  } catch (const graspq::InputError& e) {
    std::cerr << "graspq: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "graspq: internal error: " << e.what() << "\n";
    return 1;
  }
}
