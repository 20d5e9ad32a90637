#pragma once
// `graspq hand init URDF [--out SIDECAR] [--palm LINK] [--approach X,Y,Z]`: drafts an actuation sidecar.
#include <CLI/CLI.hpp>

#include "commands/command.h"

namespace graspq::app {

/// Adds `init` under the `hand` subcommand.
void RegisterHandInitCommand(CLI::App& hand, CommandAction* selected);

}  // namespace graspq::app
