#include "tenon/geometry/mesh.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <filesystem>
#include <system_error>

#include "tenon/core/error.h"

namespace tenon::geometry {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw Error("cannot load mesh '" + path + "': " + reason, ErrorKind::kInput);
}

// Appends the triangles of `node` and its children, with the node transforms applied, so files
// that place sub-meshes by transform come out as drawn.
void collect_triangles(const aiScene& scene, const aiNode& node, const aiMatrix4x4& X_FParent,
                       double scale, TriangleMesh& mesh) {
  const aiMatrix4x4 X_FNode = X_FParent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& source = *scene.mMeshes[node.mMeshes[m]];
    if ((source.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;  // points, lines
    const int first_vertex = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < source.mNumVertices; ++v) {
      const aiVector3D p = X_FNode * source.mVertices[v];
      mesh.vertices.emplace_back(scale * p.x, scale * p.y, scale * p.z);
    }
    for (unsigned f = 0; f < source.mNumFaces; ++f) {
      const aiFace& face = source.mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.emplace_back(first_vertex + static_cast<int>(face.mIndices[0]),
                                  first_vertex + static_cast<int>(face.mIndices[1]),
                                  first_vertex + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    collect_triangles(scene, *node.mChildren[c], X_FNode, scale, mesh);
  }
}

}  // namespace

std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path, double scale) {
  if (!std::isfinite(scale) || scale <= 0.0) {
    fail(path, "scale must be a positive number, got " + std::to_string(scale));
  }
  std::error_code error;
  if (!std::filesystem::exists(path, error)) fail(path, "no such file");
  if (std::filesystem::is_directory(path, error)) fail(path, "it is a directory, not a file");

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    fail(path, std::string("the file cannot be read as a mesh (") + importer.GetErrorString() +
                   ")");
  }

  auto mesh = std::make_shared<TriangleMesh>();
  mesh->source = path;
  collect_triangles(*scene, *scene->mRootNode, aiMatrix4x4(), scale, *mesh);
  if (mesh->triangles.empty()) fail(path, "the file holds no triangles");
  return mesh;
}

}  // namespace tenon::geometry
