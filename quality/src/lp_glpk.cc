#include <glpk.h>

#include <cmath>
#include <vector>

#include "graspq/common/error.h"
#include "lp.h"

namespace graspq::quality::internal {

struct LpSolver::Impl {
  glp_prob* prob = nullptr;
  int rows = 0;
  int cols = 0;
  glp_smcp parm{};
};

LpSolver::LpSolver(const LpConstraints& k) : impl_(std::make_unique<Impl>()) {
  const auto rows = static_cast<int>(k.A.rows());
  const auto cols = static_cast<int>(k.A.cols());
  GRASPQ_DEMAND(k.lo.size() == rows && k.hi.size() == rows && cols >= 1, "LP: inconsistent sizes");
  glp_term_out(GLP_OFF);  // the library never prints (GLPK's terminal output is per thread)
  impl_->rows = rows;
  impl_->cols = cols;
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
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (k.A(r, c) != 0.0) {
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
  // Tight primal/dual feasibility tolerances (GLPK's default 1e-7 would let the primal point violate
  // rows by 1e-7 relative; the caller scales it into the rows, which would cost that much of Q's
  // lower bound and keep the Q_ε loop from meeting its 1e-9 tolerance).
  impl_->parm.tol_bnd = 1e-12;
  impl_->parm.tol_dj = 1e-12;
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
  return out;
}

}  // namespace graspq::quality::internal
