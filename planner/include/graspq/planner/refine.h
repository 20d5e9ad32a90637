#pragma once
/// \file
/// Derivative-free local maximisation in a box with NLopt (the planner's local refinement of the best
/// candidates over wrist pose and pre-shape). Deterministic: the algorithms offered use no random numbers
/// and stop on an evaluation budget, never on wall-clock time.

#include <functional>
#include <string>

#include <Eigen/Core>

namespace graspq::planner {

/// NLopt local derivative-free algorithm.
enum class RefineAlgorithm {
  kSbplx,       ///< NLOPT_LN_SBPLX (Subplex; robust on noisy, piecewise-constant objectives). Default.
  kBobyqa,      ///< NLOPT_LN_BOBYQA (quadratic model; needs ≥ 2n+1 evaluations to get going).
  kCobyla,      ///< NLOPT_LN_COBYLA (linear models).
  kNelderMead,  ///< NLOPT_LN_NELDERMEAD.
};

/// Name used in output files ("sbplx", "bobyqa", "cobyla", "neldermead").
std::string RefineAlgorithmName(RefineAlgorithm algorithm);
/// Inverse of RefineAlgorithmName; throws InputError naming the value if unknown.
RefineAlgorithm ParseRefineAlgorithm(const std::string& name);

/// Options of MaximizeInBox.
struct RefineOptions {
  RefineAlgorithm algorithm = RefineAlgorithm::kSbplx;
  int max_evaluations = 40;  ///< Objective evaluations (≥ 1), including the one at x0.
  double xtol_rel = 1e-3;    ///< Relative step tolerance (NLopt xtol_rel, ≥ 0).
  /// Throws InputError naming the field if a value is out of range.
  void Validate() const;
};

/// Result of MaximizeInBox.
struct RefineResult {
  Eigen::VectorXd x;           ///< Best point found (x0 if nothing better).
  double value = 0;            ///< f(x).
  double initial_value = 0;    ///< f(x0).
  int evaluations = 0;         ///< Objective evaluations made.
  std::string stop_reason;     ///< NLopt's result, e.g. "maxeval_reached", "xtol_reached".
};

/// Maximises f over the box [lower, upper] starting at x0 (clamped into the box) with initial step
/// sizes `initial_step` (one per coordinate, > 0). Non-finite values of f count as −∞. The best point
/// seen is returned even if NLopt reports a failure. Exceptions thrown by f are rethrown after NLopt is
/// stopped. Throws InputError on mismatched sizes, an empty box (lower > upper), non-positive steps.
RefineResult MaximizeInBox(const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x0,
                           const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                           const Eigen::VectorXd& initial_step, const RefineOptions& options = {});

}  // namespace graspq::planner
