#pragma once
/// \file
/// Forward kinematics: poses of every link in world for a wrist (root) pose X_WH and independent joint
/// coordinates q (hand_model.h explains q and the mimic couplings).

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/hand_model.h"

namespace graspq::kinematics {

/// Link poses in world, indexed like HandModel::links (X_WL[0] = X_WH).
using LinkPoses = std::vector<Eigen::Isometry3d>;

/// A hand configuration as a small value: wrist (root) pose and independent joint coordinates.
struct HandState {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< Pose of the hand root frame H in world.
  Eigen::VectorXd q;                                        ///< nq independent coordinates [rad | m].
};

/// Full joint positions θ (size joints.size(), indexed like HandModel::joints; 0 for fixed joints):
/// θ_j = multiplier_j · q[q_index_j] + offset_j. Throws InputError if q.size() != nq.
Eigen::VectorXd JointPositions(const HandModel& model, const Eigen::VectorXd& q);

/// All link poses X_WL for the root pose X_WH and q (nq). Throws InputError if q.size() != nq or q is
/// not finite. Mimic joints follow their masters. Limits are not enforced.
LinkPoses ForwardKinematics(const HandModel& model, const Eigen::Isometry3d& X_WH,
                            const Eigen::VectorXd& q);

/// ForwardKinematics(model, state.X_WH, state.q).
inline LinkPoses ForwardKinematics(const HandModel& model, const HandState& state);

/// Same, into a caller-owned buffer (resized only if its size differs: no allocation in a hot loop).
/// Does not validate q beyond its size (hot path); call CheckJointVector once outside the loop.
void ForwardKinematics(const HandModel& model, const Eigen::Isometry3d& X_WH,
                       const Eigen::Ref<const Eigen::VectorXd>& q, LinkPoses* X_WL);

/// World position of the point p_L fixed in link `link`, given poses from ForwardKinematics.
inline Eigen::Vector3d PointInWorld(const LinkPoses& X_WL, int link, const Eigen::Vector3d& p_L) {
  return X_WL[static_cast<size_t>(link)] * p_L;
}

/// Fingertip positions in world (3 × n_fingers, HandModel::fingers order); a finger without a tip
/// link gets NaN.
Eigen::Matrix3Xd FingertipPositions(const HandModel& model, const LinkPoses& X_WL);

/// Joint axis (unit) and origin of joint j in world for the given poses (the child link's frame).
/// For fixed joints the axis is the URDF axis mapped to world (meaningless).
void JointAxisInWorld(const HandModel& model, const LinkPoses& X_WL, int joint, Eigen::Vector3d* a_W,
                      Eigen::Vector3d* o_W);

inline LinkPoses ForwardKinematics(const HandModel& model, const HandState& state) {
  return ForwardKinematics(model, state.X_WH, state.q);
}

}  // namespace graspq::kinematics
