#pragma once
/// \file
/// Small dense least-distance problems for the closing model's quasi-static step (closing.cc):
///   NNLS  min ‖E x − f‖ subject to x ≥ 0          (Lawson & Hanson, "Solving Least Squares Problems",
///                                                   1974, ch. 23, algorithm NNLS),
///   LDP   min ‖x‖ subject to G x ≥ h               (ibid. ch. 23, §4: the dual of LDP is an NNLS),
///   projection  min ‖d − r‖ subject to A d ≥ b     (LDP in x = d − r).
/// The problems have a few tens of variables and constraints (one row per touching link and joint near a
/// limit); Debian's Eigen 3.4 has no NNLS module, GLPK solves LPs only and NLopt's SLSQP is unreliable
/// here (see env notes), so the classic active-set algorithm is implemented directly, with exact
/// termination: at most 3·n outer iterations, each a least-squares solve on the passive set.

#include <Eigen/Core>

namespace graspq::planner::internal {

/// Outcome of LeastDistance / ProjectOntoPolyhedron.
struct LeastDistanceResult {
  bool feasible = false;      ///< false: no x satisfies the constraints (within the tolerance).
  bool converged = false;     ///< false: the iteration cap was hit (x is the last iterate).
  Eigen::VectorXd x;          ///< The solution (zero-length if infeasible).
  /// KKT multipliers λ ≥ 0 of the constraints (zero-length if infeasible): LeastDistance: x = Gᵀλ;
  /// ProjectOntoPolyhedron: d − r = Aᵀλ (one per row of A; 0 for void zero rows).
  Eigen::VectorXd multipliers;
};

/// min ‖E x − f‖ over x ≥ 0. *converged (optional) is false if the iteration cap was hit.
Eigen::VectorXd NonNegativeLeastSquares(const Eigen::MatrixXd& E, const Eigen::VectorXd& f,
                                        bool* converged = nullptr);

/// min ‖x‖ subject to G x ≥ h (G: m × n, h: m). m = 0 gives x = 0.
LeastDistanceResult LeastDistance(const Eigen::MatrixXd& G, const Eigen::VectorXd& h);

/// min ‖d − r‖ subject to A d ≥ b: the Euclidean projection of r onto the polyhedron.
LeastDistanceResult ProjectOntoPolyhedron(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                          const Eigen::VectorXd& r);

}  // namespace graspq::planner::internal
