// `graspq dataset slurm MANIFEST --out DIR --tasks N [--submit] [--partition P] [--time T] [--cpus C] [--mem M]`:
// checks the manifest like `dataset plan`, writes an sbatch job-array script (one array task per shard, each
// running `graspq dataset plan --shard $SLURM_ARRAY_TASK_ID/N`) and, with --submit, submits it with sbatch.
// docs/formats/dataset.md ("Slurm") describes requeue and resubmitting only the missing shards.
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands/dataset_commands.h"
#include "commands/dataset_request.h"
#include "graspq/common/error.h"
#include "graspq/dataset/jobs.h"
#include "graspq/dataset/run.h"
#include "io/output.h"
#include "io/cli_checks.h"

namespace graspq::app {
namespace {

namespace fs = std::filesystem;

struct SlurmArgs {
  std::string manifest, out, script;
  std::size_t tasks = 0;
  bool submit = false;
  std::string partition, time, mem;
  int cpus = 1;
  std::string graspq;  // the binary the tasks run (default: this one)
};

// A word for bash: single-quoted, with ' written as '\''.
std::string Quote(const std::string& s) {
  std::string q = "'";
  for (const char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// Slurm options are one token each: refuse anything that would break the #SBATCH line.
std::string SlurmValue(const std::string& v, const std::string& option) {
  for (const char ch : v) {
    GRASPQ_THROW_UNLESS(ch != '\n' && ch != ' ' && ch != '\t' && ch != '\'' && ch != '"', option, ": '", v,
                        "' is not a single Slurm value");
  }
  return v;
}

std::string SelfPath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("graspq") : p.string();
}

std::string Script(const SlurmArgs& a, const std::string& name) {
  const std::string dir = fs::absolute(a.out).lexically_normal().string();
  const std::string manifest = fs::absolute(a.manifest).lexically_normal().string();
  const std::string n = std::to_string(a.tasks);
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# graspq dataset: " << a.tasks << " array tasks over " << manifest << " into " << dir << ".\n"
    << "# Written by `graspq dataset slurm`. Each task plans shard $SLURM_ARRAY_TASK_ID/" << n
    << " and skips its jobs that are\n"
    << "# already done, so a requeued or resubmitted task resumes. After the array ends:\n"
    << "#   graspq dataset status " << Quote(dir) << " --format table   # prints the array indices to resubmit\n"
    << "#   sbatch --array=I,J " << Quote(fs::absolute(a.script).lexically_normal().string())
    << "             # only the missing shards\n"
    << "#   graspq dataset merge " << Quote(dir) << " --out dataset.h5\n"
    << "#SBATCH --job-name=" << SlurmValue("graspq-" + name, "name") << "\n"
    << "#SBATCH --array=0-" << a.tasks - 1 << "\n"
    << "#SBATCH --cpus-per-task=" << a.cpus << "\n"
    << "#SBATCH --output=" << SlurmValue(dir + "/slurm/%A_%a.out", "--out") << "\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --requeue\n";
  if (!a.time.empty()) s << "#SBATCH --time=" << SlurmValue(a.time, "--time") << "\n";
  if (!a.mem.empty()) s << "#SBATCH --mem=" << SlurmValue(a.mem, "--mem") << "\n";
  if (!a.partition.empty()) s << "#SBATCH --partition=" << SlurmValue(a.partition, "--partition") << "\n";
  s << "set -euo pipefail\n"
    << "exec " << Quote(a.graspq.empty() ? SelfPath() : a.graspq) << " dataset plan " << Quote(manifest) << " --out "
    << Quote(dir) << " --shard \"${SLURM_ARRAY_TASK_ID}/" << n << "\" --threads \"${SLURM_CPUS_PER_TASK:-" << a.cpus
    << "}\"\n";
  return s.str();
}

// Runs `sbatch --parsable SCRIPT`; returns the job id it prints.
std::string Submit(const std::string& script) {
  const std::string cmd = "sbatch --parsable " + Quote(script) + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(cmd.c_str(), "r"), ::pclose);
  GRASPQ_THROW_UNLESS(pipe != nullptr, "--submit: cannot run sbatch");
  std::string out;
  std::array<char, 256> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe.get()) != nullptr) out += buf.data();
  const int status = ::pclose(pipe.release());
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  GRASPQ_THROW_UNLESS(status == 0, "--submit: sbatch ", script, " failed (exit status ", status, "): ", out);
  return out.substr(0, out.find(';'));  // "jobid[;cluster]"
}

}  // namespace

void AddDatasetSlurmCommand(CLI::App& dataset, CommandAction* selected) {
  auto* cmd = dataset.add_subcommand(
      "slurm", "Write an sbatch job-array script (one task per shard) for a manifest; --submit submits it");
  auto a = std::make_shared<SlurmArgs>();
  cmd->add_option("manifest", a->manifest, "Dataset manifest (JSON)")->required();
  cmd->add_option("--out", a->out, "Dataset directory the tasks write (shared file system)")->required();
  cmd->add_option("--tasks", a->tasks, "Array tasks N (shard I of N each)")->required()->check(app::Positive());
  cmd->add_option("--script", a->script, "Where the script goes (default DIR/slurm/dataset.sbatch)");
  cmd->add_flag("--submit", a->submit, "Submit the script with sbatch and print the job id");
  cmd->add_option("--partition", a->partition, "#SBATCH --partition");
  cmd->add_option("--time", a->time, "#SBATCH --time (e.g. 02:00:00)");
  cmd->add_option("--cpus", a->cpus, "#SBATCH --cpus-per-task (also the planner threads)")->check(app::Positive());
  cmd->add_option("--mem", a->mem, "#SBATCH --mem (e.g. 4G)");
  cmd->add_option("--graspq", a->graspq, "The graspq binary the tasks run (default: this one)");
  cmd->callback([selected, a]() {
    *selected = [a](const CommandContext& ctx) -> int {
      const dataset::Manifest manifest = dataset::ParseManifest(a->manifest);
      const std::vector<dataset::Job> jobs = dataset::ExpandJobs(manifest);
      PlanRequestFromManifest(nlohmann::json::parse(manifest.planner_json), manifest.file + ": planner");
      dataset::PrepareDatasetDir(a->out, manifest, jobs);
      if (a->script.empty()) a->script = (fs::path(a->out) / "slurm" / "dataset.sbatch").string();
      std::error_code ec;
      fs::create_directories(fs::path(a->out) / "slurm", ec);
      GRASPQ_THROW_UNLESS(!ec, a->out, "/slurm: cannot create (", ec.message(), ")");
      if (a->tasks > jobs.size()) {
        *ctx.err << "graspq dataset slurm: warning: " << a->tasks << " tasks for " << jobs.size()
                 << " jobs: some tasks have nothing to do\n";
      }
      std::string name = manifest.name.empty() ? "dataset" : manifest.name;
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_' && ch != '.') ch = '-';
      }
      WriteFileAtomically(a->script, Script(*a, name));
      ::chmod(a->script.c_str(), 0755);
      nlohmann::json doc = {{"script", a->script}, {"tasks", a->tasks}, {"jobs", jobs.size()},
                            {"manifest_id", dataset::ManifestId(manifest, jobs)}, {"submitted", false}};
      if (a->submit) {
        doc["job_id"] = Submit(a->script);
        doc["submitted"] = true;
      }
      *ctx.out << doc.dump(2) << "\n";
      return 0;
    };
  });
}

}  // namespace graspq::app
