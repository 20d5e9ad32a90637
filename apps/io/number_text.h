#pragma once
/// \file
/// Numbers in option text ("0.1,0,0", "0.06x0.04x0.08"): the one parser behind every command-line list,
/// so that each command only says what its numbers mean and how to name a bad one.

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace graspq::app {

/// The finite number that the whole of `token` spells (std::stod: leading blanks allowed, nothing may
/// follow the number), or std::nullopt for an empty token, trailing text, inf, NaN or an out-of-range value.
inline std::optional<double> ParseFiniteNumber(const std::string& token) {
  if (token.empty()) return std::nullopt;
  try {
    std::size_t used = 0;
    const double x = std::stod(token, &used);
    if (used == token.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

/// `text` split at `separator` (std::getline: "a,b," gives "a", "b"; "" gives nothing).
inline std::vector<std::string> SplitList(const std::string& text, char separator) {
  std::vector<std::string> items;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, separator);) items.push_back(item);
  return items;
}

/// Every item of SplitList(text, separator) as a finite number, or std::nullopt if one is not.
inline std::optional<std::vector<double>> ParseNumberList(const std::string& text, char separator) {
  std::vector<double> v;
  for (const std::string& item : SplitList(text, separator)) {
    const std::optional<double> x = ParseFiniteNumber(item);
    if (!x) return std::nullopt;
    v.push_back(*x);
  }
  return v;
}

}  // namespace graspq::app
