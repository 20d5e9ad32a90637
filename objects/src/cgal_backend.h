#pragma once
// Internal: the small interface in front of CGAL. Only cgal_backend.cc (I/O, polygon triangulation,
// degeneracy removal, self-intersection test) and cgal_boolean.cc (union for the mug) include CGAL.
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

}  // namespace graspq::objects::internal
