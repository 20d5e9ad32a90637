// The second CGAL translation unit: Boolean union by corefinement (used to attach the mug's handle).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/iterator.h>

#include "cgal_backend.h"

namespace graspq::objects::internal {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

bool ToMesh(const TriangleMesh& in, Mesh* out) {
  std::vector<Point> points;
  for (const auto& v : in.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::array<std::size_t, 3>> faces;
  for (const auto& t : in.triangles) {
    faces.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                     static_cast<std::size_t>(t[2])});
  }
  if (!PMP::is_polygon_soup_a_polygon_mesh(faces)) return false;
  PMP::polygon_soup_to_polygon_mesh(points, faces, *out);
  return true;
}
}  // namespace

bool CgalUnion(const TriangleMesh& a, const TriangleMesh& b, TriangleMesh* out, std::string* error) {
  try {
    Mesh ma, mb, result;
    if (!ToMesh(a, &ma) || !ToMesh(b, &mb)) {
      *error = "union: an operand is not a 2-manifold oriented mesh";
      return false;
    }
    if (!PMP::corefine_and_compute_union(ma, mb, result)) {
      *error = "union: CGAL corefinement failed";
      return false;
    }
    result.collect_garbage();
    out->vertices.clear();
    out->triangles.clear();
    std::vector<int> index(result.num_vertices(), -1);
    for (const auto v : result.vertices()) {
      index[v.idx()] = static_cast<int>(out->vertices.size());
      const Point& p = result.point(v);
      out->vertices.emplace_back(p.x(), p.y(), p.z());
    }
    for (const auto f : result.faces()) {
      Eigen::Vector3i tri;
      int k = 0;
      for (const auto v : CGAL::vertices_around_face(result.halfedge(f), result)) {
        if (k < 3) tri[k] = index[v.idx()];
        ++k;
      }
      if (k != 3) {
        *error = "union: result has a non-triangular face";
        return false;
      }
      out->triangles.push_back(tri);
    }
    return true;
  } catch (const std::exception& e) {
    *error = std::string("union: ") + e.what();
  }
  return false;
}

}  // namespace graspq::objects::internal
