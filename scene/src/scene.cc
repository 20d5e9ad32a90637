#include "graspq/scene/scene.h"

namespace graspq::scene {

int Scene::AddMaterial(Material m) {
  materials.push_back(std::move(m));
  return static_cast<int>(materials.size()) - 1;
}
int Scene::AddMesh(Mesh m) {
  meshes.push_back(std::move(m));
  return static_cast<int>(meshes.size()) - 1;
}
int Scene::AddNode(Node n) {
  nodes.push_back(std::move(n));
  return static_cast<int>(nodes.size()) - 1;
}

}  // namespace graspq::scene
