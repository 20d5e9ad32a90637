// The exact PCR (eq. (18)): max_y min_k d_k(λ₀ + E y) as a scaled SOCP (docs/robustness.md, "Solver").
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/SVD>

#include "graspq/quality/robustness.h"
#include "graspq/quality/socp.h"
#include "robustness_internal.h"

namespace graspq::quality::internal {
namespace {

// The scaled margin SOCP in x = (ỹ, t̃) (y = F ỹ, t = F t̃): maximise t̃ subject to one cone per margin
// of eq. (15), in margin order (d_c, d_f, d_max per contact), at λ̃ = l0 + E ỹ with f_min = fmin
// (both already divided by F). `ball_radius` > 0 appends the cone ‖ỹ‖ ≤ ball_radius last.
struct MarginSocp {
  SocpProblem problem;
  std::vector<double> tcoef;  // |t coefficient| of each margin cone (dual weights, margin rates)
};

MarginSocp BuildMarginSocp(const Prepared& p, const Structure& s, const Eigen::VectorXd& l0,
                           double fmin, double F, double ball_radius) {
  const Eigen::MatrixXd& E = s.E.basis;
  const int d = s.E.dimension;
  MarginSocp out;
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
  out.problem.c = Eigen::VectorXd::Zero(d + 1);
  out.problem.c[d] = 1.0;
  out.problem.A = Eigen::MatrixXd::Zero(rows, d + 1);
  out.problem.b = Eigen::VectorXd::Zero(rows);
  out.problem.cone_dims.reserve(cones);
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
      out.problem.A.row(row).head(d) = n.transpose() * Ei;
      out.problem.A(row, d) = -1.0;
      out.problem.b[row] = n.dot(li) - fmin;
      out.problem.cone_dims.push_back(1);
      out.tcoef.push_back(1.0);
      ++row;
      // d_f: μ nᵀλ − √(1+μ²) t ≥ ‖Tᵀλ‖
      const double mu = p.mu[i];
      out.problem.A.row(row).head(d) = mu * n.transpose() * Ei;
      out.problem.A(row, d) = -std::sqrt(1.0 + mu * mu);
      out.problem.b[row] = mu * n.dot(li);
      out.problem.A.block(row + 1, 0, 2, d) = T.transpose() * Ei;
      out.problem.b.segment<2>(row + 1) = T.transpose() * li;
      out.problem.cone_dims.push_back(3);
      out.tcoef.push_back(std::sqrt(1.0 + mu * mu));
      row += 3;
      if (p.limit) {
        // d_max: f_max − t ≥ ‖λ‖
        out.problem.A(row, d) = -1.0;
        out.problem.b[row] = p.fmax[i] / F;
        out.problem.A.block(row + 1, 0, 3, d) = Ei;
        out.problem.b.segment<3>(row + 1) = li;
        out.problem.cone_dims.push_back(4);
        out.tcoef.push_back(1.0);
        row += 4;
      }
    } else {
      const auto e = E.row(o);
      out.problem.A.row(row).head(d) = e;
      out.problem.A(row, d) = -1.0;
      out.problem.b[row] = l0[o] - fmin;
      out.problem.cone_dims.push_back(1);
      out.tcoef.push_back(1.0);
      ++row;
      if (p.limit) {
        out.problem.A(row, d) = -1.0;
        out.problem.b[row] = p.fmax[i] / F;
        out.problem.A.block(row + 1, 0, 1, d) = e;
        out.problem.b[row + 1] = l0[o];
        out.problem.cone_dims.push_back(2);
        out.tcoef.push_back(1.0);
        row += 2;
      }
    }
  }
  if (ball) {
    out.problem.b[row] = ball_radius;
    out.problem.A.block(row + 1, 0, d, d).setIdentity();
    out.problem.cone_dims.push_back(1 + d);
    row += 1 + d;
  }
  return out;
}

// A certified upper bound on t̃ over the feasible x of `problem` with ‖ỹ‖ ≤ R, from a certificate ζ
// with every block in its (self-dual) cone: ζᵀ(A x + b) ≥ 0 gives t̃ = cᵀx ≤ ζᵀb + rᵀx with
// r = c + Aᵀζ, hence t̃ (1 − r_t) ≤ ζᵀb + ‖r_ỹ‖ R. +inf when R is not finite or 1 − r_t ≤ 1/2.
double CertifiedBound(const SocpProblem& problem, const Eigen::VectorXd& zeta, double R) {
  const int d = static_cast<int>(problem.c.size()) - 1;
  const Eigen::VectorXd res = problem.c + problem.A.transpose() * zeta;
  const double one_minus_rt = 1.0 - res[d];
  if (!std::isfinite(R) || !(one_minus_rt > 0.5) || !res.allFinite()) return kInf;
  return (zeta.dot(problem.b) + res.head(d).norm() * R) / one_minus_rt;
}

