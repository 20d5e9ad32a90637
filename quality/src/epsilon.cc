#include "graspq/quality/epsilon.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <vector>

#include "graspq/common/error.h"
#include "graspq/quality/convex_hull.h"
#include "graspq/quality/statics_force_set.h"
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
    case EpsilonStatus::kUnboundedForce:
      return "unbounded_force";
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

  // 0. force_limits = statics (issue 22): a contact force nothing limits makes the GWS unbounded.
  if (model.statics) {
    for (std::size_t i = 0; i < model.statics->contact_status.size(); ++i) {
      if (model.statics->contact_status[i] == ContactForceStatus::kUnbounded)
        result.unbounded_contacts.push_back(static_cast<int>(i));
    }
    if (!result.unbounded_contacts.empty()) {
      result.status = EpsilonStatus::kUnboundedForce;
      result.converged = false;
      return finish();
    }
  }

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
  hull.VisitNewFacets([](const double*, double) {});  // the heap starts from a full scan

  // 3. Grow: query along the normal of the facet nearest the origin, add the support point beyond
  // it.
  //    Facets are kept in a min-heap by offset, fed with the facets each insertion creates, so that
  //    the hull need not be scanned every iteration. The heap only chooses query directions: an
  //    entry whose facet has been grown past is recognised (some point of P lies beyond it) and
  //    dropped, and every lower bound is certified by a full scan of the hull's facets
  //    (NearestFacet) before it is used.
  struct Entry {
    double offset;
    Vector6d normal;
    std::size_t points_when_made;  // only later points can lie beyond this facet
    bool operator>(const Entry& o) const { return offset > o.offset; }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  // A facet with offset ≥ (1 − rel)·U can neither improve U (h ≥ offset along its normal) nor keep
  // the bounds apart: only nearer facets are worth a query.
  auto push = [&](const double* normal, double offset) {
    if (offset >= (1.0 - rel) * upper) return;
    heap.push(Entry{offset, Eigen::Map<const Vector6d>(normal), points.size()});
  };
  auto refill = [&]() {
    heap = decltype(heap)();
    hull.VisitFacets(push);
  };
  // Whether a point added after the entry was made lies beyond its hyperplane (it was grown past).
  auto stale = [&points, zero_tol](const Entry& e) {
    for (std::size_t k = e.points_when_made; k < points.size(); ++k) {
      if (e.normal.dot(points[k]) > e.offset + zero_tol) return true;
    }
    return false;
  };
  refill();
  double lower = 0.0;
  bool converged = false;
  bool stalled = false;
  while (result.support_queries < options.max_support_queries) {
    if (heap.empty()) refill();
    if (heap.empty()) {  // every facet of P is within the tolerance of U: certify and stop
      const Hyperplane nearest = hull.NearestFacet();
      lower = nearest.offset > zero_tol ? nearest.offset : 0.0;
      converged = lower > 0.0 && upper - lower <= rel * upper;
      break;
    }
    const Entry top = heap.top();
    heap.pop();
    if (stale(top)) continue;
    const Vector6d a = top.normal.normalized();
    if (query(a, &s)) {
      const HullSummary summary = hull.Summary();
      result.hull_vertices = summary.num_vertices;
      result.hull_facets = summary.num_facets;
      return finish();
    }
    if (top.offset > zero_tol && upper - top.offset <= rel * upper) {
      // Candidate convergence: certify with every facet of P (P ⊂ GWS, so the ball of radius of its
      // nearest facet's offset is inside the GWS once the origin is strictly inside P).
      const Hyperplane nearest = hull.NearestFacet();
      lower = nearest.offset > zero_tol ? nearest.offset : 0.0;
      if (lower > 0.0 && upper - lower <= rel * upper) {
        converged = true;
        break;
      }
      refill();  // the heap missed a facet (a merge): start again from all of them
      continue;
    }
    if (!hull.AddPoint(s)) {  // s is within rounding of P: no further progress along a
      if (stalled) break;
      stalled = true;
      refill();
      continue;
    }
    stalled = false;
    points.push_back(s);
    hull.VisitNewFacets(push);
  }
  const HullSummary summary = hull.Summary();
  result.hull_vertices = summary.num_vertices;
  result.hull_facets = summary.num_facets;
  if (!converged) {  // budget or stall: the certified lower bound of the final hull
    const double b = summary.nearest_facet.offset;
    lower = b > zero_tol ? b : 0.0;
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
