#pragma once
/// \file
/// The options every command that loads a hand shares: where `package://` URIs are looked up.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/urdf_loader.h"

namespace graspq::app {

/// Adds the repeatable `--package-path DIR` option (searched before ROS_PACKAGE_PATH and AMENT_PREFIX_PATH).
void AddPackagePathOption(CLI::App& cmd, std::vector<std::string>* dirs);

/// LoadOptions with `sidecar` (may be empty) and the --package-path directories. Throws InputError naming
/// --package-path if one of them is not a directory.
kinematics::LoadOptions HandLoadOptions(const std::string& sidecar, const std::vector<std::string>& package_path);

/// Vertices [m] of a mesh collision element in its own frame, <mesh scale> applied (objects/mesh_io.h: OBJ,
/// STL, OFF, PLY, DAE). Throws InputError naming the URDF element, the URI and the resolved file.
std::vector<Eigen::Vector3d> ReadShapeVertices(const kinematics::CollisionShape& shape);

/// Reads every mesh of the hand's collision elements once, so that a broken mesh is reported by the
/// command that loads the hand (not later by the planner). Throws like ReadShapeVertices.
void CheckHandMeshes(const kinematics::HandModel& hand);

/// "a,b,c" -> finite numbers. Throws InputError naming `option` and the entry if one is not a finite
/// number or the list is empty.
std::vector<double> ParseList(const std::string& text, const std::string& option);

/// A wrist pose X_WH from "x,y,z,roll,pitch,yaw" (R = Rz(yaw)·Ry(pitch)·Rx(roll)) or "x,y,z,qw,qx,qy,qz"
/// (normalised) [m, rad]. Throws InputError naming `option` for another count or a zero quaternion.
Eigen::Isometry3d ParseWristPose(const std::string& text, const std::string& option);

}  // namespace graspq::app
