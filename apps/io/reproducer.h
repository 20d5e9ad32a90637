#pragma once
/// \file
/// Reproducer files of failed candidates, shared by every command whose failures stay local (`graspq rank`,
/// `plan`, `compare-actuation`, `study paper`): a candidate whose evaluation threw is recorded with status
/// "numerical_failure", its message and a file that reproduces it, the run goes on, and the command exits
/// with kExitCompletedWithFailures. docs/formats/candidates.md ("Failures") describes the records.

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace graspq::app {

/// Exit code of a command that completed but some candidates failed (each listed, with a reproducer).
inline constexpr int kExitCompletedWithFailures = 3;

/// "completed" or "completed with failures": the "result" field of the commands' summaries.
inline const char* CompletionName(bool any_failure) { return any_failure ? "completed with failures" : "completed"; }

/// Writes `doc` (2-space JSON) to `dir`/`file_name`, creating `dir` if needed, and returns the path.
/// Returns "" (and does not throw) if the file cannot be written: a failed reproducer must not end the run.
std::string WriteReproducerFile(const nlohmann::json& doc, const std::string& dir, const std::string& file_name);

/// Fault injection behind the hidden `--test-fail-contacts N` option of plan, compare-actuation and study
/// (for the tests of this failure handling): throws InternalError("injected failure: a grasp with N
/// contacts") when `contacts` == `n`; n < 0 never throws.
void InjectFailureIfContacts(int n, std::size_t contacts);

}  // namespace graspq::app
