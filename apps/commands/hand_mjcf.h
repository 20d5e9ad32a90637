#pragma once
// `graspq hand mjcf URDF [--sidecar S] [--pose P] [--out FILE.xml]`: the hand as a MuJoCo model
// (MJCF), checked by compiling it with MuJoCo before it is written.
#include <CLI/CLI.hpp>

#include "commands/command.h"

namespace graspq::app {

/// Adds `mjcf` under the `hand` subcommand.
void RegisterHandMjcfCommand(CLI::App& hand, CommandAction* selected);

}  // namespace graspq::app
