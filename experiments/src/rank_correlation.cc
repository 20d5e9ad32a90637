#include "graspq/experiments/rank_correlation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

#include "graspq/common/error.h"

namespace graspq::experiments {
namespace {

void CheckNotNan(const std::vector<double>& v, const char* what) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    GRASPQ_THROW_UNLESS(!std::isnan(v[i]), what, "[", i, "] is NaN");
  }
}

}  // namespace

std::vector<double> AverageRanks(const std::vector<double>& values) {
  CheckNotNan(values, "ranks: value");
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> r(values.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * static_cast<double>(i + j) + 1.0;
    i = j + 1;
  }
  return r;
}

double SpearmanCorrelation(const std::vector<double>& a, const std::vector<double>& b) {
  GRASPQ_THROW_UNLESS(a.size() == b.size(), "Spearman: sizes differ (", a.size(), " and ", b.size(),
                      ")");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (a.size() < 2) {
    CheckNotNan(a, "Spearman: a");
    CheckNotNan(b, "Spearman: b");
    return nan;
  }
  const std::vector<double> ra = AverageRanks(a), rb = AverageRanks(b);
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / n;
  const double mb = std::accumulate(rb.begin(), rb.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  if (!(saa > 0) || !(sbb > 0)) return nan;
  return std::clamp(sab / std::sqrt(saa * sbb), -1.0, 1.0);
}

double TopKMean(const std::vector<double>& score, const std::vector<double>& outcome,
                std::size_t k) {
  GRASPQ_THROW_UNLESS(k >= 1, "top-k: k must be >= 1, got ", k);
  GRASPQ_THROW_UNLESS(score.size() == outcome.size(), "top-k: sizes differ (", score.size(),
                      " and ", outcome.size(), ")");
  CheckNotNan(score, "top-k: score");
  if (score.empty()) return std::numeric_limits<double>::quiet_NaN();
  k = std::min(k, score.size());
  std::vector<double> sorted = score;
  std::sort(sorted.begin(), sorted.end(), std::greater<double>());
  const double cut = sorted[k - 1];
  double above_sum = 0, tied_sum = 0;
  std::size_t above = 0, tied = 0;
  for (std::size_t i = 0; i < score.size(); ++i) {
    if (score[i] > cut) {
      above_sum += outcome[i];
      ++above;
    } else if (score[i] == cut) {
      tied_sum += outcome[i];
      ++tied;
    }
  }
  const double places = static_cast<double>(k - above);  // left for the tied items (1 … tied)
  return (above_sum + tied_sum * places / static_cast<double>(tied)) / static_cast<double>(k);
}

}  // namespace graspq::experiments
