#include "graspq/experiments/progress.h"

#include <cmath>
#include <algorithm>
#include <cstdio>

namespace graspq::experiments {

std::string FormatDuration(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%lds", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  }
  return buf;
}

std::string FormatProgress(std::size_t done, std::size_t total, double seconds, int width) {
  std::string out;
  if (total > 0) {
    const std::size_t w = static_cast<std::size_t>(width < 1 ? 1 : width);
    const std::size_t filled = std::min(w, w * done / total);
    out = "[" + std::string(filled, '#') + std::string(w - filled, ' ') + "] ";
  }
  out += std::to_string(done);
  if (total > 0) out += "/" + std::to_string(total);
  const double rate = seconds > 0.0 ? static_cast<double>(done) / seconds : 0.0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "  %.1f/s", rate);
  out += buf;
  if (total > 0) {
    out += "  ETA " + (done > 0 && rate > 0.0 ? FormatDuration(static_cast<double>(total - std::min(done, total)) / rate)
                                              : std::string("?"));
  }
  std::snprintf(buf, sizeof buf, "  %.1f s", seconds);
  out += buf;
  return out;
}

}  // namespace graspq::experiments
