#pragma once
/// \file
/// Poses in the JSON outputs: both quaternion orders, and the tool frame of `--tcp LINK[:x,y,z]`.
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "graspq/kinematics/hand_model.h"

namespace graspq::app {

/// What every pose object states about its quaternions (for the conventions block of an output).
extern const char* const kQuaternionConvention;

/// {"position", "quaternion_wxyz" (w, x, y, z: Eigen / SynGrasp order), "quaternion_xyzw" (x, y, z, w: ROS
/// geometry_msgs and tf2 order), "matrix" (4 x 4 rows)}. The quaternion has w ≥ 0.
nlohmann::json PoseJsonBothOrders(const Eigen::Isometry3d& X);

/// A tool centre point: a point fixed in a hand link.
struct ToolFrame {
  int link = 0;                                   ///< Index into HandModel::links.
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero();  ///< Offset in the link frame [m].
  std::string spec;                               ///< As given: "LINK" or "LINK:x,y,z".
};

/// Parses `--tcp LINK[:x,y,z]`. Throws InputError naming --tcp, the value and the hand's links if the link
/// is unknown or the offset is not three finite numbers.
ToolFrame ParseToolFrame(const kinematics::HandModel& hand, const std::string& spec);

/// Pose X_WT of the tool frame T (orientation of the link, origin at the offset point) for the wrist pose
/// X_WH and joint values q (forward kinematics).
Eigen::Isometry3d ToolPose(const kinematics::HandModel& hand, const ToolFrame& tool, const Eigen::Isometry3d& X_WH,
                           const Eigen::VectorXd& q);

/// Adds the pose conventions to a `graspq plan`-like document: conventions.quaternion, conventions.wrist_pose
/// (the root link), and — with a tool frame — conventions.tool_frame and grasps[i].tcp_pose for the wrist
/// poses X_WH[i] and joint values q[i] of grasps[i]. Precondition: doc["grasps"] has X_WH.size() entries.
void AddPoseConventions(const kinematics::HandModel& hand, const ToolFrame* tool,
                        const std::vector<Eigen::Isometry3d>& X_WH, const std::vector<Eigen::VectorXd>& q,
                        nlohmann::json* doc);

}  // namespace graspq::app
