#include "graspq/kinematics/jacobian.h"

#include "graspq/common/error.h"

namespace graspq::kinematics {
namespace {

void CheckLink(const HandModel& model, const LinkPoses& X_WL, int link, const char* what) {
  GRASPQ_THROW_UNLESS(link >= 0 && link < static_cast<int>(model.links.size()), what, ": link index ",
                      link, " out of range (hand '", model.name, "' has ", model.links.size(), " links)");
  GRASPQ_THROW_UNLESS(X_WL.size() == model.links.size(), what, ": ", X_WL.size(), " link poses for ",
                      model.links.size(), " links (run ForwardKinematics on this model)");
}

}  // namespace

void PointJacobianInto(const HandModel& model, const LinkPoses& X_WL, int link,
                       const Eigen::Vector3d& p_W, Eigen::Ref<Eigen::Matrix3Xd> J) {
  J.setZero();
  for (int l = link; l > 0; l = model.links[static_cast<size_t>(l)].parent_link) {
    const Link& lk = model.links[static_cast<size_t>(l)];
    const Joint& j = model.joints[static_cast<size_t>(lk.parent_joint)];
    if (!j.movable()) continue;
    const Eigen::Isometry3d& X_WC = X_WL[static_cast<size_t>(l)];
    const Eigen::Vector3d a_W = X_WC.linear() * j.axis_J;
    if (j.type == JointType::kPrismatic) {
      J.col(j.q_index) += j.multiplier * a_W;
    } else {
      J.col(j.q_index) += j.multiplier * a_W.cross(p_W - X_WC.translation());
    }
  }
}

Eigen::Matrix3Xd PointJacobian(const HandModel& model, const LinkPoses& X_WL, int link,
                               const Eigen::Vector3d& p_W) {
  CheckLink(model, X_WL, link, "PointJacobian");
  Eigen::Matrix3Xd J(3, model.nq());
  PointJacobianInto(model, X_WL, link, p_W, J);
  return J;
}

Eigen::Matrix3Xd LinkAngularJacobian(const HandModel& model, const LinkPoses& X_WL, int link) {
  CheckLink(model, X_WL, link, "LinkAngularJacobian");
  Eigen::Matrix3Xd J = Eigen::Matrix3Xd::Zero(3, model.nq());
  for (int l = link; l > 0; l = model.links[static_cast<size_t>(l)].parent_link) {
    const Link& lk = model.links[static_cast<size_t>(l)];
    const Joint& j = model.joints[static_cast<size_t>(lk.parent_joint)];
    if (j.type == JointType::kRevolute || j.type == JointType::kContinuous) {
      J.col(j.q_index) += j.multiplier * (X_WL[static_cast<size_t>(l)].linear() * j.axis_J);
    }
  }
  return J;
}

void HandJacobianInto(const HandModel& model, const LinkPoses& X_WL,
                      const std::vector<WorldLinkPoint>& contacts, Eigen::MatrixXd* J) {
  const Eigen::Index rows = 3 * static_cast<Eigen::Index>(contacts.size());
  if (J->rows() != rows || J->cols() != model.nq()) J->resize(rows, model.nq());
  for (size_t i = 0; i < contacts.size(); ++i) {
    PointJacobianInto(model, X_WL, contacts[i].link, contacts[i].p_W,
                      J->middleRows<3>(3 * static_cast<Eigen::Index>(i)));
  }
}

Eigen::MatrixXd HandJacobian(const HandModel& model, const LinkPoses& X_WL,
                             const std::vector<WorldLinkPoint>& contacts) {
  for (const WorldLinkPoint& c : contacts) CheckLink(model, X_WL, c.link, "HandJacobian");
  Eigen::MatrixXd J;
  HandJacobianInto(model, X_WL, contacts, &J);
  return J;
}

Eigen::MatrixXd HandJacobian(const HandModel& model, const LinkPoses& X_WL,
                             const std::vector<LinkPoint>& contacts) {
  std::vector<WorldLinkPoint> world;
  world.reserve(contacts.size());
  for (const LinkPoint& c : contacts) {
    CheckLink(model, X_WL, c.link, "HandJacobian");
    world.push_back({c.link, X_WL[static_cast<size_t>(c.link)] * c.p_L});
  }
  Eigen::MatrixXd J;
  HandJacobianInto(model, X_WL, world, &J);
  return J;
}

Eigen::MatrixXd HandJacobian(const HandModel& model, const Eigen::Isometry3d& X_WH,
                             const Eigen::VectorXd& q, const std::vector<LinkPoint>& contacts) {
  return HandJacobian(model, ForwardKinematics(model, X_WH, q), contacts);
}

}  // namespace graspq::kinematics
