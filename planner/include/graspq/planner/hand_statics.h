#pragma once
/// \file
/// The hand's statics as the plain values of quality::HandStatics (force_limits = statics,
/// docs/measures.md "Force limits from the hand's statics"), from a kinematics::HandModel:
///  - no actuators: independent joints (each joint's URDF effort is its only limit);
///  - an adaptive actuator (tendon / differential): τ_joints = r·e, one effort e drives every joint
///    of the finger through its ratios r (Birglen & Gosselin), |e| ≤ Actuator::effort;
///  - a non-adaptive actuator (rigid coupling, fixed-ratio linkage): e = rᵀτ/… is the effort on the
///    coupled coordinate, |e| ≤ effort, and the torques orthogonal to r on its joints are carried by
///    the linkage (structure columns N);
///  - joints no actuator drives: independently driven, limited by their own URDF effort;
///  - mimic joints follow their masters through the Jacobian (they are not in q).
/// An actuator without an effort falls back to the joint efforts alone, and that is recorded.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspq/kinematics/hand_model.h"
#include "graspq/quality/force_limits.h"

namespace graspq::planner {

/// The statics and what they were built from.
struct HandStaticsModel {
  quality::HandStatics statics;
  /// Per actuator: "actuator_effort" or "joint_efforts" (the actuator has no effort limit).
  std::vector<std::string> effort_source;
  /// "actuators", "independent_joints" (the hand has none) or "independent_joints_overlapping"
  /// (actuators share joints so that [T N] is rank-deficient: each joint is then driven alone).
  std::string transmission;
};

/// Builds the statics of `hand` for contacts with Jacobians `jacobians` (3 × nq each, world),
/// joint limits `joint_torque_limits` (nq, +∞ = none) and per-contact caps `caps` (nc, +∞ = none).
/// Throws InputError on wrong sizes.
HandStaticsModel BuildHandStatics(const kinematics::HandModel& hand,
                                  const std::vector<Eigen::MatrixXd>& jacobians,
                                  const Eigen::VectorXd& joint_torque_limits,
                                  const Eigen::VectorXd& caps);

}  // namespace graspq::planner
