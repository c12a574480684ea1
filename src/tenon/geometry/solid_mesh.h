#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tenon/geometry/shape.h"

namespace tenon::geometry {

// Why a triangle mesh does not bound a solid, or an empty string when it does. A solid's mesh has
// finite vertices, at least one triangle, no triangle that repeats a corner, and every edge shared
// by exactly two triangles that run along it in opposite directions (a closed surface whose
// triangles all turn the same way seen from outside). The reason names the defect, how many
// edges or vertices have it, and one of them by its coordinates.
std::string solid_mesh_problem(const TriangleMesh& mesh);

// The inside of a closed mesh, for the containment test the
// collision layer adds to FCL's surface test: a body wholly inside a mesh crosses none of its
// triangles. A point is inside when a ray from it along +x crosses the surface an odd number of
// times. A ray through an edge or a vertex is resolved as if the point were moved by an
// infinitesimal (epsilon, epsilon^2) in (y, z), with each edge evaluated the same way for both of
// its triangles, so no crossing is counted twice or missed. A grid over the (y, z) projection
// limits each query to the triangles above one cell.
class MeshInterior {
 public:
  // Throws Error of kind ErrorKind::kInput, naming the mesh's source and the defect, when the
  // mesh does not bound a solid.
  explicit MeshInterior(std::shared_ptr<const TriangleMesh> mesh);

  // True if p_M, in the mesh's frame, lies inside the solid (or on its surface).
  [[nodiscard]] bool contains(const Vec3& p_M) const;

  // One vertex of each connected piece of the surface, in the mesh's frame: a closed piece that
  // crosses no surface of another solid lies inside it exactly when this vertex does.
  [[nodiscard]] const std::vector<Vec3>& piece_points() const { return piece_points_; }

 private:
  void fill_grid();
  [[nodiscard]] bool ray_crosses(int triangle, const Vec3& p_M, bool& on_surface) const;
  [[nodiscard]] int cell_y(double y) const;
  [[nodiscard]] int cell_z(double z) const;

  std::shared_ptr<const TriangleMesh> mesh_;
  std::vector<Vec3> piece_points_;
  Aabb box_;
  int cells_y_ = 1;
  int cells_z_ = 1;
  double cells_per_m_y_ = 0.0;
  double cells_per_m_z_ = 0.0;
  std::vector<int> cell_start_;  // triangles of cell c: cell_triangles_[start[c], start[c+1])
  std::vector<int> cell_triangles_;
};

}  // namespace tenon::geometry
