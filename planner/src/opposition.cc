#include "graspq/planner/opposition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>

namespace graspq::planner {

double FingertipSpan(const kinematics::HandModel& hand, const kinematics::LinkPoses& X_H, const Eigen::Vector3d& o_H) {
  const Eigen::Matrix3Xd tips = kinematics::FingertipPositions(hand, X_H);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  int n = 0;
  for (Eigen::Index f = 0; f < tips.cols(); ++f) {
    if (!tips.col(f).allFinite()) continue;
    const double x = o_H.dot(tips.col(f));
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    ++n;
  }
  return n >= 2 ? hi - lo : 0.0;
}

OppositionAxis HandOppositionAxis(const kinematics::HandModel& hand, const Eigen::Vector3d& a_H) {
  OppositionAxis out;
  const int nq = hand.nq();
  Eigen::VectorXd pull = Eigen::VectorXd::Zero(nq);
  for (const auto& a : hand.actuators) {
    if (a.closing_sign != 0 && a.ratios.size() == nq) pull += a.closing_sign * a.ratios;
  }
  if (pull.cwiseAbs().maxCoeff() == 0 || hand.fingers.size() < 2) return out;
  Eigen::VectorXd q_open =
      hand.open_posture.size() == nq ? hand.open_posture : Eigen::VectorXd::Zero(nq);
  q_open = kinematics::ClampToLimits(hand, q_open);
  const Eigen::VectorXd lower = kinematics::LowerLimits(hand), upper = kinematics::UpperLimits(hand);
  Eigen::VectorXd q_mid = q_open;
  for (int k = 0; k < nq; ++k) {
    if (pull[k] == 0) continue;
    const double limit = pull[k] > 0 ? upper[k] : lower[k];
    if (std::isfinite(limit)) q_mid[k] += 0.5 * (limit - q_open[k]);
  }
  const kinematics::LinkPoses X_open = kinematics::ForwardKinematics(hand, Eigen::Isometry3d::Identity(), q_open);
  const kinematics::LinkPoses X_mid = kinematics::ForwardKinematics(hand, Eigen::Isometry3d::Identity(), q_mid);
  const Eigen::Matrix3Xd t0 = kinematics::FingertipPositions(hand, X_open);
  const Eigen::Matrix3Xd t1 = kinematics::FingertipPositions(hand, X_mid);
  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - a_H * a_H.transpose();
  std::vector<Eigen::Vector3d> moves;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (Eigen::Index f = 0; f < t0.cols(); ++f) {
    if (!t0.col(f).allFinite() || !t1.col(f).allFinite()) continue;
    const Eigen::Vector3d d = across * (t1.col(f) - t0.col(f));
    if (d.norm() < 1e-6) continue;
    moves.push_back(d);
  }
  if (moves.size() < 2) return out;
  // Relative to their mean: a motion common to every fingertip is one the wrist could make; it does not squeeze.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& d : moves) mean += d;
  mean /= static_cast<double>(moves.size());
  for (Eigen::Vector3d& d : moves) {
    d -= mean;
    M += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
  Eigen::Vector3d o = across * eig.eigenvectors().col(2);
  if (o.norm() < 1e-9) return out;
  o.normalize();
  bool plus = false, minus = false;
  for (const Eigen::Vector3d& d : moves) {
    const double c = d.dot(o);
    if (c > 0.2 * d.norm()) plus = true;
    if (c < -0.2 * d.norm()) minus = true;
  }
  if (!plus || !minus) return out;
  out.valid = true;
  out.o_H = o;
  out.aperture = FingertipSpan(hand, X_open, o);
  return out;
}

}  // namespace graspq::planner
