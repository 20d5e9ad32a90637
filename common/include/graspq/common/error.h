#pragma once
/// \file
/// graspq's error tiers (after Drake):
///  1. Bad input from a user or a file throws graspq::InputError with the offending values and the
///     file/field named (GRASPQ_THROW_UNLESS, armed in every build type).
///  2. A broken internal invariant throws graspq::InternalError (GRASPQ_DEMAND); the CLI maps it to exit 1.
///  3. Expected outcomes ("not force closure", "budget reached") are data in result structs, never exceptions.

#include <sstream>
#include <stdexcept>
#include <string>

namespace graspq {

/// Bad input: a value, a file or an option a user gave is wrong. The message names what and where.
class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& what) : std::invalid_argument(what) {}
};

/// A broken internal invariant or a third-party failure that is not the user's fault.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what) : std::logic_error(what) {}
};

namespace internal {
/// Concatenates any streamable arguments into one message.
template <typename... Args>
std::string Concat(const Args&... args) {
  std::ostringstream out;
  out.precision(17);
  (out << ... << args);
  return out.str();
}
}  // namespace internal

}  // namespace graspq

/// Throws graspq::InputError with the streamed message unless `cond` holds. Armed in release builds.
#define GRASPQ_THROW_UNLESS(cond, ...)                                 \
  do {                                                                 \
    if (!(cond)) {                                                     \
      throw ::graspq::InputError(::graspq::internal::Concat(__VA_ARGS__)); \
    }                                                                  \
  } while (false)

/// Throws graspq::InternalError unless `cond` holds: for invariants that must never fail.
#define GRASPQ_DEMAND(cond, ...)                                                             \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      throw ::graspq::InternalError(::graspq::internal::Concat(                              \
          __FILE__, ":", __LINE__, ": invariant '", #cond, "' failed: ", ##__VA_ARGS__));    \
    }                                                                                        \
  } while (false)
