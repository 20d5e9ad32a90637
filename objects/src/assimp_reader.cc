// Assimp behind one small function: COLLADA (.dae) meshes of robot descriptions.
#include "assimp_reader.h"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <exception>

namespace graspq::objects::internal {
namespace {

void AppendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, PolygonSoup* soup) {
  const aiMatrix4x4 X = parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    const int base = static_cast<int>(soup->points.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = X * mesh.mVertices[v];
      soup->points.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices < 3) continue;  // points and lines carry no surface
      std::vector<int> ids;
      ids.reserve(face.mNumIndices);
      for (unsigned i = 0; i < face.mNumIndices; ++i) ids.push_back(base + static_cast<int>(face.mIndices[i]));
      soup->polygons.push_back(std::move(ids));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) AppendNode(scene, *node.mChildren[c], X, soup);
}

}  // namespace

bool AssimpReadPolygonSoup(const std::string& path, PolygonSoup* soup, std::string* error) {
  try {
    Assimp::Importer importer;
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
    // Points and lines are dropped: a collision mesh needs faces.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const aiScene* scene =
        importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_JoinIdenticalVertices);
    if (scene == nullptr || scene->mRootNode == nullptr) {
      if (error) *error = std::string("Assimp: ") + importer.GetErrorString();
      return false;
    }
    soup->points.clear();
    soup->polygons.clear();
    AppendNode(*scene, *scene->mRootNode, aiMatrix4x4(), soup);
    return true;  // the importer owns and frees the scene
  } catch (const std::exception& e) {
    if (error) *error = std::string("Assimp: ") + e.what();
    return false;
  }
}

}  // namespace graspq::objects::internal
