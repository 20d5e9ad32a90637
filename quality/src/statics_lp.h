#pragma once
/// \file
/// A certified LP block of a statics space: max cᵀλ over lo ≤ Aλ ≤ hi, λ ≥ 0 (lo ≤ 0 ≤ hi, so λ = 0
/// is feasible), with a dual-feasible upper bound and a feasible primal point.

#include <mutex>

#include <Eigen/Core>

#include "lp.h"

namespace graspq::quality::internal {

/// Result of a certified solve.
struct CertifiedSupport {
  double upper = 0.0;  ///< ≥ max cᵀλ over the set (a dual bound, never an underestimate).
  Eigen::VectorXd x;   ///< A point of the set (λ ≥ 0, inequality rows hold exactly).
};

class StaticsLp {
 public:
  /// Throws nothing; check Bounded() after construction.
  explicit StaticsLp(LpConstraints constraints);
  /// Whether a boundedness certificate was found (every λ_j bounded on the set).
  bool Bounded() const { return bounded_; }
  /// Certified bound on Σ_j λ_j (valid when Bounded()).
  double CoefficientBound() const { return coefficient_bound_; }
  /// Maximises cᵀλ; thread-safe. Precondition: Bounded().
  CertifiedSupport Solve(const Eigen::VectorXd& c);
  /// Whether max Σ_{j ∈ cols} λ_j is bounded (for per-contact status). Thread-safe.
  bool ColumnsBounded(const std::vector<int>& cols);
  /// Columns that can be positive on the set's cone (largest support), and a basis of the
  /// directions of the cone's span in λ (cols × k). Thread-safe.
  Eigen::MatrixXd SpanBasis();
  const LpConstraints& constraints() const { return k_; }

 private:
  // Dual bound of multipliers pi after making them dual feasible (repair with y0_).
  double DualBound(Eigen::VectorXd pi, const Eigen::VectorXd& c) const;
  void ClampSigns(Eigen::VectorXd* pi) const;
  // `candidate` clipped to λ ≥ 0 and scaled towards 0 into every inequality row.
  Eigen::VectorXd FeasiblePoint(const Eigen::VectorXd& candidate) const;

  LpConstraints k_;
  std::mutex mutex_;
  LpSolver solver_;
  bool bounded_ = false;
  Eigen::VectorXd y0_;  // multipliers with Aᵀy0 > 0 (dual-feasibility repair)
  Eigen::VectorXd a0_;  // Aᵀy0
  double coefficient_bound_ = 0.0;
};

}  // namespace graspq::quality::internal
