#pragma once

#include <memory>
#include <string>

#include "tenon/geometry/shape.h"

namespace tenon::geometry {

// Reads a triangle mesh from a file assimp understands (STL, OBJ, ...): faces are triangulated,
// node transforms applied, and every vertex multiplied by `scale` (0.001 for a file drawn in
// millimetres). Triangles that repeat a corner once identical vertices are joined are dropped.
// Throws tenon::Error of kind ErrorKind::kInput naming the file and the reason when the file
// cannot be read, the scale is not positive, the file holds no triangles, or the mesh does not
// bound a solid (see solid_mesh_problem: open, non-manifold, inconsistently oriented, or with a
// vertex that is not finite, also after scaling).
std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path, double scale = 1.0);

}  // namespace tenon::geometry
