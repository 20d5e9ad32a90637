#pragma once
/// \file
/// What `graspq simulate` reads: a `graspq plan` output, a dataset job file or a `graspq rank` ranked list (its hand-configuration
/// records: hand, sidecar, object with scale and repair mode, X_WO, obstacles, friction, wrist_pose, q; the
/// selected records must share hand, object and scene), turned back into the hand, the object, the
/// scene's obstacles and each grasp's hand configuration. The hand and object are reloaded as the plan
/// loaded them (problem.hand: urdf, sidecar, package_path; problem.object: argument, with the applied
/// scale and the repair mode of problem.object.repair).
/// Relative paths are tried from problem.working_directory, then as given, then beside the document.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/simulation/grasp_scene.h"

namespace graspq::app {

/// One planned grasp to simulate.
struct PlannedHandConfiguration {
  int index = 0;                                            ///< in the document's grasps
  nlohmann::json rank;                                      ///< the plan's rank (null if absent)
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< grasps[i].wrist_pose
  Eigen::VectorXd q;                                        ///< grasps[i].q (nq)
  /// grasps[i].q_preshape (nq): the pre-shape the planner closed from; empty if the document has none.
  Eigen::VectorXd q_preshape;
  nlohmann::json measures;                                  ///< {name: value} of the plan's measures
};

/// Everything a simulation of a plan output needs.
struct SimulationProblem {
  std::unique_ptr<kinematics::HandModel> hand;
  std::unique_ptr<objects::ObjectModel> object;
  simulation::SimulationObject sim_object;  ///< the object's repaired surface and mass at problem.X_WO
  std::vector<simulation::SimulationObstacle> obstacles;
  std::vector<PlannedHandConfiguration> grasps;  ///< the selected ones
  int grasp_count = 0;                           ///< grasps in the document
  double friction = 0.5;                         ///< conventions.friction
  std::string contact_model = "hard_finger";     ///< conventions.contact_model
  nlohmann::json source;                         ///< {"file", "command", "hand", "object"} for the report
};

/// Reads `doc` (from file `source`). `grasp` is "all" or a 0-based index.
/// \throws InputError with exit-2 messages: a grasp document (contacts only: "simulation needs a hand
///         configuration"; also a contact-set record of a rank output), rank records of different
///         hands, objects or scenes, a malformed field,
///         missing files, an object that reloads differently from the plan's (triangle count).
SimulationProblem ReadSimulationProblem(const nlohmann::json& doc, const std::string& source,
                                        const std::string& grasp);

/// Reads the file `path` ("-": stdin): a JSON document (ReadSimulationProblem), or a dataset job file
/// (`.h5`, docs/formats/dataset.md: its run options hold the plan's problem and conventions, its grasps
/// arrays the hand configurations; `grasp` indexes them, best first). Throws InputError naming the file
/// (not valid JSON, not a job file, a failed job, and everything ReadSimulationProblem refuses).
SimulationProblem ReadSimulationInput(const std::string& path, const std::string& grasp);

}  // namespace graspq::app
