#pragma once
/// \file
/// A small, library-neutral scene graph: what graspq::scene builds from hands, objects and grasps and
/// what the glTF writer (gltf.h) serialises. Plain values, no GUI, no third-party types.
///
/// Frames and units: every node pose is given in graspq's world frame W (z up) or in its parent node's
/// frame, metres. The glTF writer adds one root node per glTF scene that rotates W into glTF's +Y-up
/// frame (docs/formats/scene.md).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace graspq::scene {

/// A PBR material (glTF metallic-roughness). Colours are linear RGBA in [0, 1].
struct Material {
  std::string name;
  Eigen::Vector4d rgba = {0.8, 0.8, 0.8, 1.0};  ///< baseColorFactor; alpha < 1 means blended.
  double metallic = 0.0;
  double roughness = 0.7;
  bool double_sided = false;
};

/// How a mesh's indices are read.
enum class Topology {
  kTriangles,  ///< index triples, counter-clockwise from outside
  kLines,      ///< index pairs (line segments)
};

/// Geometry of one primitive in its node's frame [m].
struct Mesh {
  std::string name;
  Topology topology = Topology::kTriangles;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;  ///< Per vertex (triangles only; empty for lines).
  std::vector<std::uint32_t> indices;
  int material = -1;                     ///< Index into Scene::materials.
};

/// A node: a name, a pose in its parent's frame, optionally a mesh, children and free-form extras.
struct Node {
  std::string name;
  Eigen::Isometry3d X_PN = Eigen::Isometry3d::Identity();  ///< Pose in the parent node (or W for roots).
  int mesh = -1;                   ///< Index into Scene::meshes, -1 for none.
  std::vector<int> children;       ///< Indices into Scene::nodes.
  nlohmann::json extras = nlohmann::json::object();  ///< Written as glTF node extras.
};

/// One selectable view (a grasp): its root nodes, in W.
struct View {
  std::string name;
  std::vector<int> roots;  ///< Indices into Scene::nodes.
  nlohmann::json extras = nlohmann::json::object();  ///< Written as glTF scene extras.
};

/// The whole scene: shared meshes and materials, nodes, and one View per grasp.
struct Scene {
  std::vector<Material> materials;
  std::vector<Mesh> meshes;
  std::vector<Node> nodes;
  std::vector<View> views;
  nlohmann::json extras = nlohmann::json::object();  ///< Written as glTF asset extras.

  /// Appends and returns the index.
  int AddMaterial(Material m);
  int AddMesh(Mesh m);
  int AddNode(Node n);
};

}  // namespace graspq::scene
