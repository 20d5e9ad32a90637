#pragma once
/// \file
/// Reading a rigid pose from JSON, in every form graspq writes or accepts: {"position": [x, y, z],
/// "quaternion_wxyz": [w, x, y, z]} (or "quaternion_xyzw", ROS order), and/or {"matrix": 4 rows of 4}.
/// graspq writes all three (plan, rank); when the matrix is present it is taken as written (after checking
/// that it is a rigid transform and agrees with the other fields within 1e-9), so a pose read back from
/// graspq's output is bit-identical to the one computed, and `graspq rank` passes poses on to
/// `graspq simulate` unchanged. Lengths in m.

#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace graspq::app {

/// The pose `j`; throws InputError naming `where` and the field if it is malformed, not rigid, or its
/// fields disagree.
Eigen::Isometry3d ReadPose(const nlohmann::json& j, const std::string& where);

}  // namespace graspq::app
