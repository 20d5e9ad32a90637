#pragma once
// Internal, included only by the two CGAL translation units (cgal_backend.cc, cgal_boolean.cc): the
// CGAL types they share, the conversions between our TriangleMesh and CGAL::Surface_mesh, and the
// exception guard that turns whatever CGAL throws into a false return with a message.

#include <array>
#include <cstddef>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/iterator.h>

#include "graspq/objects/mesh.h"

namespace graspq::objects::internal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

/// Runs f() (returning bool); CGAL::Failure_exception (CGAL's assertions), std::bad_alloc and any
/// std::exception become a false return with "<what>: <message>" in *error (if error is not null).
template <typename F>
bool Guard(std::string* error, const char* what, F&& f) {
  try {
    return f();
  } catch (const CGAL::Failure_exception& e) {
    if (error) *error = std::string(what) + ": CGAL failure: " + e.what();
  } catch (const std::bad_alloc&) {
    if (error) *error = std::string(what) + ": out of memory";
  } catch (const std::exception& e) {
    if (error) *error = std::string(what) + ": " + e.what();
  }
  return false;
}

/// Builds a Surface_mesh from an indexed triangle mesh. False if the triangles do not form an
/// oriented 2-manifold polygon mesh (CGAL's is_polygon_soup_a_polygon_mesh).
inline bool ToSurfaceMesh(const TriangleMesh& in, Mesh* out) {
  std::vector<Point> points;
  points.reserve(in.vertices.size());
  for (const auto& v : in.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(in.triangles.size());
  for (const auto& t : in.triangles) {
    faces.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                     static_cast<std::size_t>(t[2])});
  }
  if (!PMP::is_polygon_soup_a_polygon_mesh(faces)) return false;
  PMP::polygon_soup_to_polygon_mesh(points, faces, *out);
  return true;
}

/// Copies a Surface_mesh (garbage collected or not) into an indexed triangle mesh. Faces that are
/// not triangles are skipped; returns how many were.
inline std::size_t FromSurfaceMesh(const Mesh& in, TriangleMesh* out) {
  out->vertices.clear();
  out->triangles.clear();
  std::vector<int> index(in.num_vertices() + in.number_of_removed_vertices(), -1);
  for (const auto v : in.vertices()) {
    index[v.idx()] = static_cast<int>(out->vertices.size());
    const Point& p = in.point(v);
    out->vertices.emplace_back(p.x(), p.y(), p.z());
  }
  std::size_t skipped = 0;
  for (const auto f : in.faces()) {
    Eigen::Vector3i tri;
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(in.halfedge(f), in)) {
      if (k < 3) tri[k] = index[v.idx()];
      ++k;
    }
    if (k == 3) {
      out->triangles.push_back(tri);
    } else {
      ++skipped;
    }
  }
  return skipped;
}

}  // namespace graspq::objects::internal
