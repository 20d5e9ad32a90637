#include "graspq/quality/robustness.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "graspq/common/error.h"
#include "graspq/common/parallel.h"
#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/pgr_syngrasp.h"

namespace graspq::quality {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ------------------------------------------------------------------------------------------------
// Model preparation: everything that does not depend on the contact-state combination.
struct Prepared {
  int nc = 0;
  std::vector<Eigen::Matrix3d> frame;  // [t1 t2 n] per contact (world)
  std::vector<double> mu, fmax;
  double fmin = 0.0;
  bool limit = true;
  Eigen::MatrixXd G;   // 6 × 3nc (moment rows / ρ)
  Eigen::MatrixXd C;   // contact compliance Ks⁻¹ + J Kq⁻¹ Jᵀ, 3nc × 3nc
  Eigen::MatrixXd JS;  // 3nc × nz
  Vector6d w = Vector6d::Zero();  // external wrench in G's units
  double gram_threshold = 0.0;    // λ_min(G_c G_cᵀ) must exceed this for rank 6
  std::vector<Matrix6d> gram_stick, gram_slide;  // per-contact contributions to G_c G_cᵀ
};

Prepared Prepare(const RobustnessModel& model, double rank_tolerance) {
  model.Validate();
  Prepared p;
  p.nc = static_cast<int>(model.contacts.size());
  const int nq = static_cast<int>(model.hand_jacobian.cols());
  for (const Contact& c : model.contacts) {
    p.frame.push_back(ContactFrame(c));
    p.mu.push_back(c.friction);
    p.fmax.push_back(c.max_force);
  }
  p.fmin = model.min_force;
  p.limit = model.limit_force_magnitude;
  p.G = ComputeGraspMatrix(model.contacts, model.reference_point, model.torque_scale);
  const Eigen::MatrixXd Ks = ContactStiffnessMatrix(model.contacts, model.contact_stiffness);
  const Eigen::MatrixXd Kq = model.joint_stiffness.size() == 0
                                 ? Eigen::MatrixXd::Identity(nq, nq)
                                 : model.joint_stiffness;
  p.C = ComputeContactCompliance(Ks, model.hand_jacobian, Kq);
  const int nz = model.ActiveSynergyCount();
  p.JS = model.synergies.size() == 0 ? model.hand_jacobian
                                     : Eigen::MatrixXd(model.hand_jacobian *
                                                       model.synergies.leftCols(nz));
  p.w.head<3>() = model.external_wrench.head<3>();
  p.w.tail<3>() = model.external_wrench.tail<3>() / model.torque_scale;
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(p.G * p.G.transpose(), Eigen::EigenvaluesOnly);
  const double smax2 = std::max(0.0, eig.eigenvalues().maxCoeff());
  // λ_min(G_c G_cᵀ) is accurate to ~ε λ_max: keep rank_tolerance ≥ 1e-7 (σ ratio).
  p.gram_threshold = rank_tolerance * rank_tolerance * smax2;
  for (int i = 0; i < p.nc; ++i) {
    const Eigen::Matrix<double, 6, 3> Gi = p.G.middleCols<3>(3 * i);
    p.gram_stick.push_back(Gi * Gi.transpose());
    const Vector6d gn = Gi * p.frame[i].col(2);
    p.gram_slide.push_back(gn * gn.transpose());
  }
  return p;
}

// λ_min of a 6 × 6 Gram matrix, and whether it is rank 6 under the prepared threshold.
double GramMinEigenvalue(const Matrix6d& gram) {
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(gram, Eigen::EigenvaluesOnly);
  return eig.eigenvalues()[0];
}

// ------------------------------------------------------------------------------------------------
// One combination: reduced coordinates λ (sticking: 3 world components, sliding: the normal force).
struct Structure {
  std::vector<ContactState> states;
  std::vector<int> active;  // contact indices
  std::vector<int> offset;  // reduced offset of each active contact
  int m = 0;
  bool full_rank = false;
  int rank = 0;
  Eigen::MatrixXd M;    // 3nc × m, orthonormal columns: f_world = M λ
  Eigen::MatrixXd Gc;   // 6 × m
  Eigen::MatrixXd Kc;   // m × m
  Eigen::MatrixXd GKR;  // m × 6
  double sigma_max = 0.0;
  Eigen::VectorXd lambda0;  // −G_K^R w
  InternalForceBasis E;
};

// The controllable internal-force basis E of a full-rank structure (the expensive part).
void AddInternalForceBasis(const Prepared& p, const InternalForceOptions& ifo, Structure* s) {
  const Eigen::MatrixXd JSc = s->M.transpose() * p.JS;
  s->E = ComputeControllableInternalForces(s->Gc, s->Kc, JSc, ifo);
}

Structure BuildStructure(const Prepared& p, const std::vector<ContactState>& states,
                         const InternalForceOptions& ifo, bool need_basis = true) {
  Structure s;
  s.states = states;
  for (int i = 0; i < p.nc; ++i) {
    if (states[i] == ContactState::kDetached) continue;
    s.active.push_back(i);
    s.offset.push_back(s.m);
    s.m += states[i] == ContactState::kSticking ? 3 : 1;
  }
  s.M = Eigen::MatrixXd::Zero(3 * p.nc, s.m);
  for (std::size_t a = 0; a < s.active.size(); ++a) {
    const int i = s.active[a];
    if (states[i] == ContactState::kSticking) {
      s.M.block<3, 3>(3 * i, s.offset[a]).setIdentity();
    } else {
      s.M.block<3, 1>(3 * i, s.offset[a]) = p.frame[i].col(2);
    }
  }
  s.Gc = p.G * s.M;
  Matrix6d gram = Matrix6d::Zero();
  for (int i = 0; i < p.nc; ++i) {
    if (states[i] == ContactState::kSticking) gram += p.gram_stick[i];
    if (states[i] == ContactState::kSliding) gram += p.gram_slide[i];
  }
  Eigen::SelfAdjointEigenSolver<Matrix6d> geig(gram, Eigen::EigenvaluesOnly);
  s.rank = 0;
  for (int k = 0; k < 6; ++k) s.rank += geig.eigenvalues()[k] > p.gram_threshold ? 1 : 0;
  s.full_rank = s.rank == 6 && s.m >= 6;
  if (!s.full_rank) return s;
  const Eigen::MatrixXd Cc = s.M.transpose() * p.C * s.M;
  const Eigen::LLT<Eigen::MatrixXd> llt(Cc);
  s.Kc = llt.solve(Eigen::MatrixXd::Identity(s.m, s.m));
  s.Kc = (0.5 * (s.Kc + s.Kc.transpose())).eval();
  const Eigen::MatrixXd KGt = s.Kc * s.Gc.transpose();
  const Matrix6d GKGt = s.Gc * KGt;
  const Eigen::LLT<Matrix6d> gl(GKGt);
  s.GKR = gl.solve(KGt.transpose()).transpose();
  // σ_max(G_K^R)² = λ_max(G_K^Rᵀ G_K^R), a 6 × 6 problem.
  Eigen::SelfAdjointEigenSolver<Matrix6d> seig(s.GKR.transpose() * s.GKR, Eigen::EigenvaluesOnly);
  s.sigma_max = std::sqrt(std::max(0.0, seig.eigenvalues()[5]));
  s.lambda0 = -s.GKR * p.w;
  if (need_basis) AddInternalForceBasis(p, ifo, &s);
  return s;
}

// Per-contact upper bounds on the min margin t (valid for any force; docs/robustness.md "Bounds").
double MarginBound(const Prepared& p, int i, ContactState state) {
  if (!p.limit || state == ContactState::kDetached) return kInf;
  const double half = 0.5 * (p.fmax[i] - p.fmin);
  if (state == ContactState::kSliding) return half;
  const double mu = p.mu[i];
  return std::min(half, mu * p.fmax[i] / (mu + std::sqrt(1.0 + mu * mu)));
}

// Bicchi's v(σ) and its derivatives.
struct BicchiV {
  double k, a, b, c;
  explicit BicchiV(double kk) : k(kk), a(1.5 / std::pow(kk, 4)), b(4.0 / std::pow(kk, 3)),
                                c(3.0 / (kk * kk)) {}
  double operator()(double s, double* d1 = nullptr, double* d2 = nullptr) const {
    if (s < -k) {
      const double s2 = s * s;
      if (d1) *d1 = -1.0 / (s2 * s);
      if (d2) *d2 = 3.0 / (s2 * s2);
      return 0.5 / s2;
    }
    if (d1) *d1 = 2.0 * a * s + b;
    if (d2) *d2 = 2.0 * a;
    return (a * s + b) * s + c;
  }
};

// All margins of eq. (15) at reduced force λ.
std::vector<Margin> EvaluateMargins(const Prepared& p, const Structure& s,
                                    const Eigen::VectorXd& lambda) {
  std::vector<Margin> out;
  for (std::size_t a = 0; a < s.active.size(); ++a) {
    const int i = s.active[a];
    const int o = s.offset[a];
    if (s.states[i] == ContactState::kSticking) {
      const Eigen::Vector3d f = lambda.segment<3>(o);
      const Eigen::Vector3d n = p.frame[i].col(2);
      const double fn = n.dot(f);
      const double ft = (p.frame[i].leftCols<2>().transpose() * f).norm();
      out.push_back({i, MarginKind::kNormalForce, fn - p.fmin, 0.0});
      out.push_back({i, MarginKind::kFriction,
                     (p.mu[i] * fn - ft) / std::sqrt(1.0 + p.mu[i] * p.mu[i]), 0.0});
      if (p.limit) out.push_back({i, MarginKind::kMaxForce, p.fmax[i] - f.norm(), 0.0});
    } else {
      const double fn = lambda[o];
      out.push_back({i, MarginKind::kNormalForce, fn - p.fmin, 0.0});
      if (p.limit) out.push_back({i, MarginKind::kMaxForce, p.fmax[i] - std::abs(fn), 0.0});
    }
  }
  return out;
}

double MinMargin(const std::vector<Margin>& margins) {
  double t = kInf;
  for (const Margin& m : margins) t = std::min(t, m.value);
  return t;
}

double ForceScale(const Prepared& p, const Structure& s) {
  double F = std::max(p.fmin, s.lambda0.size() ? s.lambda0.cwiseAbs().maxCoeff() : 0.0);
  if (p.limit) {
    for (int i : s.active) F = std::max(F, p.fmax[i]);
  }
  return F > 0.0 ? F : 1.0;
}

// Fills the result fields that describe the force at λ = λ0 + E y.
void FillForces(const Prepared& p, const Structure& s, const Eigen::VectorXd& y, PcrResult* r) {
  const Eigen::MatrixXd& E = s.E.basis;
  const Eigen::VectorXd internal = E * y;
  r->y = y;
  r->force_world = s.M * (s.lambda0 + internal);
  r->internal_force_world = s.M * internal;
  r->margins = EvaluateMargins(p, s, s.lambda0 + internal);
}

void MarkActive(double scale, PcrResult* r) {
  r->active.clear();
  const double t = MinMargin(r->margins);
  for (const Margin& m : r->margins) {
    if (m.value - t <= 1e-6 * scale) r->active.push_back(m);
  }
  std::stable_sort(r->active.begin(), r->active.end(),
                   [](const Margin& a, const Margin& b) { return a.value < b.value; });
}

// The exact PCR of a prepared structure (full rank). `warm_world` (3nc, may be empty) seeds y.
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

// Bicchi-cost PCR: minimise V from the exact optimum (strictly feasible), Newton with Armijo steps.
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

PcrResult EvaluateStructure(const Prepared& p, const Structure& s, const PcrOptions& opt,
                            const Eigen::VectorXd& warm_world) {
  if (!s.full_rank) {
    PcrResult r;
    r.method = opt.method;
    r.status = PcrStatus::kRankDeficient;
    r.states = s.states;
    r.rank_grasp_matrix = s.rank;
    r.force_world = Eigen::VectorXd::Zero(3 * p.nc);
    r.internal_force_world = Eigen::VectorXd::Zero(3 * p.nc);
    return r;
  }
  return opt.method == PcrMethod::kExact ? SolveExact(p, s, opt, warm_world)
                                         : SolveBicchi(p, s, opt, warm_world);
}

}  // namespace

