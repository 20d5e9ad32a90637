#pragma once
// The one door to Assimp (Debian's libassimp): formats CGAL does not read (COLLADA .dae).
#include <string>

#include "graspq/objects/mesh.h"

namespace graspq::objects::internal {

/// Reads every triangle of every mesh of the scene in `path`, node transforms applied (COLLADA
/// <unit meter> included; <up_axis> ignored: ROS meshes are Z-up whatever the file says, as in MoveIt's
/// geometric_shapes). Returns false with a message in *error on failure; never throws for bad files.
bool AssimpReadPolygonSoup(const std::string& path, PolygonSoup* soup, std::string* error);

}  // namespace graspq::objects::internal
