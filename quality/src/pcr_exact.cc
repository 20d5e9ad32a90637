// The exact PCR (eq. (18)): max_y min_k d_k(λ₀ + E y) as a scaled SOCP (docs/robustness.md, "Solver").
#include <algorithm>
#include <cmath>
#include <vector>

#include "graspq/quality/robustness.h"
#include "graspq/quality/socp.h"
#include "robustness_internal.h"

namespace graspq::quality::internal {

PcrResult SolveExact(const Prepared& p, const Structure& s, const PcrOptions& opt,
                     const Eigen::VectorXd& warm_world) {
  PcrResult r;
  r.method = PcrMethod::kExact;
  r.states = s.states;
  r.rank_grasp_matrix = s.rank;
  r.sigma_max_right_inverse = s.sigma_max;
  const int d = s.E.dimension;
  r.internal_force_dimension = d;
  const double F = ForceScale(p, s);
  const Eigen::MatrixXd& E = s.E.basis;

  if (d == 0) {
    FillForces(p, s, Eigen::VectorXd::Zero(0), &r);
    r.min_margin = MinMargin(r.margins);
    r.dual_bound = r.min_margin;
    MarkActive(F, &r);
    for (Margin& m : r.margins) m.weight = 0.0;
  } else {
    // Scaled SOCP in x = (ỹ, t̃): y = F ỹ, t = F t̃. `ball` > 0 adds ‖ỹ‖ ≤ ball (needed without d_max,
    // where the feasible set is unbounded).
    std::vector<double> tcoef;  // |t coefficient| of each margin cone (for dual weights)
    auto build = [&](const Eigen::VectorXd& l0, double fmin, double ball_radius) {
    int rows = 0, cones = 0;
    for (int i : s.active) {
      if (s.states[i] == ContactState::kSticking) {
        rows += 1 + 3 + (p.limit ? 4 : 0);
        cones += p.limit ? 3 : 2;
      } else {
        rows += 1 + (p.limit ? 2 : 0);
        cones += p.limit ? 2 : 1;
      }
    }
    const bool ball = ball_radius > 0.0;
    if (ball) {
      rows += 1 + d;
      ++cones;
    }
    SocpProblem prob;
    prob.c = Eigen::VectorXd::Zero(d + 1);
    prob.c[d] = 1.0;
    prob.A = Eigen::MatrixXd::Zero(rows, d + 1);
    prob.b = Eigen::VectorXd::Zero(rows);
    prob.cone_dims.reserve(cones);
    tcoef.clear();
    int row = 0;
    for (std::size_t a = 0; a < s.active.size(); ++a) {
      const int i = s.active[a];
      const int o = s.offset[a];
      if (s.states[i] == ContactState::kSticking) {
        const Eigen::Vector3d n = p.frame[i].col(2);
        const Eigen::Matrix<double, 3, 2> T = p.frame[i].leftCols<2>();
        const auto Ei = E.middleRows<3>(o);
        const Eigen::Vector3d li = l0.segment<3>(o);
        // d_c: nᵀλ − f_min − t ≥ 0
        prob.A.row(row).head(d) = n.transpose() * Ei;
        prob.A(row, d) = -1.0;
        prob.b[row] = n.dot(li) - fmin;
        prob.cone_dims.push_back(1);
        tcoef.push_back(1.0);
        ++row;
        // d_f: μ nᵀλ − √(1+μ²) t ≥ ‖Tᵀλ‖
        const double mu = p.mu[i];
        prob.A.row(row).head(d) = mu * n.transpose() * Ei;
        prob.A(row, d) = -std::sqrt(1.0 + mu * mu);
        prob.b[row] = mu * n.dot(li);
        prob.A.block(row + 1, 0, 2, d) = T.transpose() * Ei;
        prob.b.segment<2>(row + 1) = T.transpose() * li;
        prob.cone_dims.push_back(3);
        tcoef.push_back(std::sqrt(1.0 + mu * mu));
        row += 3;
        if (p.limit) {
          // d_max: f_max − t ≥ ‖λ‖
          prob.A(row, d) = -1.0;
          prob.b[row] = p.fmax[i] / F;
          prob.A.block(row + 1, 0, 3, d) = Ei;
          prob.b.segment<3>(row + 1) = li;
          prob.cone_dims.push_back(4);
          tcoef.push_back(1.0);
          row += 4;
        }
      } else {
        const auto e = E.row(o);
        prob.A.row(row).head(d) = e;
        prob.A(row, d) = -1.0;
        prob.b[row] = l0[o] - fmin;
        prob.cone_dims.push_back(1);
        tcoef.push_back(1.0);
        ++row;
        if (p.limit) {
          prob.A(row, d) = -1.0;
          prob.b[row] = p.fmax[i] / F;
          prob.A.block(row + 1, 0, 1, d) = e;
          prob.b[row + 1] = l0[o];
          prob.cone_dims.push_back(2);
          tcoef.push_back(1.0);
          row += 2;
        }
      }
    }
    if (ball) {
      prob.b[row] = ball_radius;
      prob.A.block(row + 1, 0, d, d).setIdentity();
      prob.cone_dims.push_back(1 + d);
      row += 1 + d;
    }
    return prob;
    };
    const Eigen::VectorXd l0 = s.lambda0 / F;
    const double fmin = p.fmin / F;
    const bool ball = !p.limit;
    const double ball_radius = ball ? 1e6 : 0.0;
    if (ball) {
      // Recession test: with f0 = 0 and f_min = 0 the margins are homogeneous; a positive max-min over
      // the unit ball means the margins grow without bound along that direction.
      const SocpProblem hom = build(Eigen::VectorXd::Zero(l0.size()), 0.0, 1.0);
      Eigen::VectorXd xh = Eigen::VectorXd::Zero(d + 1);
      xh[d] = -1.0;
      const SocpResult hr = SolveSocp(hom, xh, opt.socp);
      if (hr.value > 1e-7) {
        r.status = PcrStatus::kUnbounded;
        r.value = kInf;
        r.min_margin = kInf;
        FillForces(p, s, F * hr.x.head(d), &r);
        r.newton_steps = hr.newton_steps;
        return r;
      }
    }
    const SocpProblem prob = build(l0, fmin, ball_radius);
    // Start: warm force projected on E (or y = 0), t below every margin.
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(d + 1);
    if (warm_world.size() == 3 * p.nc) {
      const Eigen::VectorXd lw = s.M.transpose() * warm_world / F;
      x0.head(d) = E.transpose() * (lw - l0);
      if (ball && x0.head(d).norm() > 0.5 * ball_radius) x0.head(d).setZero();
    }
    {
      const std::vector<Margin> m0 = EvaluateMargins(p, s, F * (l0 + E * x0.head(d)));
      x0[d] = MinMargin(m0) / F - 1.0;
    }
    const SocpResult sr = SolveSocp(prob, x0, opt.socp);
    r.newton_steps = sr.newton_steps;
    const Eigen::VectorXd y = F * sr.x.head(d);
    FillForces(p, s, y, &r);
    r.min_margin = MinMargin(r.margins);
    r.dual_bound = F * sr.dual_value;
    r.dual_residual = sr.dual_residual;
    // Dual weights: cone order equals margin order (d_c, d_f, d_max per contact; ball last).
    int cone = 0, off = 0;
    for (std::size_t k = 0; k < r.margins.size(); ++k) {
      r.margins[k].weight = sr.dual[off] * tcoef[k];
      off += prob.cone_dims[cone++];
    }
    MarkActive(F, &r);
    if (sr.status != SocpStatus::kOptimal) {
      r.status = PcrStatus::kSolverFailure;
      r.value = std::max(0.0, r.min_margin) / s.sigma_max;
      return r;
    }
  }
  if (r.min_margin > opt.feasibility_tolerance * F) {
    r.status = PcrStatus::kOptimal;
    r.value = r.min_margin / s.sigma_max;
  } else {
    r.status = PcrStatus::kNoFeasibleForce;
    r.value = 0.0;
  }
  return r;
}

}  // namespace graspq::quality::internal