// ------------------------------------------------------------------------------------------------
const char* ContactStateName(ContactState state) {
  switch (state) {
    case ContactState::kSticking: return "sticking";
    case ContactState::kSliding: return "sliding";
    case ContactState::kDetached: return "detached";
  }
  return "?";
}

const char* PcrMethodName(PcrMethod method) {
  return method == PcrMethod::kExact ? "exact" : "bicchi_cost";
}

PcrMethod ParsePcrMethod(const std::string& text, const std::string& field) {
  if (text == "exact") return PcrMethod::kExact;
  if (text == "bicchi_cost") return PcrMethod::kBicchiCost;
  throw InputError(field + ": unknown PCR method '" + text + "' (expected exact or bicchi_cost)");
}

const char* PcrStatusName(PcrStatus status) {
  switch (status) {
    case PcrStatus::kOptimal: return "optimal";
    case PcrStatus::kNoFeasibleForce: return "no_feasible_force";
    case PcrStatus::kRankDeficient: return "rank_deficient";
    case PcrStatus::kUnbounded: return "unbounded";
    case PcrStatus::kSolverFailure: return "solver_failure";
  }
  return "?";
}

const char* MarginKindName(MarginKind kind) {
  switch (kind) {
    case MarginKind::kNormalForce: return "normal_force";
    case MarginKind::kFriction: return "friction";
    case MarginKind::kMaxForce: return "max_force";
  }
  return "?";
}

