#pragma once
/// \file
/// The record of a gnuplot run in a command's output (`plots` object) and its warnings on stderr.

#include <cstddef>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "graspq/experiments/resources.h"

namespace graspq::app {

/// {"made", "command", "exit_code", "log", "files"}: made = gnuplot ran, exited 0 and wrote all
/// `expected_count` files. Warns on `err` when it could not start (adding `not_made_note`, e.g.
/// "(CSV files are written)") or failed (pointing at its log). Plots are never an error.
nlohmann::json PlotReport(const experiments::PlotRun& run, std::size_t expected_count, std::ostream& err,
                          const std::string& not_made_note = "");

}  // namespace graspq::app
