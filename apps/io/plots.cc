#include "io/plots.h"

namespace graspq::app {

nlohmann::json PlotReport(const experiments::PlotRun& run, std::size_t expected_count, std::ostream& err,
                          const std::string& not_made_note) {
  const bool complete = run.ran && run.exit_code == 0 && run.outputs.size() == expected_count;
  if (!run.ran) {
    err << "graspq: warning: gnuplot could not be started; no plots were made"
        << (not_made_note.empty() ? "" : " " + not_made_note) << "\n";
  } else if (!complete) {
    err << "graspq: warning: gnuplot failed (exit " << run.exit_code << "); see " << run.log_path << "\n";
  }
  return {{"made", complete},
          {"command", run.command},
          {"exit_code", run.exit_code},
          {"log", run.log_path},
          {"files", run.outputs}};
}

}  // namespace graspq::app
