#include "mjcf_mesh.h"

#include "graspq/common/error.h"
#include "graspq/objects/mesh_io.h"

namespace graspq::simulation::internal {

InlineMesh ReadInlineMesh(const kinematics::CollisionShape& shape) {
  GRASPQ_DEMAND(shape.type == kinematics::ShapeType::kMesh);
  objects::PolygonSoup soup;
  try {
    soup = objects::ReadPolygonSoup(shape.mesh_file);
  } catch (const InputError& e) {
    GRASPQ_THROW_UNLESS(false, shape.source, " <mesh filename='", shape.mesh_uri, "'>: ", e.what());
  }
  GRASPQ_THROW_UNLESS(soup.points.size() >= 4, shape.source, " <mesh filename='", shape.mesh_uri,
                      "'> (", shape.mesh_file, "): ", soup.points.size(),
                      " points; a MuJoCo mesh needs at least 4 points spanning a volume");
  InlineMesh mesh;
  mesh.vertices.reserve(soup.points.size());
  for (const Eigen::Vector3d& p : soup.points)
    mesh.vertices.push_back(p.cwiseProduct(shape.mesh_scale));
  const bool mirrored = shape.mesh_scale.prod() < 0.0;
  for (const std::vector<int>& poly : soup.polygons) {
    for (size_t k = 1; k + 1 < poly.size(); ++k) {
      std::array<int, 3> f{poly[0], poly[k], poly[k + 1]};
      if (mirrored) std::swap(f[1], f[2]);
      mesh.faces.push_back(f);
    }
  }
  return mesh;
}

}  // namespace graspq::simulation::internal
