#pragma once
// Mesh collision elements as inline MuJoCo meshes (<mesh vertex="..." face="...">).
#include <array>
#include <vector>

#include <Eigen/Core>

#include "graspq/kinematics/hand_model.h"

namespace graspq::simulation::internal {

/// Triangles of a mesh collision element in its own frame G [m].
struct InlineMesh {
  std::vector<Eigen::Vector3d> vertices;  ///< <mesh scale> applied.
  std::vector<std::array<int, 3>> faces;  ///< Counter-clockwise seen from outside, as in the file.
};

/// Reads `shape.mesh_file` (objects/mesh_io.h formats), applies the per-axis <mesh scale> (a
/// mirroring scale flips the winding back) and fan-triangulates polygons. Throws InputError naming
/// shape.source and the file if it cannot be read or has fewer than 4 points (MuJoCo needs a
/// solid).
InlineMesh ReadInlineMesh(const kinematics::CollisionShape& shape);

}  // namespace graspq::simulation::internal
