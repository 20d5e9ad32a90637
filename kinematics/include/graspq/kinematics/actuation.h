#pragma once
/// \file
/// What the quality measures need from the actuation: the synergy matrix of the actuators, the
/// actuation matrix A (which actuator powers which contact), per-contact finger labels, and the
/// closing motion the planner integrates.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspq/kinematics/hand_model.h"

namespace graspq::kinematics {

/// Synergy matrix of the actuation, S (nq × n_a): column a = HandModel::actuators[a].ratios, so that
/// q̇ = S u̇ for actuator inputs u (tendon/linkage transmission ratios; mimic joints are not in q,
/// they follow through the Jacobian).
Eigen::MatrixXd ActuationSynergyMatrix(const HandModel& model);

/// nq flags: true for q components that move link `link` (independent joints, or masters of mimic
/// joints, on the path root → link).
std::vector<bool> CoordinatesMovingLink(const HandModel& model, int link);

/// Actuator–contact incidence (n_in × n_c) for contacts on the given links and an input matrix S_in
/// (nq × n_in): M(i, j) = 1 if input i moves contact j's link (some coordinate k moving that link
/// has |S_in(k, i)| > tol), else 0. A contact is usually moved by several inputs (every joint
/// proximal to it in a fully actuated finger; a finger's flexion and the spread), so M is not the
/// actuation matrix of GWS_U: see ActuationMatrix. Throws InputError if S_in has not nq rows or a
/// link is out of range.
Eigen::MatrixXd ActuatorContactIncidence(const HandModel& model, const Eigen::MatrixXd& S_in,
                                         const std::vector<int>& contact_links, double tol = 0.0);

/// The actuation matrix of GWS_U, built from an incidence matrix M (n_in × n_c): contacts moved by
/// exactly the same set of inputs (equal columns of M) form one actuator group and share one force
/// budget; contacts moved by different sets are independent. Every contact moved by some input lies
/// in exactly one group, so Q_S ≤ Q_U ≤ Q_F. Rows are ordered by each group's first contact.
/// Examples: one tendon per finger → one group per finger (paper Fig. 3b); a fully actuated finger →
/// one group per contacted link (A = I when no two contacts share a link, so Q_U = Q_F); inputs that
/// all move every contact (postural synergies of the whole hand) → one group (Q_U = Q_S).
/// Contacts no input moves (palm) are zero columns; the caller decides (the planner adds a wrist row).
struct ActuationGroups {
  Eigen::MatrixXd matrix;                ///< n_g × n_c, 0/1, at most one 1 per column.
  std::vector<std::vector<int>> inputs;  ///< Per group: the inputs (columns of S_in) moving it.
};
ActuationGroups GroupContactsByInputs(const Eigen::MatrixXd& incidence);

/// Actuation matrix for the inputs S_in: GroupContactsByInputs(ActuatorContactIncidence(...)).matrix.
/// Paper Fig. 3b (one actuator per finger, 2 contacts on each of 3 fingers):
/// [[1 1 0 0 0 0], [0 0 1 1 0 0], [0 0 0 0 1 1]].
Eigen::MatrixXd ActuationMatrix(const HandModel& model, const Eigen::MatrixXd& S_in,
                                const std::vector<int>& contact_links, double tol = 0.0);

/// Actuation matrix for the hand's actuators: ActuationMatrix(model, ActuationSynergyMatrix(model), links).
Eigen::MatrixXd ActuationMatrix(const HandModel& model, const std::vector<int>& contact_links);

/// Finger name of each contact link ("" for the palm / a link of no finger).
std::vector<std::string> ContactFingerLabels(const HandModel& model,
                                             const std::vector<int>& contact_links);

/// Closing joint velocity (nq) at posture q: q̇ = Σ_a closing_sign_a · ratios_a, restricted to joints
/// that are not blocked. A coordinate is blocked if blocked[k] is true (e.g. its link touches the
/// object) or if q[k] is at its limit (within `limit_tol`) and the motion would leave the range.
/// Adaptive actuators keep driving their unblocked joints (distal joints keep closing when a proximal
/// link is blocked); a non-adaptive actuator stops entirely once any of its joints is blocked.
/// `active` (n_a flags, empty = all) selects the actuators that close. Throws InputError on wrong sizes.
Eigen::VectorXd ClosingVelocity(const HandModel& model, const Eigen::VectorXd& q,
                                const std::vector<bool>& blocked, const std::vector<bool>& active = {},
                                double limit_tol = 1e-12);

}  // namespace graspq::kinematics
