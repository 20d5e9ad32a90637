#include "graspq/experiments/resources.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>

#include "graspq/common/error.h"

extern char** environ;

namespace graspq::experiments {
namespace {

std::vector<std::string> SearchDirs(const char* env, const std::string& source_sub, const std::string& install_sub) {
  std::vector<std::string> dirs;
  if (const char* e = std::getenv(env); e != nullptr && *e != '\0') dirs.push_back(e);
  dirs.push_back(std::string(GRASPQ_SOURCE_DIR) + "/" + source_sub);
  dirs.push_back(std::string(GRASPQ_INSTALL_DATADIR) + "/graspq" + install_sub);
  return dirs;
}

std::string Find(const std::vector<std::string>& dirs, const std::string& relative, const char* what) {
  for (const auto& d : dirs) {
    const std::filesystem::path p = std::filesystem::path(d) / relative;
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) return std::filesystem::absolute(p).lexically_normal().string();
  }
  std::string list;
  for (const auto& d : dirs) list += (list.empty() ? "" : ", ") + d;
  throw InputError(internal::Concat("bundled ", what, " '", relative, "' not found in: ", list));
}

}  // namespace

std::vector<std::string> DataSearchDirs() { return SearchDirs("GRASPQ_DATA_DIR", "data", ""); }

std::string FindDataFile(const std::string& relative) { return Find(DataSearchDirs(), relative, "data file"); }

std::string FindScriptFile(const std::string& name) {
  return Find(SearchDirs("GRASPQ_SCRIPTS_DIR", "scripts", "/scripts"), name, "script");
}

PlotRun RunGnuplot(const std::string& script, const std::vector<std::pair<std::string, std::string>>& variables,
                   const std::string& log_path, const std::vector<std::string>& expected_outputs) {
  std::string assignments;
  for (const auto& [name, value] : variables) {
    GRASPQ_THROW_UNLESS(value.find('\'') == std::string::npos, "plot variable ", name, " = \"", value,
                        "\" must not contain a single quote");
    assignments += name + "='" + value + "';";
  }
  PlotRun run;
  run.log_path = log_path;
  run.command = "gnuplot -e \"" + assignments + "\" " + script;
  std::vector<std::string> args = {"gnuplot", "-e", assignments, script};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc == 0) {
    run.ran = true;
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
      if (errno != EINTR) break;
    }
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  for (const auto& f : expected_outputs) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(f, ec) && std::filesystem::file_size(f, ec) > 0) run.outputs.push_back(f);
  }
  return run;
}

}  // namespace graspq::experiments