const char* PgrStatusName(PgrStatus status) {
  switch (status) {
    case PgrStatus::kOptimal: return "optimal";
    case PgrStatus::kEvaluationBudget: return "evaluation_budget";
    case PgrStatus::kTimeLimit: return "time_limit";
  }
  return "?";
}

int RobustnessModel::ActiveSynergyCount() const {
  if (synergies.size() == 0) return static_cast<int>(hand_jacobian.cols());
  return activated_synergies < 0 ? static_cast<int>(synergies.cols()) : activated_synergies;
}

void RobustnessModel::Validate() const {
  ValidateContacts(contacts);
  const long nc = static_cast<long>(contacts.size());
  GRASPQ_THROW_UNLESS(reference_point.allFinite(), "reference_point: not finite");
  GRASPQ_THROW_UNLESS(std::isfinite(torque_scale) && torque_scale > 0.0,
                      "torque_scale: must be finite and > 0, got ", torque_scale);
  GRASPQ_THROW_UNLESS(hand_jacobian.rows() == 3 * nc, "hand_jacobian: expected 3·nc = ", 3 * nc,
                      " rows for ", nc, " contacts, got ", hand_jacobian.rows(), " x ",
                      hand_jacobian.cols());
  GRASPQ_THROW_UNLESS(hand_jacobian.cols() >= 1, "hand_jacobian: has no columns (nq = 0)");
  GRASPQ_THROW_UNLESS(hand_jacobian.allFinite(), "hand_jacobian: has non-finite entries");
  const long nq = hand_jacobian.cols();
  if (joint_stiffness.size() != 0) {
    GRASPQ_THROW_UNLESS(joint_stiffness.rows() == nq && joint_stiffness.cols() == nq,
                        "joint_stiffness: expected ", nq, " x ", nq, " (nq from hand_jacobian), got ",
                        joint_stiffness.rows(), " x ", joint_stiffness.cols());
    ValidateSpd(joint_stiffness, "joint_stiffness");
  }
  if (synergies.size() != 0) {
    GRASPQ_THROW_UNLESS(synergies.rows() == nq, "synergies: expected ", nq,
                        " rows (nq from hand_jacobian), got ", synergies.rows());
    GRASPQ_THROW_UNLESS(synergies.allFinite(), "synergies: has non-finite entries");
    GRASPQ_THROW_UNLESS(activated_synergies >= -1 && activated_synergies <= synergies.cols(),
                        "activated_synergies: ", activated_synergies, " is outside [0, ",
                        synergies.cols(), "] (columns of synergies)");
  } else {
    GRASPQ_THROW_UNLESS(activated_synergies == -1 || activated_synergies == nq,
                        "activated_synergies: ", activated_synergies,
                        " given without a synergy matrix (fully actuated: nz = nq = ", nq, ")");
  }
  GRASPQ_THROW_UNLESS(std::isfinite(min_force) && min_force >= 0.0,
                      "min_force: must be finite and >= 0, got ", min_force);
  GRASPQ_THROW_UNLESS(external_wrench.allFinite(), "external_wrench: not finite");
  GRASPQ_THROW_UNLESS(pgr_groups.empty() || static_cast<long>(pgr_groups.size()) == nc, "pgr_groups: expected ",
                      nc, " labels (one per contact) or none, got ", pgr_groups.size());
  ContactStiffnessMatrix(contacts, contact_stiffness);  // validates
}