// Per margin cone k (u_k = a_kᵀỹ + β_k − c_k t̃, v_k = B_k ỹ + γ_k, c_k = tcoef): the margin is
// d_k(ỹ) = (a_kᵀỹ + β_k − ‖B_k ỹ + γ_k‖)/c_k. Returns max_k (‖a_k‖ + ‖B_k‖_F)/c_k, a bound on |d_k| of
// the homogeneous margins (β = γ = 0) on the unit ball, and in *offset max_k (β_k + ‖γ_k‖)/c_k, so that
// d_k(ỹ) ≤ d_k^hom(ỹ) + offset for every ỹ (triangle inequality).
double MarginRates(const MarginSocp& m, int d, double* offset) {
  double rate = 0.0;
  *offset = -kInf;
  int row = 0;
  for (std::size_t k = 0; k < m.tcoef.size(); ++k) {
    const int dim = m.problem.cone_dims[k];
    const double ak = m.problem.A.row(row).head(d).norm();
    const double Bk = dim > 1 ? m.problem.A.block(row + 1, 0, dim - 1, d).norm() : 0.0;
    const double gk = dim > 1 ? m.problem.b.segment(row + 1, dim - 1).norm() : 0.0;
    rate = std::max(rate, (ak + Bk) / m.tcoef[k]);
    *offset = std::max(*offset, (m.problem.b[row] + gk) / m.tcoef[k]);
    row += dim;
  }
  return rate;
}

// min_k of the homogeneous margins (no f₀, no f_min) at the world-independent reduced force λ.
double HomogeneousMinMargin(const Prepared& p, const Structure& s, const Eigen::VectorXd& lambda) {
  double t = kInf;
  for (const Margin& m : EvaluateMargins(p, s, lambda)) {
    t = std::min(t, m.kind == MarginKind::kNormalForce ? m.value + p.fmin : m.value);
  }
  return t;
}

