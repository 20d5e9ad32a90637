// `graspq score`: owned by the quality-core work (issue 3); replaced there with the full implementation.
#include "commands/command.h"
#include "graspq/common/error.h"

namespace graspq::app {
void RegisterScoreCommand(CLI::App& app, CommandAction* selected) {
  auto* cmd = app.add_subcommand("score", "Score a grasp (contacts JSON) with every quality measure");
  auto path = std::make_shared<std::string>();
  cmd->add_option("grasp", *path, "Grasp JSON file, or - for stdin")->required();
  cmd->callback([selected, path]() {
    *selected = [path](const CommandContext&) -> int {
      throw InternalError("score: not built yet");
    };
  });
}
}  // namespace graspq::app