void PcrOptions::Validate() const {
  GRASPQ_THROW_UNLESS(std::isfinite(bicchi_k) && bicchi_k > 0.0,
                      "PCR: bicchi_k must be finite and > 0, got ", bicchi_k);
  GRASPQ_THROW_UNLESS(grasp_rank_tolerance >= 1e-7 && grasp_rank_tolerance < 1.0,
                      "PCR: grasp_rank_tolerance must be in [1e-7, 1), got ", grasp_rank_tolerance);
  GRASPQ_THROW_UNLESS(feasibility_tolerance >= 0.0 && feasibility_tolerance < 1.0,
                      "PCR: feasibility_tolerance must be in [0, 1), got ", feasibility_tolerance);
  internal_forces.Validate();
  socp.Validate();
}

void PgrOptions::Validate() const {
  pcr.Validate();
  GRASPQ_THROW_UNLESS(max_evaluations >= 0, "PGR: max_evaluations must be >= 0, got ",
                      max_evaluations);
  GRASPQ_THROW_UNLESS(std::isfinite(time_limit_seconds) && time_limit_seconds >= 0.0,
                      "PGR: time_limit_seconds must be >= 0, got ", time_limit_seconds);
  GRASPQ_THROW_UNLESS(threads >= 1, "PGR: threads must be >= 1, got ", threads);
  GRASPQ_THROW_UNLESS(batch_size >= 1, "PGR: batch_size must be >= 1, got ", batch_size);
}

