#include "graspq/planner/hand_statics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/SVD>

#include "graspq/common/error.h"
#include "graspq/kinematics/actuation.h"

namespace graspq::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The columns of the statics before they are assembled into T and N.
struct Columns {
  std::vector<Eigen::VectorXd> t;  // transmission columns
  std::vector<double> effort;      // |e| ≤ effort per transmission column
  std::vector<Eigen::VectorXd> n;  // structure columns
  std::vector<double> n_lower, n_upper;
};

Eigen::MatrixXd Stack(const Columns& c, int nq) {
  Eigen::MatrixXd M(nq, static_cast<Eigen::Index>(c.t.size() + c.n.size()));
  Eigen::Index k = 0;
  for (const Eigen::VectorXd& v : c.t) M.col(k++) = v;
  for (const Eigen::VectorXd& v : c.n) M.col(k++) = v;
  return M;
}

Eigen::Index Rank(const Eigen::MatrixXd& M) {
  if (M.cols() == 0) return 0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
  const Eigen::VectorXd& sv = svd.singularValues();
  Eigen::Index rank = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i) rank += sv[i] > 1e-10 * sv[0] ? 1 : 0;
  return rank;
}

// The hand's actuators as columns (hand_statics.h); false if [T N] is rank-deficient.
bool ActuatorColumns(const kinematics::HandModel& hand, Columns* c, HandStaticsModel* out) {
  const int nq = hand.nq();
  const Eigen::MatrixXd R = kinematics::ActuationSynergyMatrix(hand);
  const Eigen::VectorXd efforts = kinematics::ActuatorEffortLimits(hand);
  std::vector<bool> driven(static_cast<std::size_t>(nq), false);
  for (int a = 0; a < hand.na(); ++a) {
    const Eigen::VectorXd r = R.col(a);
    const double e = efforts[a] > 0.0 ? efforts[a] : kInf;
    out->effort_source.push_back(std::isfinite(e) ? "actuator_effort" : "joint_efforts");
    if (r.squaredNorm() == 0.0) continue;
    for (int k = 0; k < nq; ++k) driven[static_cast<std::size_t>(k)] = driven[static_cast<std::size_t>(k)] || r[k] != 0.0;
    if (hand.actuators[static_cast<std::size_t>(a)].adaptive) {
      c->t.push_back(r);
    } else {
      c->t.push_back(r / r.squaredNorm());
      // Structure: the torques on the coupled joints orthogonal to r (a basis of {v : rᵀv = 0}
      // with support on the joints of r), two-sided (the linkage).
      std::vector<int> support;
      for (int k = 0; k < nq; ++k) {
        if (r[k] != 0.0) support.push_back(k);
      }
      const auto m = static_cast<Eigen::Index>(support.size());
      Eigen::VectorXd rs(m);
      for (Eigen::Index i = 0; i < m; ++i) rs[i] = r[support[static_cast<std::size_t>(i)]];
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(rs.transpose(), Eigen::ComputeFullV);
      for (Eigen::Index col = 1; col < m; ++col) {
        Eigen::VectorXd v = Eigen::VectorXd::Zero(nq);
        for (Eigen::Index i = 0; i < m; ++i) v[support[static_cast<std::size_t>(i)]] = svd.matrixV()(i, col);
        c->n.push_back(v);
        c->n_lower.push_back(-kInf);
        c->n_upper.push_back(kInf);
      }
    }
    c->effort.push_back(e);
  }
  for (int k = 0; k < nq; ++k) {  // joints no actuator drives: driven alone, joint limit only
    if (driven[static_cast<std::size_t>(k)]) continue;
    c->t.push_back(Eigen::VectorXd::Unit(nq, k));
    c->effort.push_back(kInf);
  }
  const Eigen::MatrixXd M = Stack(*c, nq);
  return Rank(M) == M.cols();
}

}  // namespace

std::vector<JointStop> JointsAtStops(const kinematics::HandModel& hand, const Eigen::VectorXd& q,
                                     double tolerance) {
  kinematics::CheckJointVector(hand, q, "joint stops: q");
  const Eigen::VectorXd lower = kinematics::LowerLimits(hand);
  const Eigen::VectorXd upper = kinematics::UpperLimits(hand);
  std::vector<JointStop> out;
  for (int k = 0; k < hand.nq(); ++k) {
    if (std::isfinite(upper[k]) && q[k] >= upper[k] - tolerance) {
      out.push_back({k, 1});
    } else if (std::isfinite(lower[k]) && q[k] <= lower[k] + tolerance) {
      out.push_back({k, -1});
    }
  }
  return out;
}

std::vector<JointStop> BlockedLinkStops(const kinematics::HandModel& hand, const std::vector<int>& blocked_links,
                                        const std::vector<JointStop>& at_limits) {
  const int nq = hand.nq();
  Eigen::VectorXd closing = Eigen::VectorXd::Zero(nq);
  const Eigen::MatrixXd R = kinematics::ActuationSynergyMatrix(hand);
  for (int a = 0; a < hand.na(); ++a) closing += hand.actuators[static_cast<std::size_t>(a)].closing_sign * R.col(a);
  std::vector<bool> taken(static_cast<std::size_t>(nq), false);
  for (const JointStop& s : at_limits) taken[static_cast<std::size_t>(s.joint)] = true;
  std::vector<JointStop> out;
  for (int link : blocked_links) {
    const std::vector<bool> moving = kinematics::CoordinatesMovingLink(hand, link);
    for (int k = nq - 1; k >= 0; --k) {
      if (!moving[static_cast<std::size_t>(k)] || closing[k] == 0.0) continue;
      if (!taken[static_cast<std::size_t>(k)]) out.push_back({k, closing[k] > 0.0 ? 1 : -1});
      taken[static_cast<std::size_t>(k)] = true;
      break;
    }
  }
  return out;
}

