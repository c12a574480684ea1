#include "tenon/geometry/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <system_error>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/geometry/solid_mesh.h"

namespace tenon::geometry {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw Error("cannot load mesh '" + path + "': " + reason, ErrorKind::kInput);
}

// The mesh being read, with its vertices welded by position: files that store a vertex once per
// face (STL, or sub-meshes split by material) then share each edge between its two triangles, as
// the closedness check needs. Positions are compared exactly, as read.
class WeldedMesh {
 public:
  explicit WeldedMesh(double scale) : scale_(scale) {}

  int vertex(const aiVector3D& p_F) {
    const int next = static_cast<int>(mesh_.vertices.size());
    // NaN would break the map's ordering; such a vertex is kept apart, and refused later.
    if (!std::isnan(p_F.x) && !std::isnan(p_F.y) && !std::isnan(p_F.z)) {
      const std::array<float, 3> key{p_F.x + 0.0f, p_F.y + 0.0f, p_F.z + 0.0f};  // -0 joins +0
      const auto [found, added] = index_.try_emplace(key, next);
      if (!added) return found->second;
    }
    mesh_.vertices.emplace_back(scale_ * p_F.x, scale_ * p_F.y, scale_ * p_F.z);
    return next;
  }

  void triangle(int a, int b, int c) {
    // A corner given twice is a sliver of no area.
    if (a != b && b != c && c != a) mesh_.triangles.emplace_back(a, b, c);
  }

  TriangleMesh& mesh() { return mesh_; }
  bool bad_corner = false;  // a face referred to a vertex its sub-mesh does not have

 private:
  double scale_;
  std::map<std::array<float, 3>, int> index_;
  TriangleMesh mesh_;
};

// Appends the triangles of `node` and its children, with the node transforms applied, so files
// that place sub-meshes by transform come out as drawn.
void collect_triangles(const aiScene& scene, const aiNode& node, const aiMatrix4x4& X_FParent,
                       WeldedMesh& out) {
  const aiMatrix4x4 X_FNode = X_FParent * node.mTransformation;
  std::vector<int> welded;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& source = *scene.mMeshes[node.mMeshes[m]];
    if ((source.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;  // points, lines
    welded.resize(source.mNumVertices);
    for (unsigned v = 0; v < source.mNumVertices; ++v) {
      welded[v] = out.vertex(X_FNode * source.mVertices[v]);
    }
    for (unsigned f = 0; f < source.mNumFaces; ++f) {
      const aiFace& face = source.mFaces[f];
      if (face.mNumIndices != 3) continue;
      if (face.mIndices[0] >= source.mNumVertices || face.mIndices[1] >= source.mNumVertices ||
          face.mIndices[2] >= source.mNumVertices) {
        out.bad_corner = true;
        continue;
      }
      out.triangle(welded[face.mIndices[0]], welded[face.mIndices[1]], welded[face.mIndices[2]]);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    collect_triangles(scene, *node.mChildren[c], X_FNode, out);
  }
}

}  // namespace

std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path, double scale) {
  if (!std::isfinite(scale) || scale <= 0.0) {
    fail(path, "scale must be a positive number, got " + std::to_string(scale));
  }
  std::error_code error;
  if (!std::filesystem::exists(path, error)) fail(path, "no such file");
  // A folder or a device (reading /dev/zero would never end) is refused before the importer sees
  // it.
  if (!std::filesystem::is_regular_file(path, error)) {
    fail(path, "it is not a regular file (a folder or a device)");
  }

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    fail(path,
         std::string("the file cannot be read as a mesh (") + importer.GetErrorString() + ")");
  }

  WeldedMesh welded(scale);
  collect_triangles(*scene, *scene->mRootNode, aiMatrix4x4(), welded);
  auto mesh = std::make_shared<TriangleMesh>(std::move(welded.mesh()));
  mesh->source = path;
  if (welded.bad_corner) fail(path, "a face refers to a vertex the file does not have");
  if (mesh->triangles.empty()) fail(path, "the file holds no triangles");
  // The collision layer treats a mesh as the solid it encloses; a surface that encloses nothing
  // would silently let bodies pass through.
  if (const std::string problem = solid_mesh_problem(*mesh); !problem.empty()) fail(path, problem);
  return mesh;
}

}  // namespace tenon::geometry
