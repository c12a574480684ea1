#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "tenon/geometry/shape.h"

namespace tenon::geometry {

// Where a ray meets a mesh: the distance along the (unit) direction, the triangle and its
// outward unit normal.
struct RayHit {
  double distance = 0.0;
  int triangle = -1;
  Vec3 normal_M = Vec3::Zero();
};

// Ray queries on a closed triangle mesh, in the mesh's frame M, over a bounding-volume hierarchy
// of its triangles built once. Normals point out of the solid whichever way round the file lists
// the triangles (a mesh turned inside out as a whole encloses the same solid). Immutable after
// construction, safe to share between threads.
class MeshRayCaster {
 public:
  explicit MeshRayCaster(std::shared_ptr<const TriangleMesh> mesh);

  // The nearest hit of the ray origin + t * direction with t in (min_distance, max_distance],
  // skipping the triangle `ignore` (the one a ray starts on), or nothing.
  [[nodiscard]] std::optional<RayHit> first_hit(const Vec3& origin_M, const Vec3& direction_M,
                                                double min_distance = 0.0,
                                                double max_distance = 1e300, int ignore = -1) const;

  [[nodiscard]] const TriangleMesh& mesh() const { return *mesh_; }
  [[nodiscard]] const Vec3& outward_normal(int triangle) const { return normals_[triangle]; }

 private:
  struct Node {
    Aabb box;
    int first = 0;   // a leaf's triangles are order_[first, first + count); an inner node's
    int count = 0;   // count is 0, first its left child
    int right = -1;  // an inner node's right child
  };
  int build(int first, int count);
  void intersect_node(int node, const Vec3& origin, const Vec3& direction, const Vec3& inverse,
                      int ignore, double min_distance, std::optional<RayHit>& best) const;

  std::shared_ptr<const TriangleMesh> mesh_;
  std::vector<Vec3> normals_;
  std::vector<Aabb> triangle_boxes_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

// Ray-triangle intersection (Moller-Trumbore): the distance t > min_distance along `direction`
// at which the ray meets the triangle (a, b, c), edges and corners included, or nothing.
std::optional<double> ray_triangle_distance(const Vec3& origin, const Vec3& direction,
                                            const Vec3& a, const Vec3& b, const Vec3& c,
                                            double min_distance = 0.0);

// A point sampled on a mesh triangle.
struct SurfaceSample {
  Vec3 p_M = Vec3::Zero();
  int triangle = -1;
};

// The longest edge of any triangle of the mesh (m): the length sample_surface() cuts most finely.
double longest_triangle_edge(const TriangleMesh& mesh);

// How many points sample_surface() puts on the mesh, in double so that no step is too fine to
// count: n^2 per triangle for n = ceil(longest edge / step).
double surface_sample_count(const TriangleMesh& mesh, double step);

// Points on every triangle at most about `step` apart: each triangle is cut into n^2 similar
// triangles (n as above) and sampled at their centroids, so no point lies on an edge. In triangle
// order, deterministic.
std::vector<SurfaceSample> sample_surface(const TriangleMesh& mesh, double step);

}  // namespace tenon::geometry
