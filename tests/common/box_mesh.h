#pragma once

// A box as a triangle mesh, for tests that compare meshes with the primitives they describe.

#include <memory>

#include "tenon/geometry/mesh.h"

namespace tenon::testing {

// An axis-aligned box centred on the origin as 12 triangles, counter-clockwise seen from outside
// unless `inside_out`.
inline std::shared_ptr<const geometry::TriangleMesh> box_mesh(const Vec3& size,
                                                              bool inside_out = false) {
  auto mesh = std::make_shared<geometry::TriangleMesh>();
  for (int i = 0; i < 8; ++i) {
    mesh->vertices.emplace_back((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                                (i & 4 ? 0.5 : -0.5) * size.z());
  }
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) {
    mesh->triangles.emplace_back(f[0], inside_out ? f[2] : f[1], inside_out ? f[1] : f[2]);
  }
  mesh->source = "box mesh";
  return mesh;
}

}  // namespace tenon::testing
