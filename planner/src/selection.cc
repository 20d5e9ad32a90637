#include "graspq/planner/selection.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "graspq/common/error.h"

namespace graspq::planner {

double PoseDistance(const Eigen::Isometry3d& X_a, const Eigen::Isometry3d& X_b, double length_scale) {
  GRASPQ_THROW_UNLESS(std::isfinite(length_scale) && length_scale >= 0,
                      "pose distance: length_scale must be finite and >= 0, got ", length_scale);
  const double dp = (X_a.translation() - X_b.translation()).norm();
  const Eigen::Matrix3d R = X_a.linear().transpose() * X_b.linear();
  const double c = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  // acos loses precision near 0; use atan2 of the axis vector norm and the cosine.
  const Eigen::Vector3d axis(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double angle = std::atan2(0.5 * axis.norm(), c);
  return dp + length_scale * angle;
}

std::vector<std::size_t> RankByScore(const std::vector<double>& scores) {
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const bool fa = std::isfinite(scores[a]), fb = std::isfinite(scores[b]);
    if (fa != fb) return fa;
    if (!fa) return false;
    return scores[a] > scores[b];
  });
  return order;
}

std::vector<std::size_t> SelectDistinctTopK(const std::vector<double>& scores,
                                            const std::function<double(std::size_t, std::size_t)>& distance,
                                            std::size_t k, double min_distance) {
  GRASPQ_THROW_UNLESS(min_distance >= 0, "distinct selection: min_distance must be >= 0, got ", min_distance);
  std::vector<std::size_t> kept;
  if (k == 0) return kept;
  for (std::size_t i : RankByScore(scores)) {
    if (!std::isfinite(scores[i])) break;
    bool distinct = true;
    for (std::size_t j : kept) {
      if (distance(i, j) < min_distance) {
        distinct = false;
        break;
      }
    }
    if (!distinct) continue;
    kept.push_back(i);
    if (kept.size() == k) break;
  }
  return kept;
}

}  // namespace graspq::planner
