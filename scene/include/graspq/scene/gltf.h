#pragma once
/// \file
/// Serialises a scene (scene.h) as glTF 2.0 binary (.glb) with tinygltf (Debian libtinygltf-dev).
///
/// Layout: one glTF scene per scene::View (default scene 0). Each glTF scene has one root node
/// "graspq world (z-up)" whose rotation (-90° about x) maps graspq's z-up world W into glTF's +Y-up
/// frame: (x, y, z)_W ↦ (x, z, −y)_glTF. Below it every node keeps its pose in W (or in its parent),
/// so the numbers in the extras (in W) match the node translations. Node names are link names for
/// links. Units: metres. Positions and normals are float32; indices uint32; every POSITION accessor
/// has min/max.

#include <string>

#include "graspq/scene/scene.h"

namespace graspq::scene {

/// The rotation of the glTF root node: W (z up) → glTF (y up).
Eigen::Matrix3d GltfFromWorld();

/// The .glb bytes of `scene`. Throws InputError if the scene has no view or refers to a missing mesh,
/// material or node.
std::string WriteGlb(const Scene& scene);

}  // namespace graspq::scene
