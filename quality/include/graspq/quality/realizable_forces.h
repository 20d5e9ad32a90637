#pragma once
/// \file
/// Realizable contact forces from joint torque limits (the paper's Sec. III-C): the force bound
/// f_max of each contact that the hand can actually apply. Statics: the joint torques that balance
/// contact forces f_j (exerted by the hand on the object, world components) are τ = Σ_j J_jᵀ f_j,
/// with J_j the 3 × nq Jacobian of contact point j (world components, m/rad). A joint k with limit
/// τ̄_k allows |τ_k| ≤ τ̄_k.
///
/// Per-contact bound: for each finger (contacts sharing a non-empty Contact::finger label; an
/// unlabelled contact is its own finger) apply unit normal forces n_j at all its contacts together,
/// τ = Σ_j J_jᵀ n_j, and scale by s = min_k τ̄_k / |τ_k| until the first joint reaches its limit. s
/// is the realizable normal force of every contact of that finger. Fingers are scaled independently
/// (a joint shared by two fingers is checked for each finger alone, as in the paper).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspq/quality/contact.h"

namespace graspq::quality {

/// Realizable normal forces, one per contact.
struct RealizableForces {
  /// s for each contact [N]; +∞ when no joint limits it (e.g. J_jᵀ n_j = 0: a palm contact).
  Eigen::VectorXd max_normal_force;
  /// The joint that reaches its limit first for each contact (−1 when unlimited).
  std::vector<int> limiting_joint;
  /// Finger group of each contact (index into `fingers`).
  std::vector<int> finger_of_contact;
  /// The finger labels, in order of first appearance ("" for an unlabelled contact's own group).
  std::vector<std::string> fingers;
};

/// Computes the realizable normal forces. `jacobians[j]` is contact j's 3 × nq Jacobian (world
/// components), `joint_torque_limits` the nq limits τ̄_k > 0 [N·m] (+∞ allowed for an unlimited
/// joint). Throws graspq::InputError naming "contact <j>" or "joint_torque_limits[<k>]" for wrong
/// sizes, non-finite Jacobian entries or limits ≤ 0 / NaN, and validates the contacts.
RealizableForces ComputeRealizableForces(const std::vector<Contact>& contacts,
                                         const std::vector<Eigen::MatrixXd>& jacobians,
                                         const Eigen::VectorXd& joint_torque_limits);

/// Sets each contact's max_force to its realizable normal force. Throws InputError naming the
/// contact if a force is unbounded (+∞) or if sizes differ.
void ApplyRealizableForces(const RealizableForces& forces, std::vector<Contact>* contacts);

/// The exact torque-limited force set of one finger, as linear inequalities on the stacked world
/// forces of its contacts: A·f ≤ b with A = [Jᵀ; −Jᵀ] (rows of unlimited joints dropped) and b =
/// [τ̄; τ̄]. Together with each contact's friction cone this is the set of forces the finger can
/// apply; the per-contact bound above is the largest common normal force inside it.
struct FingerForceSet {
  std::string finger;  ///< Finger label ("" for an unlabelled contact).
  std::vector<int>
      contacts;       ///< Contacts of the finger; f stacks their forces in this order (3 each).
  Eigen::MatrixXd A;  ///< (2·nq_limited) × 3·|contacts|.
  Eigen::VectorXd b;  ///< 2·nq_limited.
  /// True if the stacked forces `f` (3·|contacts|) satisfy A f ≤ b + tolerance.
  bool Contains(const Eigen::VectorXd& f, double tolerance = 0.0) const;
};

/// The exact torque-limited sets of every finger (same grouping and inputs as
/// ComputeRealizableForces).
std::vector<FingerForceSet> ComputeFingerForceSets(const std::vector<Contact>& contacts,
                                                   const std::vector<Eigen::MatrixXd>& jacobians,
                                                   const Eigen::VectorXd& joint_torque_limits);

}  // namespace graspq::quality
