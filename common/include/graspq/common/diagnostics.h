#pragma once
/// \file
/// The one replaceable sink for library diagnostics. The library never prints: code that wants to tell
/// something (a repair done, a fallback taken) calls sink->Report(...) on a sink passed in by the caller.

#include <string>

namespace graspq {

/// Severity of a diagnostic message.
enum class Severity { kInfo, kWarning };

/// Receives diagnostics. Implementations must be thread-safe if shared across threads.
class DiagnosticSink {
 public:
  virtual ~DiagnosticSink() = default;
  /// Called with a message; `where` names the component ("objects.repair", "planner", ...).
  virtual void Report(Severity severity, const std::string& where, const std::string& message) = 0;
};

/// A sink that discards everything (the default where none is given).
class NullSink final : public DiagnosticSink {
 public:
  void Report(Severity, const std::string&, const std::string&) override {}
};

}  // namespace graspq