InternalForceBasis ComputeInternalForces(const RobustnessModel& model,
                                         const InternalForceOptions& options) {
  options.Validate();
  const Prepared p = Prepare(model, 1e-6);
  const Eigen::MatrixXd K = Eigen::LLT<Eigen::MatrixXd>(p.C).solve(
      Eigen::MatrixXd::Identity(p.C.rows(), p.C.cols()));
  return ComputeControllableInternalForces(p.G, 0.5 * (K + K.transpose()), p.JS, options);
}

PcrResult ComputePcr(const RobustnessModel& model, const PcrOptions& options) {
  return ComputeCombinationPcr(
      model, std::vector<ContactState>(model.contacts.size(), ContactState::kSticking), options);
}

PcrResult ComputeCombinationPcr(const RobustnessModel& model,
                                const std::vector<ContactState>& states,
                                const PcrOptions& options) {
  options.Validate();
  GRASPQ_THROW_UNLESS(states.size() == model.contacts.size(), "contact states: ", states.size(),
                      " states for ", model.contacts.size(), " contacts");
  const Prepared p = Prepare(model, options.grasp_rank_tolerance);
  const Structure s = BuildStructure(p, states, options.internal_forces);
  return EvaluateStructure(p, s, options, Eigen::VectorXd());
}

std::int64_t CombinationIndex(const std::vector<ContactState>& states) {
  std::int64_t idx = 0;
  for (ContactState s : states) idx = 3 * idx + static_cast<int>(s);
  return idx;
}

std::vector<ContactState> CombinationFromIndex(std::int64_t index, int nc) {
  std::vector<ContactState> out(nc);
  for (int i = nc - 1; i >= 0; --i) {
    out[i] = static_cast<ContactState>(index % 3);
    index /= 3;
  }
  return out;
}

// ------------------------------------------------------------------------------------------------
// PGR search.
namespace {

struct Leaf {
  std::int64_t index;
  double bound;  // valid upper bound on the leaf's PCR
};

class PgrSearch {
 public:
  PgrSearch(const RobustnessModel& model, const PgrOptions& opt)
      : opt_(opt), p_(Prepare(model, opt.pcr.grasp_rank_tolerance)), start_(Clock::now()) {
    nc_ = p_.nc;
    // State groups in order of first appearance (each contact its own group without labels).
    std::vector<int> labels;
    for (int i = 0; i < nc_; ++i) {
      const int label = model.pgr_groups.empty() ? i : model.pgr_groups[static_cast<std::size_t>(i)];
      const auto it = std::find(labels.begin(), labels.end(), label);
      if (it == labels.end()) {
        labels.push_back(label);
        groups_.emplace_back();
      }
      groups_[static_cast<std::size_t>(std::find(labels.begin(), labels.end(), label) - labels.begin())].push_back(i);
    }
    ng_ = static_cast<int>(groups_.size());
    GRASPQ_THROW_UNLESS(ng_ <= kMaxPgrGroups, "PGR: at most ", kMaxPgrGroups, " contact-state groups, got ", ng_,
                        " (", nc_, " contacts; give RobustnessModel::pgr_groups, e.g. one group per link)");
    total_ = 1;
    for (int g = 0; g < ng_; ++g) total_ *= 3;
    bicchi_ = opt.pcr.method == PcrMethod::kBicchiCost;
    // Per-group Gram contributions and their suffix sums (sticking).
    for (const auto& members : groups_) {
      Matrix6d stick = Matrix6d::Zero(), slide = Matrix6d::Zero();
      for (int i : members) {
        stick += p_.gram_stick[i];
        slide += p_.gram_slide[i];
      }
      group_stick_.push_back(stick);
      group_slide_.push_back(slide);
    }
    suffix_.assign(ng_ + 1, Matrix6d::Zero());
    for (int g = ng_ - 1; g >= 0; --g) suffix_[g] = suffix_[g + 1] + group_stick_[g];
    if (bicchi_ && p_.limit) {
      const BicchiV v(opt.pcr.bicchi_k);
      for (int i = 0; i < nc_; ++i) lb_v_.push_back(2.0 * v(-0.5 * (p_.fmax[i] - p_.fmin)));
    }
  }

