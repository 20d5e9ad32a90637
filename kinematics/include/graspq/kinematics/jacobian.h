#pragma once
/// \file
/// Jacobians with respect to the independent coordinates q (nq columns; mimic joints contribute to
/// their master's column with their multiplier). World components throughout.
///
/// For a point p (world) on link L: column k = Σ over movable joints j on the path root → L with
/// q_index_j = k of multiplier_j · (a_j × (p − o_j)) (revolute/continuous) or multiplier_j · a_j
/// (prismatic), with a_j, o_j the joint axis and origin in world. This is SynGrasp's J = H·J̃ (its
/// README: column k is z_{k−1} × (p − o_{k−1})), with world rather than palm components when X_WH ≠ I.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/hand_model.h"

namespace graspq::kinematics {

/// A point fixed in a link frame (e.g. a contact point on a phalanx).
struct LinkPoint {
  int link = 0;                                  ///< Index into HandModel::links.
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero(); ///< Position in the link frame [m].
};

/// A point given in world that is considered attached to a link at the current posture.
struct WorldLinkPoint {
  int link = 0;                                  ///< Index into HandModel::links.
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero(); ///< Position in world [m].
};

/// Translational Jacobian (3 × nq) of the world point p_W attached to `link`, given link poses from
/// ForwardKinematics: ṗ_W = J q̇ [m/s per rad/s or m/s]. Throws InputError if link is out of range.
Eigen::Matrix3Xd PointJacobian(const HandModel& model, const LinkPoses& X_WL, int link,
                               const Eigen::Vector3d& p_W);

/// Same, into a 3 × nq block (overwritten; e.g. J.middleRows<3>(3*i) of a stacked matrix). No checks,
/// no allocation (hot path).
void PointJacobianInto(const HandModel& model, const LinkPoses& X_WL, int link,
                       const Eigen::Vector3d& p_W, Eigen::Ref<Eigen::Matrix3Xd> J);

/// Angular-velocity Jacobian (3 × nq) of link `link`: ω_W = J_ω q̇ (prismatic joints contribute 0).
Eigen::Matrix3Xd LinkAngularJacobian(const HandModel& model, const LinkPoses& X_WL, int link);

/// Stacked hand Jacobian for contacts fixed in link frames: 3·nc × nq, contact-major (rows 3i..3i+2 are
/// contact i's world x, y, z), world components. Throws InputError if a link index is out of range.
Eigen::MatrixXd HandJacobian(const HandModel& model, const LinkPoses& X_WL,
                             const std::vector<LinkPoint>& contacts);

/// Same, for world points attached to links.
Eigen::MatrixXd HandJacobian(const HandModel& model, const LinkPoses& X_WL,
                             const std::vector<WorldLinkPoint>& contacts);

/// Convenience: runs ForwardKinematics(model, X_WH, q) first (validates q).
Eigen::MatrixXd HandJacobian(const HandModel& model, const Eigen::Isometry3d& X_WH,
                             const Eigen::VectorXd& q, const std::vector<LinkPoint>& contacts);

/// Hot-loop version: writes the 3·nc × nq matrix into *J (resized only if needed). No checks.
void HandJacobianInto(const HandModel& model, const LinkPoses& X_WL,
                      const std::vector<WorldLinkPoint>& contacts, Eigen::MatrixXd* J);

}  // namespace graspq::kinematics
