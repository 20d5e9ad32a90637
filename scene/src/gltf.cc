// glTF 2.0 binary writer: the only translation unit that includes tinygltf.
#include "graspq/scene/gltf.h"

#include <cstring>
#include <sstream>

#include <tiny_gltf.h>

#include "graspq/common/error.h"

namespace graspq::scene {
namespace {

tinygltf::Value ToValue(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::boolean:
      return tinygltf::Value(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: {
      const double d = j.get<double>();
      if (d >= -2147483648.0 && d <= 2147483647.0) return tinygltf::Value(j.get<int>());
      return tinygltf::Value(d);
    }
    case nlohmann::json::value_t::number_float:
      return tinygltf::Value(j.get<double>());
    case nlohmann::json::value_t::string:
      return tinygltf::Value(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      tinygltf::Value::Array a;
      for (const auto& e : j) a.push_back(ToValue(e));
      return tinygltf::Value(std::move(a));
    }
    case nlohmann::json::value_t::object: {
      tinygltf::Value::Object o;
      for (const auto& [k, v] : j.items()) o[k] = ToValue(v);
      return tinygltf::Value(std::move(o));
    }
    default:
      return tinygltf::Value();  // null (and discarded): written as JSON null
  }
}

/// Appends raw bytes to the single buffer (4-byte aligned) and returns a new bufferView.
int AddView(tinygltf::Model* model, const void* data, std::size_t bytes, int target) {
  auto& buffer = model->buffers[0].data;
  while (buffer.size() % 4 != 0) buffer.push_back(0);
  const std::size_t offset = buffer.size();
  buffer.resize(offset + bytes);
  if (bytes > 0) std::memcpy(buffer.data() + offset, data, bytes);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = bytes;
  view.target = target;
  model->bufferViews.push_back(view);
  return static_cast<int>(model->bufferViews.size()) - 1;
}

int AddVec3Accessor(tinygltf::Model* model, const std::vector<Eigen::Vector3f>& v, bool with_bounds) {
  std::vector<float> flat;
  flat.reserve(3 * v.size());
  for (const auto& p : v) flat.insert(flat.end(), {p.x(), p.y(), p.z()});
  tinygltf::Accessor a;
  a.bufferView = AddView(model, flat.data(), flat.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_VEC3;
  a.count = v.size();
  if (with_bounds && !v.empty()) {
    Eigen::Vector3f lo = v[0], hi = v[0];
    for (const auto& p : v) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    a.minValues = {lo.x(), lo.y(), lo.z()};
    a.maxValues = {hi.x(), hi.y(), hi.z()};
  }
  model->accessors.push_back(a);
  return static_cast<int>(model->accessors.size()) - 1;
}

int AddIndexAccessor(tinygltf::Model* model, const std::vector<std::uint32_t>& indices) {
  tinygltf::Accessor a;
  a.bufferView = AddView(model, indices.data(), indices.size() * sizeof(std::uint32_t),
                         TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = indices.size();
  model->accessors.push_back(a);
  return static_cast<int>(model->accessors.size()) - 1;
}

std::vector<double> Translation(const Eigen::Isometry3d& X) {
  return {X.translation().x(), X.translation().y(), X.translation().z()};
}
std::vector<double> Rotation(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  return {q.x(), q.y(), q.z(), q.w()};  // glTF order: x, y, z, w
}

void CheckScene(const Scene& scene) {
  GRASPQ_THROW_UNLESS(!scene.views.empty(), "glTF: the scene has no view");
  const auto n_nodes = static_cast<int>(scene.nodes.size());
  for (const auto& m : scene.meshes) {
    GRASPQ_THROW_UNLESS(m.material < static_cast<int>(scene.materials.size()), "glTF: mesh '", m.name,
                        "' refers to material ", m.material, " of ", scene.materials.size());
    GRASPQ_THROW_UNLESS(m.normals.empty() || m.normals.size() == m.positions.size(), "glTF: mesh '", m.name,
                        "' has ", m.normals.size(), " normals for ", m.positions.size(), " positions");
    for (const auto i : m.indices) {
      GRASPQ_THROW_UNLESS(i < m.positions.size(), "glTF: mesh '", m.name, "' index ", i, " out of range");
    }
  }
  for (const auto& n : scene.nodes) {
    GRASPQ_THROW_UNLESS(n.mesh < static_cast<int>(scene.meshes.size()), "glTF: node '", n.name, "' refers to mesh ",
                        n.mesh);
    for (const int c : n.children) GRASPQ_THROW_UNLESS(c >= 0 && c < n_nodes, "glTF: node '", n.name, "' child ", c);
  }
  for (const auto& v : scene.views) {
    for (const int r : v.roots) GRASPQ_THROW_UNLESS(r >= 0 && r < n_nodes, "glTF: view '", v.name, "' root ", r);
  }
}

}  // namespace

Eigen::Matrix3d GltfFromWorld() {
  return Eigen::AngleAxisd(-3.14159265358979323846 / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

std::string WriteGlb(const Scene& scene) {
  CheckScene(scene);
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "graspq";
  model.asset.extras = ToValue(scene.extras);
  model.buffers.resize(1);

  for (const auto& m : scene.materials) {
    tinygltf::Material mat;
    mat.name = m.name;
    mat.pbrMetallicRoughness.baseColorFactor = {m.rgba[0], m.rgba[1], m.rgba[2], m.rgba[3]};
    mat.pbrMetallicRoughness.metallicFactor = m.metallic;
    mat.pbrMetallicRoughness.roughnessFactor = m.roughness;
    mat.alphaMode = m.rgba[3] < 1.0 ? "BLEND" : "OPAQUE";
    mat.doubleSided = m.double_sided;
    model.materials.push_back(mat);
  }
  // A mesh without triangles or segments would be an invalid glTF primitive: such meshes map to -1.
  std::vector<int> mesh_index(scene.meshes.size(), -1);
  for (std::size_t k = 0; k < scene.meshes.size(); ++k) {
    const Mesh& m = scene.meshes[k];
    if (m.indices.empty()) continue;
    tinygltf::Primitive p;
    p.attributes["POSITION"] = AddVec3Accessor(&model, m.positions, true);
    if (!m.normals.empty()) p.attributes["NORMAL"] = AddVec3Accessor(&model, m.normals, false);
    p.indices = AddIndexAccessor(&model, m.indices);
    p.material = m.material;
    p.mode = m.topology == Topology::kLines ? TINYGLTF_MODE_LINE : TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh mesh;
    mesh.name = m.name;
    mesh.primitives.push_back(p);
    model.meshes.push_back(mesh);
    mesh_index[k] = static_cast<int>(model.meshes.size()) - 1;
  }
  while (model.buffers[0].data.size() % 4 != 0) model.buffers[0].data.push_back(0);

  for (const auto& n : scene.nodes) {
    tinygltf::Node node;
    node.name = n.name;
    if (!n.X_PN.translation().isZero(0)) node.translation = Translation(n.X_PN);
    if (!n.X_PN.linear().isIdentity(0)) node.rotation = Rotation(n.X_PN.linear());
    node.mesh = n.mesh >= 0 ? mesh_index[static_cast<std::size_t>(n.mesh)] : -1;
    node.children = n.children;
    if (!n.extras.empty()) node.extras = ToValue(n.extras);
    model.nodes.push_back(node);
  }
  // glTF requires every node to have at most one parent: a view's roots become children of that view's
  // own world node (each scene node object belongs to one view only; BuildGraspScene makes them so).
  for (const auto& v : scene.views) {
    tinygltf::Node world;
    world.name = "graspq world (z-up)";
    world.rotation = Rotation(GltfFromWorld());
    world.children = v.roots;
    world.extras = ToValue({{"graspq_kind", "world"}, {"conversion", "(x, y, z)_W -> (x, z, -y)_glTF"}});
    model.nodes.push_back(world);
    tinygltf::Scene s;
    s.name = v.name;
    s.nodes = {static_cast<int>(model.nodes.size()) - 1};
    s.extras = ToValue(v.extras);
    model.scenes.push_back(s);
  }
  model.defaultScene = 0;

  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  GRASPQ_THROW_UNLESS(writer.WriteGltfSceneToStream(&model, out, false, true), "glTF: tinygltf failed to write");
  return out.str();
}

}  // namespace graspq::scene