  PgrResult Run() {
    PgrResult res;
    res.total = total_;
    // The all-sticking combination first: its optimum seeds the warm starts and the best value.
    const std::vector<ContactState> all(nc_, ContactState::kSticking);
    {
      const Structure s = BuildStructure(p_, all, opt_.pcr.internal_forces);
      best_ = EvaluateStructure(p_, s, opt_.pcr, Eigen::VectorXd());
      best_index_ = 0;
      best_value_ = std::max(0.0, best_.value);
      if (opt_.warm_start && best_.status == PcrStatus::kOptimal) warm_ = best_.force_world;
      ++evaluated_;
    }
    if (!s_full_rank(std::vector<ContactState>(ng_, ContactState::kSticking))) {
      // Every combination is a downgrade of the all-sticking one: all rank deficient.
      pruned_rank_ = total_ - 1;
      done_ = true;
    } else if (!opt_.prune) {
      Exhaustive();
    } else {
      std::vector<ContactState> st(ng_, ContactState::kSticking);
      Dfs(0, Matrix6d::Zero(), kInf, &st);
      collecting_done_ = true;
      if (!stopped_) Flush();
      if (!stopped_) done_ = true;
    }
    res.value = best_value_;
    res.best_index = best_index_;
    res.best_combination = ContactStates(best_index_);
    res.best = best_;
    res.evaluated = evaluated_;
    res.pruned_rank = pruned_rank_;
    res.pruned_bound = pruned_bound_;
    res.unexplored = total_ - evaluated_ - pruned_rank_ - pruned_bound_;
    res.status = stop_status_;
    if (res.unexplored == 0) res.status = PgrStatus::kOptimal;
    res.upper_bound = res.status == PgrStatus::kOptimal ? best_value_
                                                        : std::max(best_value_, remaining_bound_);
    res.seconds = Seconds();
    return res;
  }

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kChunk = 1 << 18;

  double Seconds() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

  // Per-contact states of the group combination `index`.
  std::vector<ContactState> ContactStates(std::int64_t index) const {
    const std::vector<ContactState> group_states = CombinationFromIndex(index, ng_);
    std::vector<ContactState> st(static_cast<std::size_t>(nc_));
    for (int g = 0; g < ng_; ++g) {
      for (int i : groups_[g]) st[static_cast<std::size_t>(i)] = group_states[static_cast<std::size_t>(g)];
    }
    return st;
  }

  // Min over a group's contacts of their margin bounds in `state`.
  double GroupMarginBound(int g, ContactState state) const {
    double b = kInf;
    for (int i : groups_[g]) b = std::min(b, MarginBound(p_, i, state));
    return b;
  }

  // Rank test of a group combination.
  bool s_full_rank(const std::vector<ContactState>& group_states) const {
    Matrix6d gram = Matrix6d::Zero();
    for (int g = 0; g < ng_; ++g) {
      if (group_states[g] == ContactState::kSticking) gram += group_stick_[g];
      if (group_states[g] == ContactState::kSliding) gram += group_slide_[g];
    }
    return GramMinEigenvalue(gram) > p_.gram_threshold;
  }

  // The time budget, checked every 256 calls (DFS nodes) and between batches.
  bool TimeUp() {
    if (opt_.time_limit_seconds <= 0.0) return false;
    if ((++clock_calls_ & 255u) != 0 && !time_up_) return time_up_;
    time_up_ = time_up_ || Seconds() > opt_.time_limit_seconds;
    return time_up_;
  }

