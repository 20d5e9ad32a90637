#pragma once
/// \file
/// Ranking of candidate grasps: a wrist-pose distance and the greedy selection of the top-K grasps that
/// are pairwise distinct under that distance.

#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Geometry>

namespace graspq::planner {

/// Distance between two wrist poses: ‖p_a − p_b‖ + length_scale · θ(R_aᵀ R_b) [m], where θ ∈ [0, π] is the
/// rotation angle between the two orientations [rad] and `length_scale` [m/rad] converts it to metres.
/// Throws InputError if length_scale < 0 or not finite.
double PoseDistance(const Eigen::Isometry3d& X_a, const Eigen::Isometry3d& X_b, double length_scale);

/// Greedy distinct top-K: visits the items in decreasing score order (ties: lower index first) and keeps an
/// item unless distance(item, kept) < min_distance for an already kept one, until k are kept. Items whose
/// score is not finite are skipped. Returns the kept indices in rank order. Deterministic. Throws
/// InputError if min_distance < 0.
std::vector<std::size_t> SelectDistinctTopK(const std::vector<double>& scores,
                                            const std::function<double(std::size_t, std::size_t)>& distance,
                                            std::size_t k, double min_distance);

/// Order of the items by decreasing score, ties by lower index; non-finite scores last.
std::vector<std::size_t> RankByScore(const std::vector<double>& scores);

}  // namespace graspq::planner
