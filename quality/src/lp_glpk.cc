#include <glpk.h>

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/LU>

#include "graspq/common/error.h"
#include "lp.h"

namespace graspq::quality::internal {

struct LpSolver::Impl {
  glp_prob* prob = nullptr;
  int rows = 0;
  int cols = 0;
  glp_smcp parm{};
  LpConstraints k;  // the unscaled data, for polishing
};

namespace {

// Recomputes the vertex and multipliers of GLPK's final basis in double from the unscaled data.
// Variables are the structural x_j (bounds [0, ∞)) and the auxiliary r_i = A_i x (bounds
// [lo_i, hi_i]); the equations are A x − r = 0. A nonbasic variable sits at the bound GLPK reports
// (NL lower, NU upper, NS fixed, NF free at 0); the rows basic variables solve B z_B = −N z_N, and
// the multipliers solve Bᵀπ = c_B (cost 0 on the auxiliaries), so that d = c − Aᵀπ is 0 on basic
// columns and π_i = 0 on basic rows (GLPK's sign convention for row duals). Returns false if the
// basis is not square or its matrix is singular.
bool PolishBasis(glp_prob* p, const LpConstraints& k, const Eigen::VectorXd& c, LpSolution* out) {
  const auto rows = static_cast<Eigen::Index>(k.A.rows());
  const auto cols = static_cast<Eigen::Index>(k.A.cols());
  std::vector<Eigen::Index> basic;  // variable indices: j < cols structural, cols + i auxiliary
  Eigen::VectorXd z = Eigen::VectorXd::Zero(cols + rows);
  for (Eigen::Index j = 0; j < cols; ++j) {
    const int stat = glp_get_col_stat(p, static_cast<int>(j) + 1);
    if (stat == GLP_BS) basic.push_back(j);
    else if (stat == GLP_NU) return false;  // x has no upper bound
  }
  for (Eigen::Index i = 0; i < rows; ++i) {
    const int stat = glp_get_row_stat(p, static_cast<int>(i) + 1);
    if (stat == GLP_BS) basic.push_back(cols + i);
    else if (stat == GLP_NL || stat == GLP_NS) z[cols + i] = k.lo[i];
    else if (stat == GLP_NU) z[cols + i] = k.hi[i];
    if (!std::isfinite(z[cols + i])) return false;
  }
  if (static_cast<Eigen::Index>(basic.size()) != rows) return false;
  if (rows == 0) {
    out->polished_x = Eigen::VectorXd::Zero(cols);
    out->polished_row_dual = Eigen::VectorXd::Zero(0);
    return true;
  }
  auto column = [&](Eigen::Index v) -> Eigen::VectorXd {  // column of [A, −I]
    if (v < cols) return k.A.col(v);
    return -Eigen::VectorXd::Unit(rows, v - cols);
  };
  Eigen::MatrixXd B(rows, rows);
  Eigen::VectorXd cb(rows);
  for (Eigen::Index b = 0; b < rows; ++b) {
    B.col(b) = column(basic[static_cast<std::size_t>(b)]);
    cb[b] = basic[static_cast<std::size_t>(b)] < cols ? c[basic[static_cast<std::size_t>(b)]] : 0.0;
  }
  // rhs = −N z_N: only nonbasic auxiliaries are non-zero (nonbasic structurals sit at 0).
  Eigen::VectorXd rhs = z.tail(rows);
  for (Eigen::Index b = 0; b < rows; ++b) {
    const Eigen::Index v = basic[static_cast<std::size_t>(b)];
    if (v >= cols) rhs[v - cols] = 0.0;
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(B);
  const double rcond = lu.rcond();
  if (!(rcond > 1e3 * std::numeric_limits<double>::epsilon())) return false;
  Eigen::VectorXd zb = lu.solve(rhs);
  zb += lu.solve(rhs - B * zb);  // one step of iterative refinement
  const Eigen::MatrixXd Bt = B.transpose();
  const Eigen::PartialPivLU<Eigen::MatrixXd> lut(Bt);
  Eigen::VectorXd pi = lut.solve(cb);
  pi += lut.solve(cb - Bt * pi);
  if (!zb.allFinite() || !pi.allFinite()) return false;
  out->polished_x = Eigen::VectorXd::Zero(cols);
  for (Eigen::Index b = 0; b < rows; ++b) {
    const Eigen::Index v = basic[static_cast<std::size_t>(b)];
    if (v < cols) out->polished_x[v] = zb[b];
  }
  out->polished_row_dual = pi;
  return true;
}

/// GLPK keeps one environment per thread (allocated on first use, glp_init_env) that it frees only when
/// the thread calls glp_free_env. Every thread that creates a GLPK problem registers this thread-local
/// guard, so a planner worker thread does not leak its environment when it ends. Problems never outlive
/// the thread that created them (each LP is built and solved inside one worker's evaluation).
void ReleaseGlpkEnvironmentAtThreadExit() {
  thread_local struct Guard {
    ~Guard() { glp_free_env(); }
  } guard;
  (void)guard;
}

}  // namespace

LpSolver::LpSolver(const LpConstraints& k) : impl_(std::make_unique<Impl>()) {
  const auto rows = static_cast<int>(k.A.rows());
  const auto cols = static_cast<int>(k.A.cols());
  GRASPQ_DEMAND(k.lo.size() == rows && k.hi.size() == rows && cols >= 1, "LP: inconsistent sizes");
  ReleaseGlpkEnvironmentAtThreadExit();
  glp_term_out(GLP_OFF);  // the library never prints (GLPK's terminal output is per thread)
  impl_->rows = rows;
  impl_->cols = cols;
  impl_->k = k;
  glp_prob* p = glp_create_prob();
  impl_->prob = p;
  glp_set_obj_dir(p, GLP_MAX);
  if (rows > 0) glp_add_rows(p, rows);
  glp_add_cols(p, cols);
  for (int r = 0; r < rows; ++r) {
    const double lo = k.lo[r];
    const double hi = k.hi[r];
    const bool has_lo = std::isfinite(lo);
    const bool has_hi = std::isfinite(hi);
    int type = GLP_FR;
    if (has_lo && has_hi) type = lo == hi ? GLP_FX : GLP_DB;
    else if (has_lo) type = GLP_LO;
    else if (has_hi) type = GLP_UP;
    glp_set_row_bnds(p, r + 1, type, has_lo ? lo : 0.0, has_hi ? hi : 0.0);
  }
  for (int c = 0; c < cols; ++c) glp_set_col_bnds(p, c + 1, GLP_LO, 0.0, 0.0);
  std::vector<int> ia{0};
  std::vector<int> ja{0};
  std::vector<double> ar{0.0};
  // Entries below kDropRelative of their row's largest are rounding residues (cos(π/2)·μ = 3e-18
  // in a cone edge) and are not given to GLPK: they made its scaling ratio 1e17 and its primal
  // simplex loop on "numerical instability" without end (issue 22's hang). Only the solver's copy
  // loses them; the polished point and every bound use the exact data.
  constexpr double kDropRelative = 1e-12;
  for (int r = 0; r < rows; ++r) {
    const double row_max = k.A.row(r).cwiseAbs().maxCoeff();
    for (int c = 0; c < cols; ++c) {
      if (std::abs(k.A(r, c)) > kDropRelative * row_max) {
        ia.push_back(r + 1);
        ja.push_back(c + 1);
        ar.push_back(k.A(r, c));
      }
    }
  }
  glp_load_matrix(p, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_scale_prob(p, GLP_SF_AUTO);
  glp_adv_basis(p, 0);
  glp_init_smcp(&impl_->parm);
  impl_->parm.msg_lev = GLP_MSG_OFF;
  impl_->parm.presolve = GLP_OFF;  // keeps the basis between solves (warm start)
  // GLPK's default feasibility tolerances (1e-7): its values are polished from the final basis
  // afterwards (PolishBasis), which is what makes the support points tight. The iteration limit
  // makes any stall of the simplex a failed solve (LpStatus::kFailed), which callers bound without
  // the LP, instead of a hang.
  impl_->parm.it_lim = 50 * (rows + cols) + 1000;
}

LpSolver::~LpSolver() {
  if (impl_ && impl_->prob) glp_delete_prob(impl_->prob);
}

LpSolution LpSolver::Solve(const Eigen::VectorXd& c) {
  glp_term_out(GLP_OFF);
  glp_prob* p = impl_->prob;
  GRASPQ_DEMAND(c.size() == impl_->cols, "LP: objective has the wrong size");
  for (int j = 0; j < impl_->cols; ++j) glp_set_obj_coef(p, j + 1, c[j]);
  LpSolution out;
  int rc = glp_simplex(p, &impl_->parm);
  if (rc != 0) {  // a singular warm basis: restart from an advanced basis once
    glp_adv_basis(p, 0);
    rc = glp_simplex(p, &impl_->parm);
  }
  if (rc != 0) return out;
  switch (glp_get_status(p)) {
    case GLP_OPT:
      out.status = LpStatus::kOptimal;
      break;
    case GLP_UNBND:
      out.status = LpStatus::kUnbounded;
      return out;
    case GLP_NOFEAS:
      out.status = LpStatus::kInfeasible;
      return out;
    default:
      return out;
  }
  out.x.resize(impl_->cols);
  for (int j = 0; j < impl_->cols; ++j) out.x[j] = glp_get_col_prim(p, j + 1);
  out.row_dual.resize(impl_->rows);
  for (int r = 0; r < impl_->rows; ++r) out.row_dual[r] = glp_get_row_dual(p, r + 1);
  out.objective = glp_get_obj_val(p);
  if (!PolishBasis(p, impl_->k, c, &out)) {
    out.polished_x.resize(0);
    out.polished_row_dual.resize(0);
  }
  return out;
}

}  // namespace graspq::quality::internal
