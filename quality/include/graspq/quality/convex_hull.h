#pragma once
/// \file
/// Convex hulls of point sets in R^d (d ≥ 2, used with d = 6 for wrench spaces), through qhull's
/// reentrant C API (libqhull_r): one qhT per hull object, no global state, so different hulls may
/// be built and grown on different threads at the same time. Qhull's joggle option (QJ) is never
/// used: facets are the exact hull of the given points up to floating-point rounding (qhull merges
/// nearly coplanar facets).
///
/// Qhull cannot hull a point set whose affine hull has dimension < d ("flat" input, QH6154):
/// callers check the rank first (see WrenchSpaceRank in wrench_space.h). A qhull failure is
/// reported as graspq::InternalError carrying qhull's own message and every input point at full
/// precision, so that the case can be reproduced.

#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace graspq::quality {

/// An oriented hyperplane {x : normal·x = offset} with unit `normal` pointing out of a hull, which
/// lies in normal·x ≤ offset. `offset` is the signed distance of the hyperplane from the origin: >
/// 0 when the origin is on the inner side.
struct Hyperplane {
  Eigen::VectorXd normal;  ///< Unit outward normal, size d.
  double offset =
      0.0;  ///< Signed distance from the origin (positive: origin inside the half-space).
};

/// Summary of a hull relative to the origin.
struct HullSummary {
  int dimension = 0;     ///< d.
  int num_points = 0;    ///< Points given (including interior ones).
  int num_vertices = 0;  ///< Hull vertices.
  int num_facets = 0;    ///< Hull facets (qhull's possibly merged, non-simplicial facets).
  /// The facet with the smallest offset: the origin's distance to the boundary when the origin is
  /// inside, the most separating facet (negative offset) when it is outside.
  Hyperplane nearest_facet;
  /// True when every facet has offset > 0 (the origin is in the interior of the hull).
  bool origin_strictly_inside = false;
  /// min over facets of VertexOffsetBound: a lower bound, valid in floating point, on the distance
  /// from the origin to the union of the facets' vertex polytopes (see VertexOffsetBound). When it
  /// is > 0 the ball of this radius about the origin lies in the hull of the given points
  /// (docs/measures.md, "Certification").
  double certified_inradius = 0.0;
};

/// A lower bound on min over the vertices v of a facet of n̂·v (n̂ = normal/‖normal‖), computed in
/// double with every rounding error bounded and subtracted: with `vertices` the facet's vertex
/// coordinates (count × d, row-major) and `normal` (d values, any nonzero length), the result is ≤
/// the exact min_v (n·v)/‖n‖, which is ≤ the distance from the origin to conv(vertices) when
/// positive. This is the facet offset recomputed from the facet's own vertices, so that it does not
/// depend on the plane qhull fitted after merging (a vertex may lie below that plane by up to
/// qhull's max_outside).
double VertexOffsetBound(const double* normal, const double* vertices, int count, int dim);

/// Convex hull of the columns of `points` (d × N, d ≥ 2, N ≥ d + 1 affinely spanning R^d).
/// Throws graspq::InputError if the sizes are wrong or a coordinate is not finite, and
/// graspq::InternalError (with qhull's message and the input) if qhull fails, e.g. on flat input.
HullSummary ComputeHull(const Eigen::MatrixXd& points);

/// Indices (ascending) of the columns of `points` (d × N, affinely spanning R^d) that are vertices
/// of their convex hull. Points within qhull's rounding distance of a facet may be dropped. Throws
/// like ComputeHull.
std::vector<int> HullVertexIndices(const Eigen::MatrixXd& points);

/// A convex hull that grows by adding points one at a time (qhull's qh_addpoint), for the inner
/// polytope of the support-function Q_ε algorithm. Not copyable; movable. All members are safe to
/// use from one thread at a time; different objects are independent.
class IncrementalHull {
 public:
  /// Builds the hull of the columns of `initial_points` (d × N, affinely spanning R^d).
  /// Throws like ComputeHull.
  explicit IncrementalHull(const Eigen::MatrixXd& initial_points);
  ~IncrementalHull();
  IncrementalHull(IncrementalHull&&) noexcept;
  IncrementalHull& operator=(IncrementalHull&&) noexcept;
  IncrementalHull(const IncrementalHull&) = delete;
  IncrementalHull& operator=(const IncrementalHull&) = delete;

  /// Adds `point` (size d). Returns true if it was outside the hull and became a vertex; false if
  /// it was inside or within qhull's rounding distance of a facet (the hull is unchanged). Throws
  /// graspq::InternalError with qhull's message if qhull fails.
  bool AddPoint(const Eigen::VectorXd& point);

  /// The facet with the smallest offset (see HullSummary::nearest_facet). O(number of facets).
  Hyperplane NearestFacet() const;

  /// The facet with the smallest VertexOffsetBound, with `offset` set to that bound (the normal is
  /// qhull's): a rigorous lower bound on the distance from the origin to the hull's boundary when
  /// it is > 0 (docs/measures.md, "Certification"). O(number of facets × d²).
  Hyperplane CertifiedNearestFacet() const;

  /// Every current facet's hyperplane. O(number of facets).
  std::vector<Hyperplane> Facets() const;

  /// Calls visit(normal, offset) for every current facet (normal: d values, unit, outward; offset
  /// as in Hyperplane), without allocating.
  void VisitFacets(const std::function<void(const double* normal, double offset)>& visit) const;

  /// Calls visit(normal, offset) for the facets created since the previous call of VisitNewFacets
  /// or TakeNewFacets (see TakeNewFacets).
  void VisitNewFacets(const std::function<void(const double* normal, double offset)>& visit);

  /// Hyperplanes of the facets created since the previous call (or since construction): the facets
  /// qhull appended while adding points. A facet that qhull merged with an older one may be missed,
  /// so callers that need every facet (to certify a bound) use Facets() or NearestFacet().
  std::vector<Hyperplane> TakeNewFacets();

  /// Current counts, nearest facet and certified inradius (O(number of facets × d²)).
  HullSummary Summary() const;

  /// Current number of vertices (O(1)).
  int num_vertices() const;

  /// Current number of facets (O(1)).
  int num_facets() const;

  /// Dimension d.
  int dimension() const;

  /// Indices of the hull's vertices among the initial points (ascending); added points are numbered
  /// after them in the order they were added.
  std::vector<int> VertexIndices() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspq::quality
