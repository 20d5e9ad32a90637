#pragma once
/// \file
/// Ferrari–Canny Q_ε (radius of the largest origin-centred ball inside a grasp wrench space; 0
/// without force closure) of GWS_S, GWS_F, GWS_U by support-function queries only — never
/// enumerating the (m+1)^nc Minkowski points.
///
/// Algorithm (docs/measures.md, "Computing Q_ε" and "Certification"): grow an inner polytope P ⊂
/// GWS from support points (qhull, incremental); query the support function along the outward
/// normal a of P's facet nearest the origin and add the support point s(a) until the bounds meet:
///  - lower bound L = min over P's facets of the offset recomputed from the facet's own vertices
///    with every rounding error bounded, less the rounding bound of the support points
///    (SupportRoundingBound): L ≤ Q_ε of the stated wrench space, whatever qhull's merging did;
///  - upper bound U = min over queried unit directions of h(u), plus the rounding bound;
///  - a direction with h(u) ≤ kZeroSupportTolerance·scale certifies "not force closure" (Q ≤ U, U
///    within the numerical zero plus rounding);
///  - a wrench set missing a direction at the shared kDegeneracyTolerance (the rank test, or a
///    width h(u) + h(−u) ≤ kDegeneracyTolerance·scale found while building the initial polytope)
///    is "degenerate": Q = 0 to that tolerance, Q ≤ U, and the certificate is the thin direction.
/// Never clamped: L > U would be a defect and throws InternalError with the whole case. The result
/// is certified to the tolerance relative_tolerance·U + 4·rounding_allowance.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "graspq/quality/grasp.h"
#include "graspq/quality/types.h"
#include "graspq/quality/wrench_space.h"

