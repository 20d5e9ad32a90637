#pragma once
/// \file
/// Force-limit models: where a grasp's contact force bounds come from (docs/measures.md, "Force
/// limits from the hand's statics"), and the hand's statics as plain values (Jacobians, joint
/// torque limits, transmission and structure matrices, actuator effort limits, per-contact caps).
/// No kinematics types: a hand model fills HandStatics in.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace graspq::quality {

/// Which force-limit model a grasp's wrench spaces use.
enum class ForceLimitModel {
  kGiven,    ///< Each contact's Contact::max_force as written.
  kPaper,    ///< The paper's Sec. III-C scalar per contact (realizable_forces.h) in max_force.
  kStatics,  ///< The exact set of contact forces the hand's statics allow (Grasp::statics).
};

/// "given" / "paper" / "statics".
const char* ToString(ForceLimitModel model);
/// Parses "given" / "paper" / "statics"; std::nullopt for anything else.
std::optional<ForceLimitModel> ParseForceLimitModel(const std::string& name);

/// The statics of the hand that applies a grasp's contact forces, as plain values. With f_i the
/// force the hand exerts on the object at contact i (world components) the joint torques that
/// balance them are τ = Σ_i J_iᵀ f_i (nq). The hand can hold them iff
///   |τ_k| ≤ τ̄_k                       for every joint k (joint_torque_limits),
///   τ = T e + N s                      for some actuator efforts e and structure torques s,
///   effort_lower ≤ e ≤ effort_upper,   (actuators' effort limits)
///   structure_lower ≤ s ≤ structure_upper (one-sided reactions: a joint at a mechanical stop),
///   f_i in its friction cone and, if contact_caps_i is finite, f_n,i ≤ cap_i (‖f_i‖ ≤ cap_i with the
///   magnitude bound).
/// T (nq × n_e): column a is the joint torque per unit effort of actuator a (a tendon's moment arms,
/// an adaptive finger's transmission ratios; for a rigid coupling q = s z the column s/‖s‖², so that
/// e = sᵀτ is the effort on z). N (nq × n_s): torques the mechanism's structure supplies without
/// any actuator (the constraint torques of a rigid coupling: a basis of {v : sᵀv = 0} on its
/// joints). A joint in the support of no column of T or N is passive and must carry τ_k = 0.
/// With no columns in T and N at all the joints are independent: τ only needs |τ_k| ≤ τ̄_k.
/// [T N] must have full column rank on each group of joints it couples.
struct HandStatics {
  std::vector<Eigen::MatrixXd> jacobians;  ///< One 3 × nq contact Jacobian per contact (world, m/rad).
  Eigen::VectorXd joint_torque_limits;     ///< nq limits τ̄_k > 0 [N·m]; +∞ = unlimited.
  Eigen::MatrixXd transmission;            ///< T, nq × n_e (n_e may be 0).
  Eigen::VectorXd effort_lower;            ///< n_e, ≤ 0 (−∞ allowed) [N or N·m].
  Eigen::VectorXd effort_upper;            ///< n_e, ≥ 0 (+∞ allowed) [N or N·m].
  Eigen::MatrixXd structure;               ///< N, nq × n_s (n_s may be 0).
  /// n_s bounds of the structure torques s (≤ 0 and ≥ 0; −∞/+∞ = a two-sided reaction such as a
  /// linkage's), or both empty = every column two-sided. A joint k at its upper stop is the column
  /// e_k with s ∈ [−∞, 0] (the stop only pushes the joint back), at its lower stop s ∈ [0, +∞].
  Eigen::VectorXd structure_lower;
  Eigen::VectorXd structure_upper;
  /// nc per-contact caps [N] (material, fragility or structural limit of the link), +∞ = none;
  /// empty = none at all. Contacts with the same non-empty Contact::link label in one group share
  /// one cap (the smallest of theirs): Σ over the link's contacts of f_n ≤ cap, so that splitting a
  /// patch into more contact points does not raise it.
  Eigen::VectorXd contact_caps;
  /// Optional: one 3 × nq angular-velocity Jacobian per contact, of the link the contact is on
  /// (world, rad per unit joint coordinate). Empty = not given. Needed only for the worst case under
  /// uncertainty (uncertainty.h): a contact point that moves by Δp on its link has the Jacobian
  /// J − [Δp]× J_ω.
  std::vector<Eigen::MatrixXd> angular_jacobians;

  /// True when T and N have no columns (independent joints).
  bool IndependentJoints() const { return transmission.cols() == 0 && structure.cols() == 0; }
  /// Throws graspq::InputError naming the field and expected shape ("statics.jacobians[2]: expected
  /// 3 x 7, got 3 x 6", "statics.effort_upper[1] ...") for `num_contacts` contacts.
  void Validate(int num_contacts) const;
};

/// Whether the statics bound a contact's force.
enum class ContactForceStatus {
  kBounded,    ///< Some joint, actuator or cap limits every force of the contact.
  kUnbounded,  ///< Some force in the contact's cone is limited by nothing (e.g. a palm contact
               ///< without a cap): the wrench spaces are unbounded and Q_ε is not defined.
};

/// "bounded" / "unbounded".
const char* ToString(ContactForceStatus status);

}  // namespace graspq::quality
