#pragma once
/// \file
/// Fixed-size Eigen aliases used across graspq::quality.

#include <Eigen/Core>

namespace graspq::quality {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
/// 6 × n matrix of wrenches (one column per wrench).
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

}  // namespace graspq::quality
