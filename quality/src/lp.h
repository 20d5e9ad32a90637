#pragma once
/// \file
/// The one small LP interface of graspq::quality (implemented with GLPK in lp_glpk.cc; no GLPK
/// header leaves that file). Problems have the form
///     maximise cᵀx  subject to  lo ≤ A x ≤ hi,  x ≥ 0,
/// with lo_r = −∞ / hi_r = +∞ allowed and lo_r = hi_r for an equality row. The constraint data are
/// fixed when the solver is made; each Solve changes only c and warm-starts from the last basis.
/// Not thread-safe: one LpSolver per thread (callers guard shared solvers with a mutex).

#include <memory>

#include <Eigen/Core>

namespace graspq::quality::internal {

/// Constraint data of an LP (see the file comment).
struct LpConstraints {
  Eigen::MatrixXd A;   ///< rows × cols.
  Eigen::VectorXd lo;  ///< rows; −∞ allowed.
  Eigen::VectorXd hi;  ///< rows; +∞ allowed; lo ≤ hi.
};

/// Outcome of one solve.
enum class LpStatus { kOptimal, kUnbounded, kInfeasible, kFailed };

/// A primal point and row multipliers. Neither is trusted by callers: they re-derive feasibility
/// and a dual bound from them (statics_support.cc).
struct LpSolution {
  LpStatus status = LpStatus::kFailed;
  Eigen::VectorXd x;         ///< cols; the solver's primal point.
  Eigen::VectorXd row_dual;  ///< rows; multipliers π with c − Aᵀπ ≤ 0 at an optimum (maximise).
  double objective = 0.0;    ///< cᵀx as reported by the solver.
  /// The vertex and multipliers of the solver's final basis recomputed in double from the
  /// constraint data (LU with partial pivoting and one step of iterative refinement): GLPK's own
  /// values are only accurate to its feasibility tolerances (~1e-9 relative), which would keep the
  /// Q_ε loop from closing its certified gap (issue 22's hang). Empty when the basis could not be
  /// recovered (no optimum, or a singular basis matrix).
  Eigen::VectorXd polished_x;         ///< cols.
  Eigen::VectorXd polished_row_dual;  ///< rows.
};

/// A warm-started simplex on fixed constraints.
class LpSolver {
 public:
  explicit LpSolver(const LpConstraints& constraints);
  ~LpSolver();
  LpSolver(const LpSolver&) = delete;
  LpSolver& operator=(const LpSolver&) = delete;
  /// Maximises cᵀx (c has cols entries).
  LpSolution Solve(const Eigen::VectorXd& c);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspq::quality::internal
