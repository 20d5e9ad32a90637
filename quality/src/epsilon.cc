#include "graspq/quality/epsilon.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <string>
#include <vector>

#include "graspq/common/error.h"
#include "graspq/quality/convex_hull.h"
#include "graspq/quality/statics_force_set.h"
#include "graspq/quality/support.h"
#include "svd6.h"

namespace graspq::quality {
namespace {

// Initial-polytope rounds (each adds the support points along ± the thinnest direction of the
// points so far); six suffice for a 6-D set, the rest is margin.
constexpr int kMaxSpanRounds = 24;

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
    if (s[k] > kDegeneracyTolerance * s[0]) ++rank;
  }
  return rank;
}

// Every input of the model at full precision, so that a defect can be reproduced.
std::string DescribeModel(const WrenchSpaceModel& model, const EpsilonOptions& options) {
  std::ostringstream out;
  out.precision(17);
  const Eigen::IOFormat row(Eigen::FullPrecision, Eigen::DontAlignCols, " ", "; ", "", "", "[",
                            "]");
  out << "wrench space " << ToString(model.space) << ", cone "
      << (model.conventions.cone.model == ConeModel::kLinear ? "linear" : "exact") << " ("
      << model.conventions.cone.edges << " edges), scale " << model.scale << ", torque radius "
      << model.conventions.torque_radius << ", relative_tolerance "
      << (options.relative_tolerance ? std::to_string(*options.relative_tolerance) : "default")
      << ", max_support_queries " << options.max_support_queries << "\n";
  for (const ContactWrenchSet& c : model.contacts) {
    out << "contact " << c.contact_index << ": mu " << c.friction << " gamma "
        << c.torsional_friction << " f_max " << c.max_force << " bound "
        << (c.force_bound == ForceBound::kNormal ? "normal" : "magnitude") << "\n  force_map "
        << c.force_map.format(row) << "\n  frame " << c.frame.format(row) << "\n  torsion_map "
        << c.torsion_map.transpose().format(row) << "\n  vertices " << c.vertices.format(row)
        << "\n";
  }
  for (std::size_t g = 0; g < model.groups.size(); ++g) {
    out << "group " << g << ":";
    for (std::size_t k = 0; k < model.groups[g].contacts.size(); ++k) {
      out << ' ' << model.groups[g].contacts[k] << '*' << model.groups[g].weights[k];
    }
    out << "\n";
  }
  return out.str();
}

// Q ≤ (h + rounding)/‖u‖ with ‖u‖ ≥ 1 − 4·eps for a normalised double direction.
double CertifiedUpper(double h, double rounding) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const double bound = h + rounding;
  return bound > 0.0 ? bound * (1.0 + 8.0 * kEps) : bound;
}

// kRebuilt: s is in P, whose facets are all new (the heap must be refilled).
enum class Growth { kAdded, kInside, kRebuilt, kSkipped };

Eigen::MatrixXd Columns(const std::vector<Vector6d>& points, std::size_t count, const Vector6d* extra) {
  Eigen::MatrixXd m(6, static_cast<Eigen::Index>(count + (extra ? 1 : 0)));
  for (std::size_t i = 0; i < count; ++i) m.col(static_cast<Eigen::Index>(i)) = points[i];
  if (extra) m.col(m.cols() - 1) = *extra;
  return m;
}

// Adds the support point s to the inner polytope P = conv(points). The hull was built in one batch from
// points[0, *batch) and has had points[*batch, end) added one at a time since. qhull can stop with a
// topology error (QH6271, a "wide merge") while adding a point incrementally to a badly scaled hull; its
// state is then unusable. P is then rebuilt in one batch with s (qhull processes the points in another
// order); if that fails as well, the hull before s is rebuilt exactly as it was made (the same batch and
// the same insertions: qhull is deterministic) and s is skipped. Either way P ⊆ GWS and its facets are
// those of a hull qhull completed, so the certified bounds keep their meaning (docs/measures.md,
// "Certification of the bounds").
Growth Grow(const std::vector<Vector6d>& points, const Vector6d& s, std::size_t* batch, IncrementalHull* hull,
            EpsilonResult* result) {
  try {
    return hull->AddPoint(s) ? Growth::kAdded : Growth::kInside;
  } catch (const InternalError&) {
    ++result->hull_rebuilds;
  }
  try {
    *hull = IncrementalHull(Columns(points, points.size(), &s));
    hull->VisitNewFacets([](const double*, double) {});
    *batch = points.size() + 1;
    return Growth::kRebuilt;
  } catch (const InternalError&) {
    ++result->skipped_support_points;
  }
  *hull = IncrementalHull(Columns(points, *batch, nullptr));  // replay: these steps succeeded before
  for (std::size_t i = *batch; i < points.size(); ++i) hull->AddPoint(points[i]);
  hull->VisitNewFacets([](const double*, double) {});
  return Growth::kSkipped;
}

}  // namespace

double SupportRoundingBound(const WrenchSpaceModel& model) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  return 2.0 * (static_cast<double>(model.groups.size()) + 64.0) * kEps * model.scale;
}