// Boundedness certificate of the recession solve (docs/robustness.md "Status"): from its dual ζ (every
// block in its cone), a rate κ > 0 with min_k d_k^hom(δ) ≤ −κ ‖δ‖ for every δ, or 0 when ζ proves
// nothing. With x = (δ, m), m = min_k d_k^hom(δ), ‖δ‖ = 1, the margin cones hold z_k = A_k x, and
// ζ_kᵀz_k ≥ ε_k z_k,0 ≥ ε_k ‖z_k‖/√2 (ε_k = ζ_k,0 − ‖ζ_k,v‖); summing, with Σ_k ζ_kᵀA_k = r − c − (ball
// part) and Σ_k c_k ζ_k,0 = 1 − r_t, gives S/√2 ≤ ‖r'_ỹ‖ + |m| (1 − r_t)(1 + 1/√2) for m < 0 and
// S/√2 ≤ ‖r'_ỹ‖ for m ≥ 0, S = σ_min of the stacked ε_k A_k,ỹ.
double RecessionRate(const MarginSocp& hom, const Eigen::VectorXd& zeta, int d) {
  const SocpProblem& prob = hom.problem;
  const Eigen::VectorXd res = prob.c + prob.A.transpose() * zeta;
  const double one_minus_rt = 1.0 - res[d];
  if (!res.allFinite() || !(one_minus_rt > 0.5)) return 0.0;
  int margin_rows = 0;
  for (std::size_t k = 0; k < hom.tcoef.size(); ++k) margin_rows += prob.cone_dims[k];
  // The ball cone (last) contributes (ζ_ball,v, 0) to Aᵀζ: move it out of the margins' residual.
  const Eigen::VectorXd ry = res.head(d) - zeta.segment(margin_rows + 1, d);
  Eigen::MatrixXd stacked(margin_rows, d);
  int row = 0;
  for (std::size_t k = 0; k < hom.tcoef.size(); ++k) {
    const int dim = prob.cone_dims[k];
    const double eps = dim > 1 ? zeta[row] - zeta.segment(row + 1, dim - 1).norm() : zeta[row];
    stacked.middleRows(row, dim) = std::max(0.0, eps) * prob.A.block(row, 0, dim, d);
    row += dim;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(stacked);
  const double S = svd.singularValues().size() == d ? svd.singularValues()[d - 1] : 0.0;
  const double num = S / std::sqrt(2.0) - ry.norm();
  if (!(num > 0.0)) return 0.0;
  return num / (one_minus_rt * (1.0 + 1.0 / std::sqrt(2.0)));
}

// Outcome of the recession test (without d_max only).
enum class Recession { kBounded, kUndecided, kFailed };

}  // namespace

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
    r.dual_bound = r.min_margin;  // no freedom: the margins at λ₀ are the optimum
    r.gap = 0.0;
    MarkActive(F, &r);
    for (Margin& m : r.margins) m.weight = 0.0;
  } else {
    const Eigen::VectorXd l0 = s.lambda0 / F;
    const double fmin = p.fmin / F;
    // Start: warm force projected on E (or y = 0), t below every margin.
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(d + 1);
    if (warm_world.size() == 3 * p.nc) {
      const Eigen::VectorXd lw = s.M.transpose() * warm_world / F;
      x0.head(d) = E.transpose() * (lw - l0);
    }
    // Without d_max the feasible set is unbounded: the recession test decides between unbounded, a
    // ball that provably holds every optimum, and an undecided case (docs/robustness.md "Status").
    double ball_radius = 0.0;  // in ỹ (scaled) units; 0 = no ball
    Recession recession = Recession::kBounded;
    if (!p.limit) {
      const MarginSocp hom = BuildMarginSocp(p, s, Eigen::VectorXd::Zero(l0.size()), 0.0, F, 1.0);
      Eigen::VectorXd xh = Eigen::VectorXd::Zero(d + 1);
      xh[d] = -1.0;
      const SocpResult hr = SolveSocp(hom.problem, xh, opt.socp);
      r.newton_steps += hr.newton_steps;
      double offset = 0.0;
      const double threshold = opt.recession_tolerance * MarginRates(hom, d, &offset);
      const Eigen::VectorXd direction = hr.x.head(d);
      // Margins recomputed along the direction (not the solver's t): h_low > 0 proves unboundedness,
      // since the homogeneous margins are concave and positively homogeneous (superadditive).
      const double h_low = HomogeneousMinMargin(p, s, E * direction);
      if (h_low > threshold) {
        r.status = PcrStatus::kUnbounded;
        r.value = kInf;
        r.min_margin = kInf;
        r.dual_bound = kInf;
        r.gap = 0.0;
        r.solver_status = hr.status;
        FillForces(p, s, F * direction, &r);
        return r;
      }
      const double kappa = RecessionRate(hom, hr.dual, d);
      if (kappa > threshold) {
        // min_k d_k(ỹ) ≤ −κ ‖ỹ‖ + offset, so every ỹ at least as good as the start has
        // ‖ỹ‖ ≤ (offset − t₀)/κ: the ball of twice that radius holds every optimum.
        const MarginSocp unballed = BuildMarginSocp(p, s, l0, fmin, F, 0.0);
        MarginRates(unballed, d, &offset);
        const double t0 = MinMargin(EvaluateMargins(p, s, F * (l0 + E * x0.head(d)))) / F;
        const double R = std::max(0.0, offset - t0) / kappa;
        ball_radius = 2.0 * R + 1.0;
      } else {
        recession = hr.status == SocpStatus::kOptimal ? Recession::kUndecided : Recession::kFailed;
        ball_radius = opt.capped_radius;
        if (x0.head(d).norm() > 0.5 * ball_radius) x0.head(d).setZero();
      }
      if (!std::isfinite(ball_radius)) {
        recession = Recession::kFailed;
        ball_radius = opt.capped_radius;
        x0.head(d).setZero();
      }
    }
    const MarginSocp socp = BuildMarginSocp(p, s, l0, fmin, F, ball_radius);
    const SocpProblem& prob = socp.problem;
    {
      const std::vector<Margin> m0 = EvaluateMargins(p, s, F * (l0 + E * x0.head(d)));
      x0[d] = MinMargin(m0) / F - 1.0;
    }
    const SocpResult sr = SolveSocp(prob, x0, opt.socp);
    r.newton_steps += sr.newton_steps;
    r.solver_status = sr.status;
    const Eigen::VectorXd y = F * sr.x.head(d);
    FillForces(p, s, y, &r);
    r.min_margin = MinMargin(r.margins);
    // Dual weights: cone order equals margin order (d_c, d_f, d_max per contact; ball last).
    int cone = 0, off = 0;
    for (std::size_t k = 0; k < r.margins.size(); ++k) {
      r.margins[k].weight = sr.dual[off] * socp.tcoef[k];
      off += prob.cone_dims[cone++];
    }
    MarkActive(F, &r);
    // The certificate: a bound R on ‖ỹ‖ over every point at least as good as ours. With d_max each
    // active contact has ‖λ̃_i‖ ≤ f_max,i/F − t̃ there, and ‖ỹ‖ = ‖E ỹ‖ ≤ ‖λ̃‖ + ‖λ̃₀‖ (E orthonormal).
    const double t_hat = r.min_margin / F;
    double R = ball_radius;
    if (p.limit) {
      double sum = 0.0;
      for (int i : s.active) sum += std::pow(std::max(0.0, p.fmax[i] / F - t_hat), 2);
      R = (1.0 + 1e-9) * (l0.norm() + std::sqrt(sum));
    }
    r.dual_bound = recession == Recession::kBounded ? F * CertifiedBound(prob, sr.dual, R) : kInf;
    r.gap = r.dual_bound - r.min_margin;
    r.primal_residual = F * std::max(0.0, -SocpMinSlack(prob, sr.x));
    r.dual_residual = sr.dual_residual;
    if (recession != Recession::kBounded) {
      r.status = recession == Recession::kUndecided ? PcrStatus::kCapped : PcrStatus::kSolverFailure;
      r.value = std::max(0.0, r.min_margin) / s.sigma_max;
      return r;
    }
    const double tol = opt.optimality_tolerance;
    const bool certified = r.gap <= tol * F && r.primal_residual <= tol * F && r.dual_residual <= tol;
    if (!certified) {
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
