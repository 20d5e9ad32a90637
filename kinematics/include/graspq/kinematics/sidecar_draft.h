#pragma once
/// \file
/// Drafting an actuation sidecar (docs/formats/actuation.md) from a URDF alone (`graspq hand init`), and
/// reading URDF <transmission> elements. The heuristics are documented in docs/hands.md ("Drafting a
/// sidecar"); every guessed value is marked in a YAML comment of the draft, and what could not be guessed
/// is written as a `# TODO(hand init): ...` line (ValidateHand does not see comments: DraftTodos does).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspq/kinematics/hand_model.h"
#include "graspq/kinematics/urdf_loader.h"

namespace graspq::kinematics {

/// One URDF <transmission> (ROS 1 / ros_control format: <type> child or type attribute; <joint>,
/// <actuator> with <mechanicalReduction> inside or beside it).
struct Transmission {
  std::string name;
  std::string type;  ///< E.g. "transmission_interface/SimpleTransmission".
  std::string joint;
  std::string actuator;        ///< Actuator name; the transmission's name if no <actuator name>.
  double reduction = 1.0;      ///< <mechanicalReduction> (1 if absent).
  std::string source;          ///< "FILE:LINE: <transmission NAME>".
};

/// The <transmission> elements of a URDF. Supported types: SimpleTransmission (transmission_interface/,
/// pr2_mechanism_model/ or bare). Throws InputError naming the file, line, transmission and value for an
/// unsupported type, a missing or unknown joint, a fixed joint, or a reduction that is not finite and non-zero.
std::vector<Transmission> ReadTransmissions(const std::string& urdf_path, const HandModel& model);

/// Vertices [m] of a mesh collision element in its own frame G, <mesh scale> applied. Supplied by a
/// caller that can read meshes (the kinematics module never opens mesh files).
using MeshVerticesFn = std::function<std::vector<Eigen::Vector3d>(const CollisionShape&)>;

/// Options of DraftSidecar.
struct DraftOptions {
  std::string palm_link;                     ///< Empty: guess (the link where the fingers branch).
  std::optional<Eigen::Vector3d> approach_H;  ///< Unset: guess (palm towards the mean fingertip). Non-zero.
  MeshVerticesFn mesh_vertices;              ///< Optional: lets tip points use mesh geometry.
  LoadOptions load;                          ///< package_path etc.; the sidecar fields are ignored.
};

/// A drafted sidecar.
struct SidecarDraft {
  std::string yaml;                      ///< The sidecar text (comments mark every guess).
  std::vector<std::string> guesses;      ///< One line per guessed value.
  std::vector<std::string> unresolved;   ///< What could not be guessed (also the TODO lines of `yaml`).
};

/// Drafts the sidecar of `urdf_path` (see the file comment and docs/hands.md). Throws InputError for a
/// URDF LoadHand rejects, a palm that is not a link (message lists the links), a palm without fingers
/// below it, a zero approach, or a bad <transmission>.
SidecarDraft DraftSidecar(const std::string& urdf_path, const DraftOptions& options);

/// The `# TODO(hand init): ...` lines of a sidecar file (what `hand init` could not guess), text after
/// the marker; empty if none or the file cannot be read.
std::vector<std::string> DraftTodos(const std::string& sidecar_path);

}  // namespace graspq::kinematics
