#include "graspq/kinematics/forward_kinematics.h"

#include <cmath>
#include <limits>

#include "graspq/common/error.h"

namespace graspq::kinematics {
namespace {

// Motion of joint j by θ, applied on the right of X (X ← X · M(θ)).
inline void ApplyMotion(const Joint& j, double theta, Eigen::Isometry3d* X) {
  switch (j.type) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      X->linear() = X->linear() * Eigen::AngleAxisd(theta, j.axis_J).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      X->translation() += X->linear() * (theta * j.axis_J);
      break;
    case JointType::kFixed:
      break;
  }
}

}  // namespace

Eigen::VectorXd JointPositions(const HandModel& model, const Eigen::VectorXd& q) {
  GRASPQ_THROW_UNLESS(q.size() == model.nq(), "JointPositions: hand '", model.name, "' has nq = ",
                      model.nq(), ", got a vector of ", q.size());
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joints.size()));
  for (size_t i = 0; i < model.joints.size(); ++i) {
    const Joint& j = model.joints[i];
    if (j.movable()) theta[static_cast<Eigen::Index>(i)] = j.multiplier * q[j.q_index] + j.offset;
  }
  return theta;
}

LinkPoses ForwardKinematics(const HandModel& model, const Eigen::Isometry3d& X_WH,
                            const Eigen::VectorXd& q) {
  CheckJointVector(model, q, "ForwardKinematics q");
  LinkPoses X_WL;
  ForwardKinematics(model, X_WH, q, &X_WL);
  return X_WL;
}

void ForwardKinematics(const HandModel& model, const Eigen::Isometry3d& X_WH,
                       const Eigen::Ref<const Eigen::VectorXd>& q, LinkPoses* X_WL) {
  GRASPQ_THROW_UNLESS(q.size() == model.nq(), "ForwardKinematics: hand '", model.name, "' has nq = ",
                      model.nq(), ", got a vector of ", q.size());
  if (X_WL->size() != model.links.size()) X_WL->resize(model.links.size());
  (*X_WL)[0] = X_WH;
  for (size_t i = 1; i < model.links.size(); ++i) {
    const Link& l = model.links[i];
    const Joint& j = model.joints[static_cast<size_t>(l.parent_joint)];
    Eigen::Isometry3d X = (*X_WL)[static_cast<size_t>(l.parent_link)] * j.X_PJ;
    if (j.movable()) ApplyMotion(j, j.multiplier * q[j.q_index] + j.offset, &X);
    (*X_WL)[i] = X;
  }
}

Eigen::Matrix3Xd FingertipPositions(const HandModel& model, const LinkPoses& X_WL) {
  GRASPQ_THROW_UNLESS(X_WL.size() == model.links.size(), "FingertipPositions: ", X_WL.size(),
                      " poses for ", model.links.size(), " links");
  Eigen::Matrix3Xd tips(3, static_cast<Eigen::Index>(model.fingers.size()));
  for (size_t f = 0; f < model.fingers.size(); ++f) {
    const Finger& finger = model.fingers[f];
    tips.col(static_cast<Eigen::Index>(f)) =
        finger.tip_link < 0
            ? Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())
            : Eigen::Vector3d(X_WL[static_cast<size_t>(finger.tip_link)] * finger.p_tip_L);
  }
  return tips;
}

void JointAxisInWorld(const HandModel& model, const LinkPoses& X_WL, int joint, Eigen::Vector3d* a_W,
                      Eigen::Vector3d* o_W) {
  GRASPQ_THROW_UNLESS(joint >= 0 && joint < static_cast<int>(model.joints.size()),
                      "JointAxisInWorld: joint index ", joint, " out of range");
  const Joint& j = model.joints[static_cast<size_t>(joint)];
  const Eigen::Isometry3d& X_WC = X_WL[static_cast<size_t>(j.child_link)];
  *a_W = X_WC.linear() * j.axis_J;
  *o_W = X_WC.translation();
}

}  // namespace graspq::kinematics
