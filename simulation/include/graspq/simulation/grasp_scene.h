#pragma once
/// \file
/// The MuJoCo model of one grasp: the hand (ExportMjcf) welded at its wrist pose, the object as a free
/// body, and the planning scene's obstacles (a table half-space as a plane, boxes), every geom with the
/// same contact parameters. Pure text, like mjcf_export.h.
///
/// The object body is named kObjectBody; its geom is a mesh built from graspq's repaired surface
/// (ObjectModel::mesh(), inline vertices and faces). **MuJoCo collides the convex hull of a mesh**, so a
/// non-convex object (a mug's handle opening, a banana's inner curve) is simulated as its hull:
/// docs/simulation.md, "Limitations". Its mass properties are graspq's (mass, centre of mass, inertia
/// about it), written as an explicit <inertial>, not MuJoCo's hull inertia.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/hand_model.h"
#include "graspq/simulation/mjcf_export.h"

namespace graspq::simulation {

/// Name of the object's body (and "<kObjectBody>:mesh" its geom) in a grasp scene.
inline constexpr const char* kObjectBody = "graspq_object";

/// The object to simulate, in its own frame O.
struct SimulationObject {
  std::string name;                        ///< recorded in messages (file or generator)
  std::vector<Eigen::Vector3d> vertices_O;  ///< closed, outward-oriented mesh [m]
  std::vector<Eigen::Vector3i> triangles;   ///< counter-clockwise from outside
  double mass = 0.0;                        ///< [kg], > 0
  Eigen::Vector3d p_OCm = Eigen::Vector3d::Zero();    ///< centre of mass in O [m]
  Eigen::Matrix3d I_Cm_O = Eigen::Matrix3d::Zero();   ///< inertia about Cm in O [kg·m²], SPD
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< initial pose in world
  /// Throws InputError naming the field if the mesh has fewer than 4 vertices or 4 triangles, an index is
  /// out of range, or the mass properties are not positive / finite.
  void Validate() const;
};

/// A static obstacle of the scene (the planner's obstacles, planner/collision.h).
struct SimulationObstacle {
  enum class Type { kHalfspace, kBox };
  Type type = Type::kHalfspace;
  std::string name = "table";
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  ///< kHalfspace: outward unit normal
  double offset = 0.0;                                  ///< kHalfspace: n·p ≤ offset is solid [m]
  Eigen::Vector3d size = Eigen::Vector3d::Zero();       ///< kBox: full edge lengths [m]
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< kBox: pose of its centre
};

/// Name of the MuJoCo body of obstacle `index` ("graspq_obstacle_<index>").
std::string ObstacleBodyName(int index);

/// The grasp scene's MJCF: ExportMjcf(hand, options) with options.X_WH = X_WH and the object and
/// obstacles appended (options.extra_assets / extra_bodies are replaced).
/// \throws InputError for invalid options, object or obstacles (naming them).
MjcfDocument GraspSceneMjcf(const kinematics::HandModel& hand, const Eigen::Isometry3d& X_WH,
                            const SimulationObject& object,
                            const std::vector<SimulationObstacle>& obstacles, MjcfOptions options);

}  // namespace graspq::simulation
