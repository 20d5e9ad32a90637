#pragma once
// Private: parsing the actuation sidecar (docs/formats/actuation.md) into a HandModel.
#include <yaml-cpp/yaml.h>

#include <string>
#include <utility>
#include <vector>

#include "graspq/kinematics/hand_model.h"

namespace graspq::kinematics::internal {

/// A parsed sidecar file (YAML, or JSON read as YAML).
struct SidecarDocument {
  std::string path;
  YAML::Node root;
  std::vector<std::string> joint_order;  ///< `joint_order`, empty if absent.
  std::string joint_order_where;         ///< "file:line: joint_order" for messages.
};

/// Reads and parses the file; throws InputError with file:line:column on YAML syntax errors and on
/// unknown top-level keys.
SidecarDocument ParseSidecarFile(const std::string& path);

/// Fills actuators, fingers, palm, stiffness, open posture, synergies, postures and collision_ignore
/// from the document (q indices must already be assigned). Returns the `collision_ignore` link pairs.
/// Throws InputError naming file, line, field.
std::vector<std::pair<int, int>> ApplySidecar(const SidecarDocument& doc, HandModel* model);

/// Defaults without a sidecar: one actuator per coordinate, one finger per root branch with movable
/// joints, unit stiffness, open posture 0 clamped into the limits.
void ApplyDefaults(HandModel* model);

/// Derived data: finger membership of links, self-collision pairs (minus `ignored`). Called last.
void FinishModel(const std::vector<std::pair<int, int>>& ignored, HandModel* model);

/// "file:line: " for a node (line omitted if yaml-cpp has none).
std::string Where(const std::string& file, const YAML::Node& node);

/// A number from a node; throws InputError naming the file/line/field if it is not a finite number.
double ReadNumber(const std::string& file, const YAML::Node& node, const std::string& field);

/// A matrix from a list of rows (or a list of numbers = one column).
Eigen::MatrixXd ReadMatrix(const std::string& file, const YAML::Node& node, const std::string& field);

}  // namespace graspq::kinematics::internal
