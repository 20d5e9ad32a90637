#pragma once
/// \file
/// The JSON document of `graspq plan` (docs/planner.md, "Output"): the problem, the options and conventions
/// the grasps were computed with, every planned grasp (wrist pose, joints, contacts, measures, approach, and
/// the scoreable grasp that `graspq score` re-scores identically) and the run's summary; and its table form.
/// Shared by the CLI (apps/commands/plan.cc) and the Python package (python/src/planner.cc), so that both
/// write the same document.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/planner/planner.h"

namespace graspq::app {

/// What a plan document is built from (references: the caller keeps them alive).
struct PlanJsonInput {
  const kinematics::HandModel& hand;
  const objects::ObjectModel& object;
  const planner::PlanningScene& scene;
  const planner::PlannerOptions& options;
  const planner::PlanResult& result;
  std::string hand_arg;    ///< the hand as the user named it (URDF path), recorded in problem.hand.urdf
  std::string object_arg;  ///< the object as the user named it (file or generated spec)
  /// --package-path, recorded in problem.hand.package_path so that `graspq simulate` can reload the hand
  /// (with problem.working_directory, the directory relative paths are relative to; the object reloads
  /// from problem.object.argument with problem.object.repair's applied scale and mode).
  std::vector<std::string> package_path = {};
};

/// The grasp document that `graspq score` reads (docs/formats/grasp.md) for one planned grasp model: the
/// contact set with its conventions and actuation, the hand Jacobian and the robustness fields with the PGR
/// budget the planner used.
/// With `with_uncertainty` also the contact uncertainty of robust_qu (planner::ContactUncertaintyOf) and its
/// worst-case options, so that `graspq score` computes the same worst case.
nlohmann::json ScoreableGraspJson(const planner::GraspModel& model, const planner::ScoringOptions& scoring,
                                  bool with_uncertainty = false);

/// A scene's obstacles as `graspq plan` writes them in problem.obstacles (and `graspq rank` in its
/// hand-configuration records): [{"name", "type": "halfspace", "normal", "offset"} | {"name", "type":
/// "box", "size", "pose"}], read back by `graspq simulate` and `graspq view`.
nlohmann::json ObstaclesJson(const std::vector<planner::Obstacle>& obstacles);

/// The whole `graspq plan` JSON document (without the pose conventions, which AddPoseConventions adds).
nlohmann::json PlanResultToJson(const PlanJsonInput& input);

/// `graspq plan --format table`: a summary and one row per grasp, from the JSON document.
std::string PlanResultTable(const nlohmann::json& doc);

}  // namespace graspq::app
