#pragma once
// Internal: the small interface in front of CGAL. Only cgal_backend.cc (I/O, polygon triangulation,
// degeneracy removal, self-intersection test), cgal_boolean.cc (union for the mug) and cgal_repair.cc
// (hole filling, alpha wrapping, Hausdorff distances) include CGAL.
// Every function catches CGAL and standard exceptions and reports failure as data; none throws.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "graspq/objects/mesh.h"
#include "graspq/objects/mesh_io.h"

namespace graspq::objects::internal {

/// Reads points and polygons with CGAL::IO (no scaling, no validation beyond what CGAL does).
/// Returns false and sets *error on failure.
bool CgalReadPolygonSoup(const std::string& path, MeshFormat format, PolygonSoup* soup,
                         std::string* error);

/// Triangulates one polygon given by its corner positions (minimal-area triangulation of the
/// closed polyline, CGAL::Polygon_mesh_processing::triangulate_hole_polyline). Triangles index
/// `corners`. Returns false if CGAL found no triangulation.
bool CgalTriangulatePolygon(const std::vector<Eigen::Vector3d>& corners,
                            std::vector<std::array<int, 3>>* triangles);

/// Removes zero-area faces of an oriented 2-manifold triangle mesh with
/// CGAL::Polygon_mesh_processing::remove_degenerate_faces (edge collapses and flips that keep the
/// surface closed). Returns false (mesh unchanged) if the mesh is not a valid halfedge mesh or
/// CGAL could not remove them all.
bool CgalRemoveDegenerateFaces(TriangleMesh* mesh, std::string* error);

/// Number of pairs of intersecting faces (sharing only an edge or vertex does not count), counting
/// stops at `limit`. The mesh must be an oriented 2-manifold. Returns false on CGAL failure.
bool CgalCountSelfIntersections(const TriangleMesh& mesh, std::size_t limit, std::size_t* count,
                                std::string* error);

/// Boolean union of two closed, outward, non-self-intersecting meshes (corefinement).
bool CgalUnion(const TriangleMesh& a, const TriangleMesh& b, TriangleMesh* out, std::string* error);

/// What CgalFillHoles did.
struct HoleFillResult {
  std::size_t filled = 0;       ///< holes closed
  std::size_t unfaired = 0;     ///< of those, holes whose fairing failed (triangulated and refined only)
  std::size_t added_faces = 0;  ///< faces added
  std::size_t too_large = 0;    ///< holes left open because they have more than max_edges boundary edges
};

/// Fills every hole (boundary cycle) of at most `max_edges` edges of an oriented 2-manifold triangle
/// mesh with CGAL::Polygon_mesh_processing::triangulate_refine_and_fair_hole (minimal-area
/// triangulation of the boundary, refined to the density around it, faired to tangent continuity).
/// Returns false (mesh unchanged) on CGAL failure or if the mesh is not an oriented 2-manifold.
bool CgalFillHoles(TriangleMesh* mesh, int max_edges, HoleFillResult* result, std::string* error);

/// Outcome of CgalAlphaWrap.
enum class WrapStatus { kOk, kNothingToWrap, kTimeBudget, kSizeBudget, kFailed };

/// 3D alpha wrapping (CGAL::alpha_wrap_3, Portaneri et al., "Alpha Wrapping with an Offset", ACM ToG
/// 41(4), 2022) of the triangles of `input` taken as a soup (orientation, manifoldness, duplicates
/// irrelevant; degenerate triangles ignored): a watertight, 2-manifold, self-intersection-free,
/// outward-oriented surface at distance `offset` outside the input. Stops with kTimeBudget after
/// `max_seconds` or kSizeBudget after `max_vertices` Delaunay vertices (the proxy is then
/// discarded). *error explains anything but kOk.
WrapStatus CgalAlphaWrap(const TriangleMesh& input, double alpha, double offset, double max_seconds,
                         int max_vertices, TriangleMesh* proxy, std::string* error);

/// One-sided Hausdorff distances between two triangle sets taken as soups, approximated as in
/// CGAL::Polygon_mesh_processing::approximate_Hausdorff_distance: the vertices and `samples` points
/// drawn uniformly on the faces of one side (PMP::sample_triangle_soup, fixed seed) and the exact
/// distance of each to the other side's triangles (AABB tree); the maximum. [same unit as input]
/// False on CGAL failure or if a side has no non-degenerate triangle.
bool CgalHausdorff(const TriangleMesh& a, const TriangleMesh& b, int samples, double* a_to_b,
                   double* b_to_a, std::string* error);

}  // namespace graspq::objects::internal
