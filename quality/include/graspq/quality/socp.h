#pragma once
/// \file
/// A small dense second-order cone program (SOCP) solver in Eigen: a primal log-barrier interior point
/// method with damped Newton steps, for problems with a handful of variables (the PCR problem has
/// dim E + 1 ≤ 3·nc − 5 of them). graspq::quality depends on Eigen and qhull only, so this replaces an
/// external NLP solver for the PCR problem (docs/robustness.md, "Solver").
///
/// Problem (standard conic form, every cone k is a second-order cone of dimension 1 + r_k):
///
///     maximize   cᵀx
///     subject to z_k = A_k x + b_k,   z_k = (u_k, v_k),   u_k ≥ ‖v_k‖   for every cone k,
///
/// where a cone with r_k = 0 is a linear inequality u_k ≥ 0. The rows of all cones are stacked in one
/// matrix A (cone k owns rows offset_k … offset_k + r_k, its first row is u_k).
///
/// The method follows the central path of  −τ cᵀx + Σ_k ψ_k(z_k)  (ψ = −log(u² − ‖v‖²) for r > 0,
/// −log u for r = 0; barrier parameter θ = Σ (r_k > 0 ? 2 : 1)) with τ ← growth·τ until θ/τ ≤ gap_tolerance.
/// At the end it returns a dual certificate (ζ_k in the dual cone, ζ_k,0 ≥ ‖ζ_k,v‖) with the residual
/// c + Aᵀζ; for every feasible x, cᵀx ≤ ζᵀb + (c + Aᵀζ)ᵀx, so a small residual proves optimality up to
/// the reported gap.

#include <vector>

#include <Eigen/Core>

namespace graspq::quality {

/// A dense SOCP in conic form (see the file comment). Sizes: c has n entries, A is rows × n, b has rows
/// entries, cone_dims[k] = 1 + r_k and Σ cone_dims = rows.
struct SocpProblem {
  Eigen::VectorXd c;           ///< Objective (maximised), n.
  Eigen::MatrixXd A;           ///< Stacked cone rows, rows × n.
  Eigen::VectorXd b;           ///< Stacked cone offsets, rows.
  std::vector<int> cone_dims;  ///< 1 + r_k for each cone k, in row order.

  /// Throws InputError if the sizes are inconsistent or any entry is not finite.
  void Validate() const;
};

/// Options of SolveSocp. Tolerances are absolute in the units of cᵀx: scale the problem to O(1) first.
struct SocpOptions {
  double gap_tolerance = 1e-10;    ///< Stop when the barrier gap θ/τ is below this.
  double initial_tau = 1.0;        ///< τ of the first centring step.
  double tau_growth = 20.0;        ///< τ multiplier between centring steps (> 1).
  /// Newton decrement² / 2 ending the final centring (intermediate ones stop at 1e-3); the loop also
  /// ends at the rounding floor (λ² no longer halving), so a tiny value means "as exact as possible".
  double centering_tolerance = 1e-20;
  int max_newton_steps = 400;      ///< Total Newton step budget.

  /// Throws InputError on non-positive tolerances, tau_growth ≤ 1 or max_newton_steps < 1.
  void Validate() const;
};

/// How SolveSocp ended (SocpStatusName gives "optimal", "iteration_limit", "numerical_issue", "stalled").
enum class SocpStatus {
  kOptimal,         ///< Gap below gap_tolerance.
  kIterationLimit,  ///< Newton budget exhausted; x is feasible, the certificate is the last one.
  kNumericalIssue,  ///< A Newton system could not be solved or the line search stalled; x is feasible.
  /// θ/τ reached gap_tolerance, but the last centring ended in a line search that found no decrease
  /// (λ² < 1e-4, taken as centred): the gap θ/τ is not proven, judge the point by its certificate.
  kStalled,
};

/// Result of SolveSocp.
struct SocpResult {
  SocpStatus status = SocpStatus::kNumericalIssue;
  Eigen::VectorXd x;            ///< Strictly feasible final point, n.
  double value = 0.0;           ///< cᵀx.
  Eigen::VectorXd dual;         ///< ζ (rows), stacked like A's rows; each block is in its cone.
  double dual_value = 0.0;      ///< ζᵀb: an upper bound on the optimum when the residual is 0.
  double dual_residual = 0.0;   ///< ‖c + Aᵀζ‖∞.
  double gap = 0.0;             ///< Barrier gap θ/τ at the end.
  int newton_steps = 0;         ///< Newton steps taken.
  int centering_steps = 0;      ///< Outer (τ) iterations.
  int stalled_line_searches = 0;  ///< Centrings that ended in a stalled line search (any τ).
};

/// "optimal", "iteration_limit", "numerical_issue", "stalled".
const char* SocpStatusName(SocpStatus status);

/// Solves `problem` from a strictly feasible `x0` (every cone strictly interior: u > ‖v‖).
/// Throws InputError if the problem is inconsistent or x0 is not strictly feasible. The problem must be
/// bounded in the directions the barrier can follow (every variable must appear in some cone row so the
/// Newton matrix is positive definite on the feasible set); otherwise status kNumericalIssue.
/// Thread-safe (no shared state).
SocpResult SolveSocp(const SocpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& x0,
                     const SocpOptions& options = {});

/// min_k (u_k − ‖v_k‖) at x: positive iff x is strictly feasible.
double SocpMinSlack(const SocpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& x);

}  // namespace graspq::quality
