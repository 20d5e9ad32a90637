#pragma once
/// \file
/// Finding graspq's bundled files (hands, objects, example schemes, plot scripts) from a build tree or an
/// installed prefix, and running the gnuplot scripts that draw the experiment figures.

#include <string>
#include <vector>

namespace graspq::experiments {

/// Directories searched for bundled data, in order: $GRASPQ_DATA_DIR (if set), the source tree's data/
/// (when run from a build tree), the installed <prefix>/share/graspq.
std::vector<std::string> DataSearchDirs();

/// Absolute path of the bundled data file `relative` (e.g. "hands/anthropomorphic20/anthropomorphic20.urdf").
/// Throws InputError naming the file and every directory searched if it is not found.
std::string FindDataFile(const std::string& relative);

/// Absolute path of the bundled script `name` (e.g. "plot_study.gp"): $GRASPQ_SCRIPTS_DIR, the source
/// tree's scripts/, <prefix>/share/graspq/scripts. Throws InputError if not found.
std::string FindScriptFile(const std::string& name);

/// Outcome of RunGnuplot.
struct PlotRun {
  bool ran = false;       ///< gnuplot was started.
  int exit_code = -1;     ///< Its exit code (-1 if it did not start or was killed).
  std::string command;    ///< The command line, for the record.
  std::string log_path;   ///< Where its stdout/stderr went.
  std::vector<std::string> outputs;  ///< Expected output files that exist afterwards.
};

/// Runs `gnuplot -e "<name>='<value>';…" script` with stdout and stderr sent to `log_path`, waits for it,
/// and reports which of `expected_outputs` exist afterwards. Values must not contain a single quote
/// (throws InputError). Never throws because gnuplot is missing: ran = false then.
PlotRun RunGnuplot(const std::string& script, const std::vector<std::pair<std::string, std::string>>& variables,
                   const std::string& log_path, const std::vector<std::string>& expected_outputs);

}  // namespace graspq::experiments
