#include "graspq/quality/epsilon.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "graspq/common/error.h"
#include "graspq/quality/convex_hull.h"
#include "graspq/quality/support.h"
#include "svd6.h"

namespace graspq::quality {
namespace {

// Relative singular-value threshold for the initial support points to affinely span R^6.
constexpr double kAffineTolerance = 1e-9;

using Clock = std::chrono::steady_clock;

// Affine rank of `points` and the unit direction of least extent (orthogonal to the affine hull
// when the rank is < 6).
int AffineRank(const std::vector<Vector6d>& points, Vector6d* thin_direction) {
  Eigen::MatrixXd D(6, static_cast<Eigen::Index>(points.size()) - 1);
  for (std::size_t i = 1; i < points.size(); ++i) {
    D.col(static_cast<Eigen::Index>(i) - 1) = points[i] - points[0];
  }
  Vector6d s;
  Matrix6d U;
  internal::LeftSingular6(D, &s, &U);
  *thin_direction = U.col(5);
  if (!(s[0] > 0.0)) return 0;
  int rank = 0;
  for (int k = 0; k < 6; ++k) {
    if (s[k] > kAffineTolerance * s[0]) ++rank;
  }
  return rank;
}

}  // namespace

const char* ToString(EpsilonStatus status) {
  switch (status) {
    case EpsilonStatus::kForceClosure:
      return "force_closure";
    case EpsilonStatus::kNotForceClosure:
      return "not_force_closure";
    case EpsilonStatus::kDegenerate:
      return "degenerate";
    case EpsilonStatus::kUndecided:
      return "undecided";
  }
  return "unknown";
}

double DefaultRelativeTolerance(ConeModel model) {
  return model == ConeModel::kLinear ? 1e-9 : 1e-6;
}

void EpsilonOptions::Validate() const {
  if (relative_tolerance) {
    GRASPQ_THROW_UNLESS(std::isfinite(*relative_tolerance) && *relative_tolerance >= 0.0 &&
                            *relative_tolerance < 1.0,
                        "epsilon options: relative_tolerance must be in [0, 1), got ",
                        *relative_tolerance);
  }
  GRASPQ_THROW_UNLESS(max_support_queries >= 1,
                      "epsilon options: max_support_queries must be >= 1, got ",
                      max_support_queries);
}

EpsilonResult ComputeEpsilon(const Grasp& grasp, WrenchSpace space, const EpsilonOptions& options) {
  options.Validate();
  return ComputeEpsilon(BuildWrenchSpace(grasp, space), options);
}

EpsilonResult ComputeEpsilon(const WrenchSpaceModel& model, const EpsilonOptions& options) {
  options.Validate();
  const Clock::time_point start = Clock::now();
  EpsilonResult result;
  result.space = model.space;
  result.conventions = model.conventions;
  result.relative_tolerance =
      options.relative_tolerance.value_or(DefaultRelativeTolerance(model.conventions.cone.model));
  const double zero_tol = kZeroSupportTolerance * model.scale;
  result.zero_tolerance = zero_tol;
  const double rel = result.relative_tolerance;
  auto finish = [&]() -> EpsilonResult {
    result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return result;
  };
  auto certify = [&](const Vector6d& u, double h, EpsilonStatus status) {
    result.status = status;
    result.converged = true;
    result.lower = result.upper = result.value = 0.0;
    result.certificate = u;
    result.certificate_support = h;
    result.weakest_direction = u;
  };

  // 1. Rank: a wrench set of rank < 6 cannot contain a 6-D ball (and qhull cannot hull it).
  const WrenchSpaceRank rank = ComputeWrenchSpaceRank(model);
  result.rank = rank.rank;
  if (rank.rank < 6) {
    const double h = EvaluateSupport(model, rank.null_direction);
    result.support_queries = 1;
    certify(rank.null_direction, h, EpsilonStatus::kDegenerate);
    return finish();
  }

  double upper = std::numeric_limits<double>::infinity();
  Vector6d weakest = Vector6d::Zero();
  // Queries a unit direction; returns true if it certified "not force closure".
  auto query = [&](const Vector6d& u, Vector6d* point) -> bool {
    const double h = EvaluateSupport(model, u, point);
    ++result.support_queries;
    if (h < upper) {
      upper = h;
      weakest = u;
    }
    if (h <= zero_tol) {
      certify(u, h, EpsilonStatus::kNotForceClosure);
      return true;
    }
    return false;
  };

  // 2. Initial inner polytope: support points along ± the principal directions of the wrench set,
  //    then along directions orthogonal to their affine hull until it spans R^6.
  std::vector<Vector6d> points;
  Vector6d s;
  for (int k = 0; k < 6; ++k) {
    for (double sign : {1.0, -1.0}) {
      if (query(sign * rank.principal_directions.col(k), &s)) return finish();
      points.push_back(s);
    }
  }
  for (int round = 0;; ++round) {
    Vector6d thin;
    if (AffineRank(points, &thin) == 6) break;
    GRASPQ_DEMAND(round < 24, "the support points of a rank-6 wrench space do not span R^6");
    for (double sign : {1.0, -1.0}) {
      if (query(sign * thin, &s)) return finish();
      points.push_back(s);
    }
  }
  Eigen::MatrixXd initial(6, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i)
    initial.col(static_cast<Eigen::Index>(i)) = points[i];
  IncrementalHull hull(initial);

  // 3. Grow: query along the nearest facet's normal, add the support point beyond it.
  double lower = 0.0;
  bool converged = false;
  while (result.support_queries < options.max_support_queries) {
    const Hyperplane facet = hull.NearestFacet();
    const Vector6d a = Vector6d(facet.normal).normalized();
    const double b = facet.offset;
    if (query(a, &s)) {
      const HullSummary summary = hull.Summary();
      result.hull_vertices = summary.num_vertices;
      result.hull_facets = summary.num_facets;
      return finish();
    }
    // P ⊂ GWS, so the ball of radius b is inside the GWS once the origin is strictly inside P.
    lower = b > zero_tol ? b : 0.0;
    if (lower > 0.0 && upper - lower <= rel * upper) {
      converged = true;
      break;
    }
    if (!hull.AddPoint(s)) break;  // s is within rounding of P: no further progress possible
  }
  const HullSummary summary = hull.Summary();
  result.hull_vertices = summary.num_vertices;
  result.hull_facets = summary.num_facets;
  // The last facet may have been grown past: take the final hull's nearest facet as L.
  if (!converged) {
    const double b = summary.nearest_facet.offset;
    lower = std::max(lower, b > zero_tol ? b : 0.0);
  }
  result.weakest_direction = weakest;
  if (lower > 0.0) {
    // L ≤ Q ≤ U; when the last facet is a facet of the GWS, L and U agree up to rounding and may
    // come out in the wrong order by an ulp: report L = U then.
    lower = std::min(lower, upper);
    result.status = EpsilonStatus::kForceClosure;
    result.lower = lower;
    result.upper = upper;
    result.value = lower;
    result.converged = upper - lower <= rel * upper;
  } else {
    result.status = EpsilonStatus::kUndecided;
    result.lower = 0.0;
    result.upper = upper;
    result.value = 0.0;
    result.converged = false;
  }
  return finish();
}

}  // namespace graspq::quality
