#pragma once

#include <memory>

#include "tenon/geometry/shape.h"

namespace tenon::geometry {

// The convex hull of a mesh's vertices as a closed triangle mesh (Debian's qhull): its vertices
// are the input vertices on the hull, exactly as given; its triangles run counter-clockwise seen
// from outside, coplanar facets merged and then split into fans. The collision layer solves it as
// a convex polytope (up to 5000 triangles), which is much faster than the mesh's triangles and
// never smaller than the mesh. Throws an Error of kind ErrorKind::kInput naming the mesh when its
// vertices do not span a solid (fewer than four, or all in one plane).
std::shared_ptr<const TriangleMesh> convex_hull(const TriangleMesh& mesh);

}  // namespace tenon::geometry