void CheckCertifiedBounds(double lower, double upper, const WrenchSpaceModel& model,
                          const EpsilonOptions& options) {
  if (lower <= upper) return;
  std::ostringstream out;
  out.precision(17);
  out << "Q_eps bounds out of order: certified lower " << lower << " > certified upper " << upper
      << " (a defect in graspq: please report it with this case)\n"
      << DescribeModel(model, options);
  throw InternalError(out.str());
}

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
  // Rounding allowance of one support value or support point (docs/measures.md, "Certification"):
  // subtracted from the lower bound, added to the upper bound, and allowed in the stopping test.
  const double rounding = SupportRoundingBound(model);
  result.rounding_allowance = rounding;
  auto finish = [&]() -> EpsilonResult {
    result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return result;
  };
  auto certify = [&](const Vector6d& u, double h, EpsilonStatus status) {
    result.status = status;
    result.converged = true;
    // Q = 0 to the tolerance of the status; the certified bound is Q ≤ h + rounding_allowance
    // (docs/measures.md, "Certification of the bounds").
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

  double upper = std::numeric_limits<double>::infinity();  // min of the computed h(u)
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
  //    then along ± the thinnest direction of their affine hull until it spans R^6. A GWS whose
  //    width along that direction is within the shared degeneracy tolerance is degenerate (the
  //    same tolerance as the rank test), with the thinner side as certificate.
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
    const int affine_rank = AffineRank(points, &thin);
    if (affine_rank == 6) break;
    if (round == kMaxSpanRounds) {  // never seen; honest rather than an abort
      result.status = EpsilonStatus::kUndecided;
      result.upper = CertifiedUpper(upper, rounding);
      result.weakest_direction = weakest;
      return finish();
    }
    Vector6d s_plus, s_minus;
    if (query(thin, &s_plus)) return finish();
    const double h_plus = thin.dot(s_plus);
    if (query(-thin, &s_minus)) return finish();
    const double h_minus = -thin.dot(s_minus);
    if (h_plus + h_minus <= kDegeneracyTolerance * model.scale) {
      const bool plus_thinner = h_plus <= h_minus;
      certify(plus_thinner ? Vector6d(thin) : Vector6d(-thin), plus_thinner ? h_plus : h_minus,
              EpsilonStatus::kDegenerate);
      result.rank = affine_rank;
      return finish();
    }
    points.push_back(s_plus);
    points.push_back(s_minus);
  }
  Eigen::MatrixXd initial(6, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i)
    initial.col(static_cast<Eigen::Index>(i)) = points[i];
  IncrementalHull hull(initial);
  hull.VisitNewFacets([](const double*, double) {});  // the heap starts from a full scan
  std::size_t batch = points.size();  // points[0, batch) were hulled in one batch, the rest one by one

  // The stopping test on certified bounds: U − L ≤ rel·U plus the rounding of both bounds.
  auto close_enough = [&](double certified_lower) {
    const double u = CertifiedUpper(upper, rounding);
    return certified_lower > 0.0 && u - certified_lower <= rel * u + 4.0 * rounding;
  };
  // The certified lower bound of the current P: every facet's offset recomputed from its vertices
  // with rounding bounded (CertifiedNearestFacet), less the rounding of the support points.
  auto certified_lower = [&]() {
    const double b = hull.CertifiedNearestFacet().offset - rounding;
    return b > zero_tol ? b : 0.0;
  };

  // 3. Grow: query along the normal of the facet nearest the origin, add the support point beyond
  //    it. Facets are kept in a min-heap by offset, fed with the facets each insertion creates, so
  //    that the hull need not be scanned every iteration. The heap only chooses query directions:
  //    an entry whose facet has been grown past is recognised (some point of P lies beyond it) and
  //    dropped, and every lower bound is certified by a full scan of the hull's facets before it
  //    is used.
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
  bool certified = false;  // `lower` is certified_lower() of the final hull
  bool stalled = false;
  while (result.support_queries < options.max_support_queries) {
    if (heap.empty()) refill();
    if (heap.empty()) {  // every facet of P is within the tolerance of U: certify and stop
      lower = certified_lower();
      certified = true;
      break;
    }
    const Entry top = heap.top();
    heap.pop();
    if (stale(top)) continue;
    const Vector6d a = top.normal.normalized();
    if (query(a, &s)) {
      result.hull_vertices = hull.num_vertices();
      result.hull_facets = hull.num_facets();
      return finish();
    }
    if (top.offset > zero_tol && upper - top.offset <= rel * upper + 4.0 * rounding) {
      // Candidate convergence: certify with every facet of P (P ⊂ GWS, so the ball of radius of its
      // nearest facet's certified offset is inside the GWS once the origin is strictly inside P).
      lower = certified_lower();
      if (close_enough(lower)) {
        certified = true;
        break;
      }
      refill();  // the heap missed a facet (a merge): start again from all of them
      continue;
    }
    const Growth growth = Grow(points, s, &batch, &hull, &result);
    // s is within rounding of P, or qhull cannot hull it with P: no further progress along a
    if (growth == Growth::kInside || growth == Growth::kSkipped) {
      if (stalled) break;
      stalled = true;
      refill();
      continue;
    }
    stalled = false;
    points.push_back(s);
    if (growth == Growth::kRebuilt) {
      refill();
    } else {
      hull.VisitNewFacets(push);
    }
  }
  result.hull_vertices = hull.num_vertices();
  result.hull_facets = hull.num_facets();
  if (!certified) lower = certified_lower();  // budget or stall: the final hull's bound
  result.weakest_direction = weakest;
  const double certified_upper = CertifiedUpper(upper, rounding);
  if (lower > 0.0) {
    // No clamping: L ≤ Q ≤ U holds by construction, so L > U is a defect, reported with the case.
    CheckCertifiedBounds(lower, certified_upper, model, options);
    result.status = EpsilonStatus::kForceClosure;
    result.lower = lower;
    result.upper = certified_upper;
    result.value = lower;
    result.converged = close_enough(lower);
  } else {
    result.status = EpsilonStatus::kUndecided;
    result.lower = 0.0;
    result.upper = certified_upper;
    result.value = 0.0;
    result.converged = false;
  }
  return finish();
}

}  // namespace graspq::quality
