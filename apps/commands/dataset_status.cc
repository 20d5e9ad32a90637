// `graspq dataset status DIR [--tasks N]`: done / failed / missing / corrupted / foreign per job, stray files,
// grasps so far, throughput, and the Slurm array indices to resubmit. JSON (default) or a table; exit 0 when
// the dataset is complete, 3 otherwise.
#include <iomanip>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands/dataset_commands.h"
#include "graspq/dataset/status.h"
#include "io/reproducer.h"

namespace graspq::app {
namespace {

std::string IndexList(const std::vector<std::size_t>& v) {
  std::string s;
  for (const std::size_t i : v) s += (s.empty() ? "" : ",") + std::to_string(i);
  return s;
}

nlohmann::json StatusJson(const dataset::DatasetStatus& s) {
  nlohmann::json jobs = nlohmann::json::array();
  for (const auto& j : s.jobs) {
    jobs.push_back({{"index", j.job.index}, {"key", j.job.key}, {"state", j.state}, {"grasps", j.grasps},
                    {"seconds", j.seconds}, {"shard", j.shard}, {"file", j.file}, {"detail", j.detail}});
  }
  nlohmann::json strays = nlohmann::json::array();
  for (const auto& f : s.strays) strays.push_back({{"file", f.file}, {"problem", f.problem}});
  return {{"manifest_id", s.index.manifest_id},
          {"manifest_file", s.index.manifest_file},
          {"complete", s.Complete()},
          {"jobs_total", s.jobs.size()},
          {"done", s.done},
          {"failed", s.failed},
          {"missing", s.missing},
          {"corrupted", s.corrupted},
          {"foreign", s.foreign},
          {"grasps", s.grasps},
          {"job_seconds", s.seconds},
          {"grasps_per_second", s.grasps_per_second},
          {"tasks", s.tasks},
          {"resubmit_array_indices", s.resubmit},
          {"jobs", jobs},
          {"stray_files", strays}};
}

std::string StatusTable(const dataset::DatasetStatus& s) {
  std::ostringstream t;
  t << "dataset " << s.index.manifest_file << " (id " << s.index.manifest_id << "): " << s.done << "/" << s.jobs.size()
    << " done, " << s.failed << " failed, " << s.missing << " missing, " << s.corrupted << " corrupted, " << s.foreign
    << " foreign\n";
  t << "grasps " << s.grasps << ", " << std::setprecision(4) << s.grasps_per_second << " grasps/s per job process ("
    << s.seconds << " s of jobs)\n";
  for (const auto& j : s.jobs) {
    t << "  " << std::setw(4) << j.job.index << "  " << std::left << std::setw(10) << j.state << std::setw(40)
      << j.job.key << std::right << std::setw(4) << j.grasps << " grasps";
    if (!j.detail.empty()) t << "  " << j.detail;
    t << "\n";
  }
  for (const auto& f : s.strays) t << "  stray file " << f.file << ": " << f.problem << "\n";
  if (s.tasks > 0 && !s.resubmit.empty()) {
    t << "resubmit: sbatch --array=" << IndexList(s.resubmit) << " <the dataset's sbatch script> (N = " << s.tasks
      << ")\n";
  } else if (s.tasks == 0 && s.done < s.jobs.size()) {
    t << "resubmit: unknown shard count (pass --tasks N), or rerun `graspq dataset plan` without --shard\n";
  }
  return t.str();
}

}  // namespace

void AddDatasetStatusCommand(CLI::App& dataset, CommandAction* selected) {
  auto* cmd = dataset.add_subcommand("status", "Done / failed / missing jobs of a dataset directory, grasps so far, "
                                               "throughput, and the array indices to resubmit");
  struct Args {
    std::string dir;
    std::size_t tasks = 0;
    OutputFormat format = OutputFormat::kJson;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("dir", a->dir, "Dataset directory (graspq dataset plan --out)")->required();
  cmd->add_option("--tasks", a->tasks, "Shard count N of the array (default: as recorded in the job files)");
  AddFormatOption(*cmd, &a->format);
  cmd->callback([selected, a]() {
    *selected = [a](const CommandContext& ctx) -> int {
      const dataset::DatasetStatus s = dataset::ScanDataset(a->dir, a->tasks);
      *ctx.out << (a->format == OutputFormat::kTable ? StatusTable(s) : StatusJson(s).dump(2) + "\n");
      return s.Complete() ? 0 : kExitCompletedWithFailures;
    };
  });
}

}  // namespace graspq::app
