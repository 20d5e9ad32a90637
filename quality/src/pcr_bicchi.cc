// The Bicchi-cost PCR (SynGrasp's SG_PCR; docs/robustness.md, "PCR, method bicchi_cost").
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "graspq/quality/robustness.h"
#include "robustness_internal.h"

namespace graspq::quality::internal {
namespace {

// Bicchi's cost V(y) with gradient and Hessian in y.
double BicchiCost(const Prepared& p, const Structure& s, const BicchiV& v, const Eigen::VectorXd& y,
                  Eigen::VectorXd* grad, Eigen::MatrixXd* hess) {
  const Eigen::MatrixXd& E = s.E.basis;
  const Eigen::VectorXd lambda = s.lambda0 + E * y;
  Eigen::VectorXd gl = Eigen::VectorXd::Zero(s.m);
  Eigen::MatrixXd Hl = Eigen::MatrixXd::Zero(s.m, s.m);
  double V = 0.0;
  double d1 = 0.0, d2 = 0.0;
  for (std::size_t a = 0; a < s.active.size(); ++a) {
    const int i = s.active[a];
    const int o = s.offset[a];
    if (s.states[i] == ContactState::kSticking) {
      const Eigen::Vector3d f = lambda.segment<3>(o);
      const Eigen::Vector3d n = p.frame[i].col(2);
      const double nf = f.norm();
      const double fn = n.dot(f);
      const double alpha = 1.0 / std::sqrt(1.0 + p.mu[i] * p.mu[i]);
      Eigen::Vector3d u = Eigen::Vector3d::Zero();
      Eigen::Matrix3d Pn = Eigen::Matrix3d::Zero();
      if (nf > 0.0) {
        u = f / nf;
        Pn = (Eigen::Matrix3d::Identity() - u * u.transpose()) / nf;
      }
      // σ_c = f_min − nᵀf
      V += v(p.fmin - fn, &d1, &d2);
      gl.segment<3>(o) += d1 * (-n);
      Hl.block<3, 3>(o, o) += d2 * n * n.transpose();
      // σ_max = ‖f‖ − f_max
      if (p.limit) {
        V += v(nf - p.fmax[i], &d1, &d2);
        gl.segment<3>(o) += d1 * u;
        Hl.block<3, 3>(o, o) += d2 * u * u.transpose() + d1 * Pn;
      }
      // σ_f = α‖f‖ − nᵀf
      V += v(alpha * nf - fn, &d1, &d2);
      const Eigen::Vector3d g = alpha * u - n;
      gl.segment<3>(o) += d1 * g;
      Hl.block<3, 3>(o, o) += d2 * g * g.transpose() + d1 * alpha * Pn;
    } else {
      const double fn = lambda[o];
      V += v(p.fmin - fn, &d1, &d2);
      gl[o] += -d1;
      Hl(o, o) += d2;
      if (p.limit) {
        const double sg = fn >= 0.0 ? 1.0 : -1.0;
        V += v(std::abs(fn) - p.fmax[i], &d1, &d2);
        gl[o] += d1 * sg;
        Hl(o, o) += d2;
      }
    }
  }
  if (grad) *grad = E.transpose() * gl;
  if (hess) *hess = E.transpose() * Hl * E;
  return V;
}

}  // namespace

PcrResult SolveBicchi(const Prepared& p, const Structure& s, const PcrOptions& opt,
                      const Eigen::VectorXd& warm_world) {
  PcrResult exact = SolveExact(p, s, opt, warm_world);
  PcrResult r = exact;
  r.method = PcrMethod::kBicchiCost;
  const double nca = static_cast<double>(s.active.size());
  if (exact.status == PcrStatus::kUnbounded) {
    // Without d_max the cost decreases to 0 along the unbounded direction: PCR_cost is unbounded too.
    r.value = kInf;
    return r;
  }
  if (exact.status == PcrStatus::kNoFeasibleForce || exact.status == PcrStatus::kSolverFailure) {
    r.value = 0.0;
    const BicchiV v(opt.bicchi_k);
    r.bicchi_cost = BicchiCost(p, s, v, exact.y, nullptr, nullptr) / nca;
    return r;
  }
  if (exact.status == PcrStatus::kCapped) {
    // Undecided boundedness: the cost at the exact point gives a lower bound nc / V(y) ≤ nc / V*.
    const BicchiV v(opt.bicchi_k);
    r.bicchi_cost = BicchiCost(p, s, v, exact.y, nullptr, nullptr) / nca;
    r.value = 1.0 / r.bicchi_cost;
    return r;
  }
  const BicchiV v(opt.bicchi_k);
  const int d = s.E.dimension;
  Eigen::VectorXd y = exact.y;
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  double V = BicchiCost(p, s, v, y, &g, &H);
  int it = 0;
  bool ok = true;
  for (; it < 200 && d > 0; ++it) {
    Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
    Eigen::VectorXd dy = -ldlt.solve(g);
    if (ldlt.info() != Eigen::Success || !dy.allFinite() || g.dot(dy) >= 0.0) {
      Eigen::MatrixXd Hr = H;
      Hr.diagonal().array() += 1e-12 * std::max(1.0, H.diagonal().cwiseAbs().maxCoeff()) +
                               1e-300;
      dy = -Hr.ldlt().solve(g);
      if (!dy.allFinite() || g.dot(dy) >= 0.0) dy = -g;
    }
    const double dec = -g.dot(dy);
    if (dec <= 1e-15 * V) break;
    double alpha = 1.0;
    double Vn = V;
    Eigen::VectorXd yn;
    int bt = 0;
    for (; bt < 60; ++bt) {
      yn = y + alpha * dy;
      Vn = BicchiCost(p, s, v, yn, nullptr, nullptr);
      if (std::isfinite(Vn) && Vn <= V - 1e-4 * alpha * dec) break;
      alpha *= 0.5;
    }
    if (bt == 60) {
      // No measurable decrease: at the optimum to machine precision unless the decrement is large.
      ok = dec <= 1e-8 * V;
      break;
    }
    y = yn;
    V = BicchiCost(p, s, v, y, &g, &H);
  }
  r.newton_steps += it;
  FillForces(p, s, y, &r);
  r.min_margin = exact.min_margin;
  r.bicchi_cost = V / nca;
  for (Margin& m : r.margins) m.weight = 0.0;
  MarkActive(ForceScale(p, s), &r);
  r.value = nca / V;
  r.status = ok ? PcrStatus::kOptimal : PcrStatus::kSolverFailure;
  return r;
}

}  // namespace graspq::quality::internal
