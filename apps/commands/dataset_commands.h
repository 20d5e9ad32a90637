#pragma once
/// \file
/// `graspq dataset plan|status|merge|slurm` (docs/formats/dataset.md): each subcommand in its own file, added
/// to the `dataset` command by RegisterDatasetCommand (dataset.cc).

#include <CLI/CLI.hpp>

#include "commands/command.h"

namespace graspq::app {

/// `graspq dataset plan MANIFEST --out DIR [--shard I/N] [--threads n]` (dataset_plan.cc).
void AddDatasetPlanCommand(CLI::App& dataset, CommandAction* selected);
/// `graspq dataset status DIR [--tasks N]` (dataset_status.cc).
void AddDatasetStatusCommand(CLI::App& dataset, CommandAction* selected);
/// `graspq dataset merge DIR --out FILE.h5 [--allow-failed]` (dataset_merge.cc).
void AddDatasetMergeCommand(CLI::App& dataset, CommandAction* selected);
/// `graspq dataset slurm MANIFEST --out DIR --tasks N [--submit] ...` (dataset_slurm.cc).
void AddDatasetSlurmCommand(CLI::App& dataset, CommandAction* selected);

}  // namespace graspq::app
