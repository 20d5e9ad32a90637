#pragma once
/// \file
/// Loading a HandModel from a URDF file (urdfdom) and its actuation sidecar (YAML or JSON; schema in
/// docs/formats/actuation.md).

#include <string>
#include <vector>

#include "graspq/kinematics/hand_model.h"

namespace graspq::kinematics {

/// Options of LoadHand.
struct LoadOptions {
  /// Explicit sidecar path. Empty: look beside the URDF for <stem>.actuation.yaml, then
  /// <stem>.actuation.json (foo.urdf → foo.actuation.yaml); if neither exists, use defaults (one
  /// actuator per independent joint with ratio 1, one finger per branch of the root, stiffness 1,
  /// open posture = 0 clamped into the limits).
  std::string sidecar_path;
  /// Throw if no sidecar is found (explicit or beside the URDF).
  bool require_sidecar = false;
  /// Use the defaults even if a sidecar lies beside the URDF (`graspq hand init` drafts from the URDF alone).
  bool ignore_sidecar = false;
  /// Check that mesh files referenced by <collision> and <visual> exist.
  bool check_mesh_files = true;
  /// Directories searched first for `package://PKG/...` URIs (the CLI's repeatable --package-path DIR):
  /// a root R holds PKG as R itself, R/PKG, or a package.xml naming PKG up to three levels below R.
  std::vector<std::string> package_path;
  /// Also search ROS_PACKAGE_PATH and AMENT_PREFIX_PATH (share/) after package_path, as ROS tools do.
  /// The URDF's own package (a directory PKG at or above the URDF) is always searched last.
  bool use_ros_environment = true;
};

/// Loads a hand. Throws graspq::InputError naming the file and the element for: unreadable or malformed
/// XML/URDF (with line), floating/planar joints, a joint tree with several roots or a cycle, a revolute or
/// prismatic joint without limits or with lower > upper, a zero axis, negative effort, a mimic joint
/// whose master is unknown or fixed, mimic cycles, unknown packages of package:// URIs or missing mesh
/// files (the message names the URDF line, the link, the element and the URI with every place tried),
/// and — in the sidecar — unknown keys, unknown joints/links/fingers, mimic or fixed joints given as
/// actuated, wrong vector/matrix sizes, non-finite numbers, postures or the open posture outside limits.
HandModel LoadHand(const std::string& urdf_path, const LoadOptions& options = {});

/// The sidecar path LoadHand would use for `urdf_path` ("" if none exists beside it).
std::string FindSidecar(const std::string& urdf_path);

}  // namespace graspq::kinematics
