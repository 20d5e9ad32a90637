#pragma once
/// \file
/// All-or-nothing output: results are written to a temporary file beside the target and renamed into
/// place, so a failure never leaves a half-written file.

#include <string>

namespace graspq::app {

/// Writes `text` to `path` atomically (temp file + rename). Throws InputError naming the path on failure.
void WriteFileAtomically(const std::string& path, const std::string& text);

/// Reads a whole file (or stdin when path is "-"). Throws InputError naming the path if unreadable.
std::string ReadFileOrStdin(const std::string& path);

}  // namespace graspq::app
