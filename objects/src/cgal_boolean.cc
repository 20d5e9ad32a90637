// The second CGAL translation unit: Boolean union by corefinement (used to attach the mug's handle).
#include <CGAL/Polygon_mesh_processing/corefinement.h>

#include "cgal_backend.h"
#include "cgal_surface_mesh.h"

namespace graspq::objects::internal {

bool CgalUnion(const TriangleMesh& a, const TriangleMesh& b, TriangleMesh* out, std::string* error) {
  return Guard(error, "union", [&]() {
    Mesh ma, mb, result;
    if (!ToSurfaceMesh(a, &ma) || !ToSurfaceMesh(b, &mb)) {
      *error = "union: an operand is not a 2-manifold oriented mesh";
      return false;
    }
    if (!PMP::corefine_and_compute_union(ma, mb, result)) {
      *error = "union: CGAL corefinement failed";
      return false;
    }
    result.collect_garbage();
    if (FromSurfaceMesh(result, out) != 0) {
      *error = "union: result has a non-triangular face";
      return false;
    }
    return true;
  });
}

}  // namespace graspq::objects::internal
