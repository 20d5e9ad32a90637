#include "graspq/planner/hand_statics.h"

#include <cmath>
#include <limits>

#include <Eigen/SVD>

#include "graspq/common/error.h"
#include "graspq/kinematics/actuation.h"

namespace graspq::planner {

HandStaticsModel BuildHandStatics(const kinematics::HandModel& hand,
                                  const std::vector<Eigen::MatrixXd>& jacobians,
                                  const Eigen::VectorXd& joint_torque_limits,
                                  const Eigen::VectorXd& caps) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int nq = hand.nq();
  GRASPQ_THROW_UNLESS(joint_torque_limits.size() == nq, "hand statics: expected ", nq,
                      " joint torque limits, got ", joint_torque_limits.size());
  HandStaticsModel out;
  quality::HandStatics& s = out.statics;
  s.jacobians = jacobians;
  s.joint_torque_limits = joint_torque_limits;
  s.contact_caps = caps;
  const Eigen::MatrixXd R = kinematics::ActuationSynergyMatrix(hand);
  const Eigen::VectorXd efforts = kinematics::ActuatorEffortLimits(hand);
  if (hand.na() == 0) {
    out.transmission = "independent_joints";
    s.effort_lower.resize(0);
    s.effort_upper.resize(0);
    return out;
  }
  std::vector<Eigen::VectorXd> t_cols;
  std::vector<double> t_effort;
  std::vector<Eigen::VectorXd> n_cols;
  std::vector<bool> driven(static_cast<std::size_t>(nq), false);
  for (int a = 0; a < hand.na(); ++a) {
    const Eigen::VectorXd r = R.col(a);
    const double e = efforts[a] > 0.0 ? efforts[a] : kInf;
    out.effort_source.push_back(std::isfinite(e) ? "actuator_effort" : "joint_efforts");
    if (r.squaredNorm() == 0.0) continue;
    for (int k = 0; k < nq; ++k) driven[static_cast<std::size_t>(k)] = driven[static_cast<std::size_t>(k)] || r[k] != 0.0;
    if (hand.actuators[static_cast<std::size_t>(a)].adaptive) {
      t_cols.push_back(r);
    } else {
      t_cols.push_back(r / r.squaredNorm());
      // Structure: the torques on the coupled joints orthogonal to r (a basis of {v : rᵀv = 0}
      // with support on the joints of r).
      std::vector<int> support;
      for (int k = 0; k < nq; ++k) {
        if (r[k] != 0.0) support.push_back(k);
      }
      const auto m = static_cast<Eigen::Index>(support.size());
      Eigen::VectorXd rs(m);
      for (Eigen::Index i = 0; i < m; ++i) rs[i] = r[support[static_cast<std::size_t>(i)]];
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(rs.transpose(), Eigen::ComputeFullV);
      for (Eigen::Index c = 1; c < m; ++c) {
        Eigen::VectorXd v = Eigen::VectorXd::Zero(nq);
        for (Eigen::Index i = 0; i < m; ++i) v[support[static_cast<std::size_t>(i)]] = svd.matrixV()(i, c);
        n_cols.push_back(v);
      }
    }
    t_effort.push_back(e);
  }
  for (int k = 0; k < nq; ++k) {  // joints no actuator drives: driven alone, joint limit only
    if (driven[static_cast<std::size_t>(k)]) continue;
    t_cols.push_back(Eigen::VectorXd::Unit(nq, k));
    t_effort.push_back(kInf);
  }
  const auto nt = static_cast<Eigen::Index>(t_cols.size());
  const auto ns = static_cast<Eigen::Index>(n_cols.size());
  Eigen::MatrixXd M(nq, nt + ns);
  for (Eigen::Index c = 0; c < nt; ++c) M.col(c) = t_cols[static_cast<std::size_t>(c)];
  for (Eigen::Index c = 0; c < ns; ++c) M.col(nt + c) = n_cols[static_cast<std::size_t>(c)];
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
  const Eigen::VectorXd sv = svd.singularValues();
  Eigen::Index rank = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i) rank += sv[i] > 1e-10 * sv[0] ? 1 : 0;
  if (rank < M.cols()) {  // overlapping actuators: fall back to independently driven joints
    out.transmission = "independent_joints_overlapping";
    s.effort_lower.resize(0);
    s.effort_upper.resize(0);
    return out;
  }
  out.transmission = "actuators";
  s.transmission = M.leftCols(nt);
  if (ns > 0) s.structure = M.rightCols(ns);
  s.effort_upper.resize(nt);
  for (Eigen::Index c = 0; c < nt; ++c) s.effort_upper[c] = t_effort[static_cast<std::size_t>(c)];
  s.effort_lower = -s.effort_upper;
  return out;
}

}  // namespace graspq::planner