namespace graspq::quality {

/// Numerical zero of the support function, relative to WrenchSpaceModel::scale: h(u) ≤
/// kZeroSupportTolerance·scale counts as h(u) ≤ 0 (a certificate), and a facet offset ≤ it does not
/// count as the origin being strictly inside. Rounding of h is ~1e-15·scale.
inline constexpr double kZeroSupportTolerance = 1e-12;

/// Options of ComputeEpsilon.
struct EpsilonOptions {
  /// Stop when U − L ≤ relative_tolerance·U. Default (std::nullopt): 1e-9 for linear cones, 1e-6
  /// for exact cones. Must be in [0, 1).
  std::optional<double> relative_tolerance;
  /// Budget of support-function queries (the initial polytope uses 12 to ~20). ≥ 1.
  int max_support_queries = 20000;
  /// Throws graspq::InputError naming the field if an option is out of range.
  void Validate() const;
};

/// Outcome of a Q_ε computation.
enum class EpsilonStatus {
  kForceClosure,     ///< The origin is strictly inside the GWS: lower > 0.
  kNotForceClosure,  ///< A certificate direction u with h(u) ≤ 0 (numerically) was found: Q = 0.
  kDegenerate,       ///< The wrench set has rank < 6 (never force closure): Q = 0.
  /// Neither a positive lower bound nor a certificate within the query budget (only possible for
  /// exact cones with the origin on or extremely near the GWS boundary): 0 ≤ Q ≤ upper.
  kUndecided,
  /// force_limits = statics: some contact force is limited by no joint, actuator or cap
  /// (EpsilonResult::unbounded_contacts), so the GWS is unbounded and Q_ε is not defined; Q = 0.
  kUnboundedForce,
};

/// "force_closure" / "not_force_closure" / "degenerate" / "undecided" / "unbounded_force".
const char* ToString(EpsilonStatus status);

/// Result of ComputeEpsilon. All wrench quantities are in N (moments divided by ρ).
struct EpsilonResult {
  WrenchSpace space = WrenchSpace::kF;
  EpsilonStatus status = EpsilonStatus::kUndecided;
  /// True when U − L ≤ relative_tolerance·U + 4·rounding_allowance (always true for
  /// kNotForceClosure and kDegenerate).
  bool converged = false;
  double lower = 0.0;  ///< Certified lower bound L ≤ Q [N] (0 unless force closure).
  /// Certified upper bound Q ≤ U [N] for kForceClosure / kUndecided. 0 for kNotForceClosure /
  /// kDegenerate, where Q = 0 to the status's tolerance: the certified bound there is Q ≤
  /// certificate_support + rounding_allowance.
  double upper = 0.0;
  double value = 0.0;  ///< The reported Q: `lower` (conservative); exactly 0 without force closure.
  /// Unit direction u along which the GWS comes closest to the origin (the query that gave
  /// `upper`); for kNotForceClosure / kDegenerate the certificate direction.
  Vector6d weakest_direction = Vector6d::Zero();
  /// kNotForceClosure / kDegenerate: unit u with h(u) ≤ 0 up to rounding (see certificate_support).
  std::optional<Vector6d> certificate;
  double certificate_support = 0.0;  ///< h(certificate) as computed (≤ zero_tolerance) [N].
  double zero_tolerance = 0.0;       ///< Numerical zero for h used in the certificate test [N].
  double relative_tolerance = 0.0;   ///< The tolerance used.
  /// SupportRoundingBound of the model [N]: subtracted from `lower`, added to `upper`.
  double rounding_allowance = 0.0;
  int rank = 0;                      ///< Rank of the wrench set (6 unless degenerate).
  int support_queries = 0;           ///< Support-function evaluations.
  int hull_vertices = 0;             ///< Vertices of the final inner polytope.
  int hull_facets = 0;               ///< Facets of the final inner polytope.
  /// Times qhull failed while adding a support point incrementally (e.g. QH6271, a "wide merge"
  /// topology error) and the inner polytope was rebuilt in one batch from its points.
  int hull_rebuilds = 0;
  /// Support points left out of the inner polytope because qhull could not hull them even in a
  /// batch rebuild. P stays a subset of the GWS, so the bounds stay certified; the run may end
  /// with converged = false.
  int skipped_support_points = 0;
  double seconds = 0.0;              ///< Wall time of the computation.
  WrenchConventions conventions;     ///< Conventions the result was computed with.
  /// kUnboundedForce: the contacts whose force nothing limits (indices into Grasp::contacts).
  std::vector<int> unbounded_contacts;
};

/// Q_ε of GWS_space for `grasp`. Throws graspq::InputError for invalid input (Grasp::Validate,
/// EpsilonOptions::Validate, space == kU without an actuation matrix) and graspq::InternalError
/// with a reproducible case if qhull fails on the initial polytope or on a batch rebuild of it (a
/// failure while adding one support point is recovered: see hull_rebuilds). Thread-safe: no global state; different calls may run
/// concurrently.
EpsilonResult ComputeEpsilon(const Grasp& grasp, WrenchSpace space,
                             const EpsilonOptions& options = {});

/// Same, on a prebuilt wrench-space model.
EpsilonResult ComputeEpsilon(const WrenchSpaceModel& model, const EpsilonOptions& options = {});

/// The default relative tolerance for a cone model (1e-9 linear, 1e-6 exact).
double DefaultRelativeTolerance(ConeModel model);

/// A bound [N] on the rounding error of one computed support value h(u) (‖u‖ = 1) and of one
/// computed support point s(u) (‖s − s_exact‖) of `model`: 2·(G + 64)·eps·scale with G the number
/// of groups (a sum of G group terms, each a product of a few dozen floating-point operations on
/// values bounded by the group's share of WrenchSpaceModel::scale; docs/measures.md).
double SupportRoundingBound(const WrenchSpaceModel& model);

/// Throws graspq::InternalError, with every input of `model` and `options` at full precision, when
/// the certified bounds are out of order (lower > upper): that cannot happen unless graspq has a
/// defect, and is never hidden by clamping. Used by ComputeEpsilon; public so that it is tested.
void CheckCertifiedBounds(double lower, double upper, const WrenchSpaceModel& model,
                          const EpsilonOptions& options);

}  // namespace graspq::quality