  // Upper bound of a leaf's value from its group states and λ_min of its Gram matrix.
  double LeafBound(const std::vector<ContactState>& group_states, double lambda_min) const {
    if (bicchi_) {
      if (!p_.limit) return kInf;
      double sum = 0.0;
      int na = 0;
      for (int g = 0; g < ng_; ++g) {
        if (group_states[g] == ContactState::kDetached) continue;
        for (int i : groups_[g]) {
          sum += lb_v_[i];
          ++na;
        }
      }
      return sum > 0.0 ? na / sum : kInf;
    }
    double b = kInf;
    for (int g = 0; g < ng_; ++g) b = std::min(b, GroupMarginBound(g, group_states[g]));
    if (!std::isfinite(b)) return kInf;
    return b * std::sqrt(std::max(0.0, lambda_min));
  }

  void Exhaustive() {
    for (std::int64_t idx = 1; idx < total_; ++idx) {
      chunk_.push_back({idx, kInf});
      if (chunk_.size() >= kChunk) {
        Flush();
        if (stopped_) return;
      }
    }
    collecting_done_ = true;
    Flush();
    if (!stopped_) done_ = true;
  }

  // Node: groups < i assigned (st), groups ≥ i sticking. `prefix` = Gram of the assigned part;
  // `bmin` = min margin bound over assigned active contacts.
  void Dfs(int i, const Matrix6d& prefix, double bmin, std::vector<ContactState>* st) {
    if (stopped_) return;
    if (i == ng_) return;
    if (TimeUp()) {
      Stop(PgrStatus::kTimeLimit, {}, 0);
      return;
    }
    for (int code = 0; code < 3; ++code) {
      if (stopped_) return;
      const ContactState s = static_cast<ContactState>(code);
      (*st)[i] = s;
      Matrix6d pre = prefix;
      if (s == ContactState::kSticking) pre += group_stick_[i];
      if (s == ContactState::kSliding) pre += group_slide_[i];
      const double b = std::min(bmin, GroupMarginBound(i, s));
      std::int64_t subtree = 1;
      for (int k = i + 1; k < ng_; ++k) subtree *= 3;
      const bool is_all_stick_node = s == ContactState::kSticking;  // same node as the parent
      double lmin = 0.0;
      if (!is_all_stick_node || i == ng_ - 1) {
        lmin = GramMinEigenvalue(pre + suffix_[i + 1]);
        if (!(lmin > p_.gram_threshold)) {
          pruned_rank_ += subtree;  // rank deficiency is inherited by every downgrade
          continue;
        }
        if (!bicchi_ && !is_all_stick_node) {
          // Subtree bound: every completion c has σ_min(G_c) ≤ σ_min(node) and min margin ≤ b (if
          // some assigned contact is active) or ≤ the largest single-contact bound of the suffix.
          double bs = b;
          if (!std::isfinite(bs)) {
            bs = -kInf;
            for (int k = i + 1; k < ng_; ++k) {  // ≥ the min over an active group's contacts
              for (int c : groups_[k]) bs = std::max(bs, MarginBound(p_, c, ContactState::kSliding));
            }
            if (i + 1 == ng_) bs = -kInf;  // no active contact at all (rank check caught it)
            if (!p_.limit) bs = kInf;
          }
          const double ub = bs * std::sqrt(std::max(0.0, lmin));
          if (ub < best_value_) {
            pruned_bound_ += subtree;
            continue;
          }
        }
      }
      if (i == ng_ - 1) {
        const std::int64_t idx = CombinationIndex(*st);
        if (idx != 0) {
          chunk_.push_back({idx, LeafBound(*st, lmin)});
          if (chunk_.size() >= kChunk) Flush();
        }
      } else {
        Dfs(i + 1, pre, b, st);
      }
    }
    (*st)[i] = ContactState::kSticking;
  }

