#pragma once
/// \file
/// Candidate grasps given as hand configurations (hand + wrist pose + joints or pre-shape activation +
/// object), turned into contacts and scored exactly as the planner does (planner::PlanningContext,
/// CloseHand / ExtractContacts, BuildGraspModel, ComputeMeasures). Used by `graspq rank`.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/planner/planner.h"

namespace graspq::experiments {

/// One hand configuration to score.
struct HandConfiguration {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< Wrist (hand root) pose in world.
  /// Joint values q (nq) [rad | m]: the pre-shape to close from (close = true) or the final posture whose
  /// contacts are extracted as they are (close = false).
  std::optional<Eigen::VectorXd> q;
  /// Pre-shape activation z of the planner's pre-shape map (synergy or actuator coordinates; size nz).
  /// Exactly one of q and activation must be set. An activation is evaluated exactly like a planner
  /// sample (PlanningContext::Evaluate: retreat if the pre-shape intersects the object, then close).
  std::optional<Eigen::VectorXd> activation;
  bool close = true;  ///< Close the hand from q (the planner's closing model); false: contacts at q.
};

/// Outcome of EvaluateHandConfiguration.
struct HandEvaluation {
  /// "ok" (contacts found and measured), "no_contact", or a planner::ClosingStatusName
  /// ("preshape_hits_object", "preshape_hits_obstacle").
  std::string status = "ok";
  std::string closing_status;  ///< planner::ClosingStatusName of the closing ("" when close = false).
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< Wrist pose of the grasp (after retreat / compliance).
  double retreat = 0.0;        ///< Activation candidates: how far the pre-grasp was moved back [m].
  Eigen::VectorXd q_preshape;  ///< nq.
  Eigen::VectorXd q;           ///< nq, final joint values.
  std::vector<planner::HandContact> contacts;
  std::optional<planner::GraspModel> model;        ///< Set when there are contacts.
  std::optional<planner::GraspMeasures> measures;  ///< Set when there are contacts.
  double seconds = 0.0;                            ///< Wall time.
};

/// Evaluates `config` in `context` (built for `hand` and `object` with the options whose closing,
/// scoring and pre-shape settings apply). PCR and PGR are computed when `robustness` is true (PGR with
/// the scoring options' evaluation budget). Throws InputError if q / activation are missing, both given,
/// or of the wrong size. Thread-safe for concurrent calls on the same context.
HandEvaluation EvaluateHandConfiguration(const planner::PlanningContext& context,
                                         const kinematics::HandModel& hand, const objects::ObjectModel& object,
                                         const planner::PlanningScene& scene, const planner::PlannerOptions& options,
                                         const HandConfiguration& config, bool robustness);

}  // namespace graspq::experiments
