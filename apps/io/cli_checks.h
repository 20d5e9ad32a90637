#pragma once
/// \file
/// Option checks for the CLI with messages a user can act on: CLI11's PositiveNumber / NonNegativeNumber /
/// Range report "Value 0 not in range 0.000000 to 1797693…" (the largest double, 309 digits); these say
/// "--samples: must be > 0, got 0". Each call builds a fresh validator (no shared state).

#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

namespace graspq::app {

namespace detail {
/// A CLI11 validator from a predicate on the option's value as a double and the requirement it states.
template <typename Pred>
CLI::Validator NumberCheck(const std::string& name, const std::string& requirement, Pred ok) {
  return CLI::Validator(
      [requirement, ok](std::string& text) -> std::string {
        double x = 0;
        if (!CLI::detail::lexical_cast(text, x)) return "expected a number, got \"" + text + "\"";
        return ok(x) ? std::string() : "must be " + requirement + ", got " + text;
      },
      name);
}
}  // namespace detail

/// > 0.
inline CLI::Validator Positive() {
  return detail::NumberCheck("POSITIVE", "> 0", [](double x) { return x > 0; });
}
/// ≥ 0.
inline CLI::Validator NonNegative() {
  return detail::NumberCheck("NONNEGATIVE", ">= 0", [](double x) { return x >= 0; });
}
/// In [lo, hi], or [lo, hi) when `open_upper`.
inline CLI::Validator InRange(double lo, double hi, bool open_upper = false) {
  std::ostringstream requirement;
  requirement << "in [" << lo << ", " << hi << (open_upper ? ")" : "]");
  return detail::NumberCheck(requirement.str(), requirement.str(), [lo, hi, open_upper](double x) {
    return x >= lo && (open_upper ? x < hi : x <= hi);
  });
}

}  // namespace graspq::app