Eigen::VectorXd SynergyEffortLimits(const Eigen::MatrixXd& S, const Eigen::VectorXd& joint_torque_limits) {
  GRASPQ_THROW_UNLESS(S.rows() == joint_torque_limits.size(), "synergy effort limits: S has ", S.rows(),
                      " rows, expected n_q = ", joint_torque_limits.size());
  Eigen::VectorXd out = Eigen::VectorXd::Constant(S.cols(), kInf);
  for (Eigen::Index j = 0; j < S.cols(); ++j) {
    for (Eigen::Index k = 0; k < S.rows(); ++k) {
      if (S(k, j) != 0.0) out[j] = std::min(out[j], joint_torque_limits[k] / std::abs(S(k, j)));
    }
  }
  return out;
}

HandStaticsModel BuildHandStatics(const kinematics::HandModel& hand,
                                  const std::vector<Eigen::MatrixXd>& jacobians,
                                  const Eigen::VectorXd& joint_torque_limits,
                                  const Eigen::VectorXd& caps,
                                  const HandStaticsOptions& options) {
  const int nq = hand.nq();
  GRASPQ_THROW_UNLESS(joint_torque_limits.size() == nq, "hand statics: expected ", nq,
                      " joint torque limits, got ", joint_torque_limits.size());
  const bool synergies = options.synergies.cols() > 0;
  GRASPQ_THROW_UNLESS(!synergies || options.synergies.rows() == nq, "hand statics: synergy matrix has ",
                      options.synergies.rows(), " rows, expected n_q = ", nq);
  for (const JointStop& stop : options.stops) {
    GRASPQ_THROW_UNLESS(stop.joint >= 0 && stop.joint < nq && (stop.side == 1 || stop.side == -1),
                        "hand statics: stop at joint ", stop.joint, " side ", stop.side,
                        " (expected 0 <= joint < ", nq, ", side +1 or -1)");
  }
  HandStaticsModel out;
  quality::HandStatics& s = out.statics;
  s.jacobians = jacobians;
  s.joint_torque_limits = joint_torque_limits;
  s.contact_caps = caps;
  s.effort_lower.resize(0);
  s.effort_upper.resize(0);
  Columns c;
  if (synergies) {
    out.transmission = "synergies";
    GRASPQ_THROW_UNLESS(Rank(options.synergies) == options.synergies.cols(),
                        "hand statics: the synergy matrix (", nq, " x ", options.synergies.cols(),
                        ") needs full column rank");
    const Eigen::VectorXd sigma = SynergyEffortLimits(options.synergies, joint_torque_limits);
    for (Eigen::Index j = 0; j < options.synergies.cols(); ++j) {
      c.t.push_back(options.synergies.col(j));
      c.effort.push_back(sigma[j]);
      out.effort_source.push_back("joint_limits");
    }
  } else if (hand.na() == 0) {
    out.transmission = "independent_joints";
    return out;
  } else if (!ActuatorColumns(hand, &c, &out)) {  // overlapping actuators: joints driven alone
    out.transmission = "independent_joints_overlapping";
    return out;
  } else {
    out.transmission = "actuators";
  }
  // Stops: one-sided columns, kept while they add to the span (full column rank of [T N]).
  std::vector<JointStop> stops = options.stops;
  std::stable_sort(stops.begin(), stops.end(), [](const JointStop& a, const JointStop& b) { return a.joint > b.joint; });
  for (const JointStop& stop : stops) {
    Columns trial = c;
    trial.n.push_back(Eigen::VectorXd::Unit(nq, stop.joint));
    trial.n_lower.push_back(stop.side > 0 ? -kInf : 0.0);
    trial.n_upper.push_back(stop.side > 0 ? 0.0 : kInf);
    const Eigen::MatrixXd M = Stack(trial, nq);
    if (Rank(M) == M.cols()) {
      c = std::move(trial);
      ++out.stops_used;
    } else {
      ++out.stops_dropped;
    }
  }
  const auto nt = static_cast<Eigen::Index>(c.t.size());
  const auto ns = static_cast<Eigen::Index>(c.n.size());
  const Eigen::MatrixXd M = Stack(c, nq);
  s.transmission = M.leftCols(nt);
  s.effort_upper.resize(nt);
  for (Eigen::Index k = 0; k < nt; ++k) s.effort_upper[k] = c.effort[static_cast<std::size_t>(k)];
  s.effort_lower = -s.effort_upper;
  if (ns > 0) {
    s.structure = M.rightCols(ns);
    s.structure_lower.resize(ns);
    s.structure_upper.resize(ns);
    for (Eigen::Index k = 0; k < ns; ++k) {
      s.structure_lower[k] = c.n_lower[static_cast<std::size_t>(k)];
      s.structure_upper[k] = c.n_upper[static_cast<std::size_t>(k)];
    }
  }
  return out;
}

}  // namespace graspq::planner