  // Processes the collected leaves best bound first, in fixed-size batches.
  void Flush() {
    std::vector<Leaf> leaves;
    leaves.swap(chunk_);
    std::stable_sort(leaves.begin(), leaves.end(), [](const Leaf& a, const Leaf& b) {
      if (a.bound != b.bound) return a.bound > b.bound;
      return a.index < b.index;
    });
    const int B = opt_.batch_size;
    std::size_t pos = 0;
    while (pos < leaves.size()) {
      if (leaves[pos].bound < best_value_) {
        pruned_bound_ += static_cast<std::int64_t>(leaves.size() - pos);
        return;
      }
      if (opt_.time_limit_seconds > 0.0 && Seconds() > opt_.time_limit_seconds) {
        time_up_ = true;
        Stop(PgrStatus::kTimeLimit, leaves, pos);
        return;
      }
      std::size_t n = std::min<std::size_t>(B, leaves.size() - pos);
      if (opt_.max_evaluations > 0) {
        const std::int64_t left = opt_.max_evaluations - evaluated_;
        if (left <= 0) {
          Stop(PgrStatus::kEvaluationBudget, leaves, pos);
          return;
        }
        n = std::min<std::size_t>(n, static_cast<std::size_t>(left));
      }
      // Leaves of this batch with a bound below the best at batch start are pruned, not solved.
      const double best_at_start = best_value_;
      std::vector<PcrResult> out(n);
      std::vector<char> solved(n, 0), pruned(n, 0);
      ParallelFor(n, opt_.threads, [&](std::size_t k, int) {
        const Leaf& leaf = leaves[pos + k];
        if (leaf.bound < best_at_start) {
          pruned[k] = 1;
          return;
        }
        const std::vector<ContactState> st = ContactStates(leaf.index);
        // The basis E only after the bound prune below (it is the expensive part of the structure).
        Structure s = BuildStructure(p_, st, opt_.pcr.internal_forces, /*need_basis=*/false);
        if (!s.full_rank) {
          out[k] = EvaluateStructure(p_, s, opt_.pcr, warm_);
          solved[k] = 2;  // rank deficient (exhaustive mode)
          return;
        }
        if (opt_.prune && !bicchi_) {
          double b = kInf;
          for (int i = 0; i < nc_; ++i) b = std::min(b, MarginBound(p_, i, st[i]));
          if (b / s.sigma_max < best_at_start) {
            pruned[k] = 1;
            return;
          }
        }
        AddInternalForceBasis(p_, opt_.pcr.internal_forces, &s);
        out[k] = EvaluateStructure(p_, s, opt_.pcr, warm_);
        solved[k] = 1;
      });
      for (std::size_t k = 0; k < n; ++k) {
        if (pruned[k]) {
          ++pruned_bound_;
          continue;
        }
        if (solved[k] == 2 && opt_.prune) {
          ++pruned_rank_;
          continue;
        }
        ++evaluated_;
        const double v = std::max(0.0, out[k].value);
        const std::int64_t idx = leaves[pos + k].index;
        if (v > best_value_ || (v == best_value_ && v > 0.0 && idx < best_index_)) {
          best_value_ = v;
          best_index_ = idx;
          best_ = std::move(out[k]);
        }
      }
      pos += n;
    }
  }

  void Stop(PgrStatus status, const std::vector<Leaf>& leaves, std::size_t pos) {
    stopped_ = true;
    stop_status_ = status;
    // The bound of what is left is known only when the DFS had finished collecting.
    remaining_bound_ = collecting_done_ && pos < leaves.size() ? leaves[pos].bound : kInf;
  }

  const PgrOptions& opt_;
  Prepared p_;
  Clock::time_point start_;
  int nc_ = 0;
  int ng_ = 0;                                  // state groups
  std::vector<std::vector<int>> groups_;        // contacts of each group, in contact order
  std::vector<Matrix6d> group_stick_, group_slide_;
  unsigned clock_calls_ = 0;
  bool time_up_ = false;
  std::int64_t total_ = 0;
  bool bicchi_ = false;
  std::vector<Matrix6d> suffix_;
  std::vector<double> lb_v_;
  std::vector<Leaf> chunk_;
  Eigen::VectorXd warm_;
  PcrResult best_;
  double best_value_ = 0.0;
  std::int64_t best_index_ = 0;
  std::int64_t evaluated_ = 0, pruned_rank_ = 0, pruned_bound_ = 0;
  bool stopped_ = false, done_ = false, collecting_done_ = false;
  PgrStatus stop_status_ = PgrStatus::kOptimal;
  double remaining_bound_ = kInf;
};

}  // namespace

PgrResult ComputePgr(const RobustnessModel& model, const PgrOptions& options) {
  options.Validate();
  if (options.method == PgrMethod::kSyngrasp) return ComputeSyngraspPgr(model, options);
  PgrSearch search(model, options);
  return search.Run();
}

}  // namespace graspq::quality
