// `graspq dataset ...`: grasp datasets at scale (graspq::dataset); the subcommands live in dataset_*.cc.
#include "commands/command.h"
#include "commands/dataset_commands.h"

namespace graspq::app {

void RegisterDatasetCommand(CLI::App& app, CommandAction* selected) {
  auto* cmd = app.add_subcommand("dataset",
                                 "Grasp datasets: plan a manifest's (object, hand) jobs into HDF5 files (sharded, "
                                 "resumable), check their status, merge them, run them as a Slurm job array");
  cmd->require_subcommand(1);
  AddDatasetPlanCommand(*cmd, selected);
  AddDatasetStatusCommand(*cmd, selected);
  AddDatasetMergeCommand(*cmd, selected);
  AddDatasetSlurmCommand(*cmd, selected);
}

}  // namespace graspq::app
