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
///  - mimic joints follow their masters through the Jacobian (they are not in q);
///  - postural synergies (HandStaticsOptions::synergies, instead of the actuators): q = q0 + S z is
///    driven by nz synergy inputs, τ = S e (T = S, no structure), |e_j| ≤ σ̄_j;
///  - joints at a mechanical stop (HandStaticsOptions::stops): a one-sided structure column e_k (the
///    stop only pushes the joint back: s ≤ 0 at the upper limit, s ≥ 0 at the lower one).
/// An actuator without an effort falls back to the joint efforts alone, and that is recorded.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspq/kinematics/hand_model.h"
#include "graspq/quality/force_limits.h"

namespace graspq::planner {

/// A joint (independent coordinate) at one of its position limits.
struct JointStop {
  int joint = -1;  ///< Index into q (0 ≤ joint < nq).
  int side = 1;    ///< +1: at the upper limit; −1: at the lower limit.
};

/// The joints of q (nq) within `tolerance` [rad | m] of a finite position limit (the closing clamps
/// joints to their limits exactly). Throws InputError if q.size() != nq.
std::vector<JointStop> JointsAtStops(const kinematics::HandModel& hand, const Eigen::VectorXd& q,
                                     double tolerance = 1e-6);

/// One-sided stops for the links the closing stopped on an obstacle or on another link (not on the
/// object, whose contact forces are modelled): the most distal coordinate moving each such link, in
/// its closing direction (Σ closing_sign · ratios; skipped where that is 0), unless `at_limits`
/// already has it. An approximation: the blocking body's reaction is a force on the link, here a
/// torque on its own joint only (docs/measures.md).
std::vector<JointStop> BlockedLinkStops(const kinematics::HandModel& hand, const std::vector<int>& blocked_links,
                                        const std::vector<JointStop>& at_limits);

/// The synergy effort limits when the hand gives none (no sidecar field): σ̄_j = min_k τ̄_k / |S_kj|
/// over the joints k with S_kj ≠ 0, the largest effort of synergy j that, applied alone
/// (τ = S_j e_j), keeps every joint within its limit (the paper's Sec. III-C rule, per synergy);
/// +∞ where no finite joint limit binds. `S` is nq × nz, `joint_torque_limits` nq (> 0, +∞ allowed).
/// Throws InputError on wrong sizes.
Eigen::VectorXd SynergyEffortLimits(const Eigen::MatrixXd& S, const Eigen::VectorXd& joint_torque_limits);

/// What the statics are built from, beyond the hand.
struct HandStaticsOptions {
  /// nq × nz synergy matrix (the pre-shape's S(:, 0:nz)): the hand is driven by these nz postural
  /// synergies instead of its actuators; efforts SynergyEffortLimits. Empty (0 columns) = actuators.
  Eigen::MatrixXd synergies;
  /// Joints at a mechanical stop (JointsAtStops of the closed posture); each adds a one-sided
  /// structure column unless it is in the span of the actuation and the stops tried before it (then
  /// it is dropped: a subset of the true force set, conservative, counted in stops_dropped). Stops are
  /// tried from the highest joint index down (the distal end of a serial finger first, so that the
  /// actuator keeps the proximal joint whose link touches the object).
  std::vector<JointStop> stops;
};

/// The statics and what they were built from.
struct HandStaticsModel {
  quality::HandStatics statics;
  /// Per actuator: "actuator_effort" or "joint_efforts" (the actuator has no effort limit); per
  /// synergy: "joint_limits" (SynergyEffortLimits).
  std::vector<std::string> effort_source;
  /// "actuators", "synergies", "independent_joints" (the hand has none) or
  /// "independent_joints_overlapping" (actuators share joints so that [T N] is rank-deficient: each
  /// joint is then driven alone).
  std::string transmission;
  int stops_used = 0;     ///< One-sided stop columns in the structure.
  int stops_dropped = 0;  ///< Stops in the span of the actuation and earlier stops (left out).
};

/// Builds the statics of `hand` for contacts with Jacobians `jacobians` (3 × nq each, world),
/// joint limits `joint_torque_limits` (nq, +∞ = none) and per-contact caps `caps` (nc, +∞ = none).
/// Throws InputError on wrong sizes (synergies with nq rows, stops within 0..nq−1).
HandStaticsModel BuildHandStatics(const kinematics::HandModel& hand,
                                  const std::vector<Eigen::MatrixXd>& jacobians,
                                  const Eigen::VectorXd& joint_torque_limits,
                                  const Eigen::VectorXd& caps,
                                  const HandStaticsOptions& options = {});

}  // namespace graspq::planner
