#pragma once
/// \file
/// How CLI subcommands plug into the `graspq` tool. Each subcommand lives in its own file
/// (apps/commands/<name>.cc) with one Register function; main.cc calls them all.
///
/// Exit codes: 0 success, 2 bad usage or bad input (graspq::InputError, CLI11 parse errors),
/// 1 internal failure, 3 completed with failures (`graspq rank`: some candidates failed and are recorded
/// as such; every other result is in the outputs). Data goes to stdout (JSON by default, `--format table` for people);
/// errors go to stderr. A command builds its whole output before printing it, so a failure
/// never leaves half a document on stdout or in an --out file.

#include <functional>
#include <iosfwd>
#include <string>

#include <CLI/CLI.hpp>

namespace graspq::app {

/// Streams and terminal facts handed to a running command.
struct CommandContext {
  std::ostream* out = nullptr;  ///< stdout
  std::ostream* err = nullptr;  ///< stderr (progress bars, warnings)
  bool err_is_tty = false;      ///< show a progress bar only on a terminal
};

/// The action a parsed subcommand runs; returns the exit code.
using CommandAction = std::function<int(const CommandContext&)>;

/// Each Register* adds a subcommand to `app` and, when that subcommand is parsed, sets `*selected`
/// to its action (which captures the parsed options).
void RegisterScoreCommand(CLI::App& app, CommandAction* selected);
void RegisterHandCommand(CLI::App& app, CommandAction* selected);
void RegisterObjectCommand(CLI::App& app, CommandAction* selected);
void RegisterPlanCommand(CLI::App& app, CommandAction* selected);
void RegisterRankCommand(CLI::App& app, CommandAction* selected);
void RegisterCompareActuationCommand(CLI::App& app, CommandAction* selected);
void RegisterStudyCommand(CLI::App& app, CommandAction* selected);
/// `study validation`, added to the `study` subcommand by RegisterStudyCommand (study_validation.cc).
void RegisterStudyValidationCommand(CLI::App& study, CommandAction* selected);
void RegisterViewCommand(CLI::App& app, CommandAction* selected);
void RegisterDatasetCommand(CLI::App& app, CommandAction* selected);
void RegisterSimulateCommand(CLI::App& app, CommandAction* selected);

/// Output formats shared by the subcommands.
enum class OutputFormat { kJson, kTable };

/// Adds the standard `--format json|table` option bound to `*format`.
void AddFormatOption(CLI::App& cmd, OutputFormat* format);

}  // namespace graspq::app
