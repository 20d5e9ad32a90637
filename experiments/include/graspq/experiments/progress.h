#pragma once
/// \file
/// The text of a terminal progress bar with throughput and estimated time to completion (`graspq rank`).

#include <cstddef>
#include <string>

namespace graspq::experiments {

/// "[#####     ] done/total  R/s  ETA T  elapsed s" for `done` of `total` items after `seconds` of wall
/// time; the ETA is (total − done) / rate and is "?" before the first item. total = 0 means unknown
/// (no bar, no ETA). No line end and no carriage return.
std::string FormatProgress(std::size_t done, std::size_t total, double seconds, int width = 30);

/// A duration for people: "42s", "3m07s", "2h05m".
std::string FormatDuration(double seconds);

}  // namespace graspq::experiments
