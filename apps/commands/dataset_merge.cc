// `graspq dataset merge DIR --out FILE.h5 [--allow-failed]`: one HDF5 file of a complete dataset
// (graspq/dataset/merge.h); exit 2 naming every gap, duplicate, corrupted or foreign file.
#include <memory>

#include <nlohmann/json.hpp>

#include "commands/dataset_commands.h"
#include "graspq/dataset/merge.h"

namespace graspq::app {

void AddDatasetMergeCommand(CLI::App& dataset, CommandAction* selected) {
  auto* cmd = dataset.add_subcommand("merge", "Merge a complete dataset directory into one HDF5 file (refuses gaps, "
                                              "duplicates, corrupted files and files of another manifest)");
  struct Args {
    std::string dir, out;
    dataset::MergeOptions options;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("dir", a->dir, "Dataset directory")->required();
  cmd->add_option("--out", a->out, "Merged HDF5 file (written atomically)")->required();
  cmd->add_flag("--allow-failed", a->options.allow_failed, "Merge failed jobs too (status failed, no grasps)");
  cmd->callback([selected, a]() {
    *selected = [a](const CommandContext& ctx) -> int {
      const dataset::MergeSummary m = dataset::MergeDataset(a->dir, a->out, a->options);
      *ctx.out << nlohmann::json{{"out", a->out}, {"jobs", m.jobs}, {"failed", m.failed}, {"grasps", m.grasps}}.dump(2)
               << "\n";
      return 0;
    };
  });
}

}  // namespace graspq::app
