#pragma once
// Internal: singular value decomposition of 6 × K wrench matrices.

#include <Eigen/Core>

#include "graspq/quality/types.h"

namespace graspq::quality::internal {

/// Singular values (6, decreasing, zero-padded when K < 6) and the full 6 × 6 left singular vectors
/// of the 6 × K matrix M (K ≥ 0).
void LeftSingular6(const Eigen::MatrixXd& M, Vector6d* sigma, Matrix6d* U);

}  // namespace graspq::quality::internal
