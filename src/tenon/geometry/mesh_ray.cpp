#include "tenon/geometry/mesh_ray.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tenon/core/error.h"

namespace tenon::geometry {
namespace {

constexpr int kLeafTriangles = 4;

struct Corners {
  Vec3 a, b, c;
};

Corners corners(const TriangleMesh& mesh, int triangle) {
  const Eigen::Vector3i& t = mesh.triangles[static_cast<std::size_t>(triangle)];
  return {mesh.vertices[static_cast<std::size_t>(t[0])],
          mesh.vertices[static_cast<std::size_t>(t[1])],
          mesh.vertices[static_cast<std::size_t>(t[2])]};
}

// Six times the signed volume the triangles enclose: positive when they turn counter-clockwise
// seen from outside.
double signed_volume_6(const TriangleMesh& mesh) {
  double volume = 0.0;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const Corners v = corners(mesh, t);
    volume += v.a.dot(v.b.cross(v.c));
  }
  return volume;
}

// Whether the ray can meet the box within (min_distance, max_distance).
bool ray_meets_box(const Aabb& box, const Vec3& origin, const Vec3& inverse, double min_distance,
                   double max_distance) {
  double near = min_distance, far = max_distance;
  for (int axis = 0; axis < 3; ++axis) {
    double t0 = (box.min[axis] - origin[axis]) * inverse[axis];
    double t1 = (box.max[axis] - origin[axis]) * inverse[axis];
    if (std::isnan(t0) || std::isnan(t1)) continue;  // along the slab's face: no bound from it
    if (t0 > t1) std::swap(t0, t1);
    near = std::max(near, t0);
    far = std::min(far, t1);
    if (near > far) return false;
  }
  return true;
}

double longest_edge(const Corners& v) {
  return std::max({(v.b - v.a).norm(), (v.c - v.b).norm(), (v.a - v.c).norm()});
}

int subdivisions(const Corners& v, double step) {
  const double longest = longest_edge(v);
  return checked_sample_count(std::ceil(longest / step), longest, step, kMaxSamplesPerAxis,
                              "grasp_step (m), points along a mesh triangle");
}

}  // namespace

std::optional<double> ray_triangle_distance(const Vec3& origin, const Vec3& direction,
                                            const Vec3& a, const Vec3& b, const Vec3& c,
                                            double min_distance) {
  const Vec3 ab = b - a, ac = c - a;
  const Vec3 p = direction.cross(ac);
  const double determinant = ab.dot(p);
  if (determinant == 0.0) return std::nullopt;  // the ray runs parallel to the triangle
  const double inverse = 1.0 / determinant;
  const Vec3 s = origin - a;
  const double u = s.dot(p) * inverse;
  if (u < 0.0 || u > 1.0) return std::nullopt;
  const Vec3 q = s.cross(ab);
  const double v = direction.dot(q) * inverse;
  if (v < 0.0 || u + v > 1.0) return std::nullopt;
  const double t = ac.dot(q) * inverse;
  if (!(t > min_distance)) return std::nullopt;
  return t;
}

MeshRayCaster::MeshRayCaster(std::shared_ptr<const TriangleMesh> mesh) : mesh_(std::move(mesh)) {
  const int count = static_cast<int>(mesh_->triangles.size());
  if (count == 0) throw Error("ray casting: mesh '" + mesh_->source + "' has no triangles");
  const double orientation = signed_volume_6(*mesh_) < 0.0 ? -1.0 : 1.0;
  normals_.reserve(static_cast<std::size_t>(count));
  triangle_boxes_.resize(static_cast<std::size_t>(count));
  for (int t = 0; t < count; ++t) {
    const Corners v = corners(*mesh_, t);
    normals_.push_back(orientation * (v.b - v.a).cross(v.c - v.a).normalized());
    for (const Vec3& corner : {v.a, v.b, v.c}) triangle_boxes_[t].extend(corner);
  }
  order_.resize(static_cast<std::size_t>(count));
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * static_cast<std::size_t>(count) / kLeafTriangles + 1);
  build(0, count);
}

// Splits order_[first, first + count) at the median centroid along its box's longest axis.
int MeshRayCaster::build(int first, int count) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Aabb box;
  for (int i = first; i < first + count; ++i) box.extend(triangle_boxes_[order_[i]]);
  nodes_[index].box = box;
  if (count <= kLeafTriangles) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  (box.max - box.min).maxCoeff(&axis);
  const auto centre = [&](int t) {
    return triangle_boxes_[t].min[axis] + triangle_boxes_[t].max[axis];
  };
  const int half = count / 2;
  std::nth_element(
      order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
      [&](int l, int r) { return centre(l) < centre(r) || (centre(l) == centre(r) && l < r); });
  const int left = build(first, half);
  const int right = build(first + half, count - half);
  nodes_[index].first = left;
  nodes_[index].count = 0;
  nodes_[index].right = right;
  return index;
}

std::optional<RayHit> MeshRayCaster::first_hit(const Vec3& origin_M, const Vec3& direction_M,
                                               double min_distance, double max_distance,
                                               int ignore) const {
  const Vec3 inverse = direction_M.cwiseInverse();
  std::optional<RayHit> best;
  if (max_distance > min_distance) {
    best = RayHit{.distance = max_distance};
    intersect_node(0, origin_M, direction_M, inverse, ignore, min_distance, best);
    if (best->triangle < 0) best.reset();
  }
  return best;
}

void MeshRayCaster::intersect_node(int node, const Vec3& origin, const Vec3& direction,
                                   const Vec3& inverse, int ignore, double min_distance,
                                   std::optional<RayHit>& best) const {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  if (!ray_meets_box(n.box, origin, inverse, min_distance, best->distance)) return;
  if (n.count == 0) {
    intersect_node(n.first, origin, direction, inverse, ignore, min_distance, best);
    intersect_node(n.right, origin, direction, inverse, ignore, min_distance, best);
    return;
  }
  for (int i = n.first; i < n.first + n.count; ++i) {
    const int t = order_[static_cast<std::size_t>(i)];
    if (t == ignore) continue;
    const Corners v = corners(*mesh_, t);
    const auto distance = ray_triangle_distance(origin, direction, v.a, v.b, v.c, min_distance);
    // Ties go to the lower triangle index, so the answer does not hang on the tree's layout.
    if (distance && (*distance < best->distance ||
                     (*distance == best->distance && (best->triangle < 0 || t < best->triangle)))) {
      best = RayHit{.distance = *distance, .triangle = t, .normal_M = normals_[t]};
    }
  }
}

double longest_triangle_edge(const TriangleMesh& mesh) {
  double longest = 0.0;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    longest = std::max(longest, longest_edge(corners(mesh, t)));
  }
  return longest;
}

double surface_sample_count(const TriangleMesh& mesh, double step) {
  double count = 0.0;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const double n = std::ceil(longest_edge(corners(mesh, t)) / step);
    count += n * n;
  }
  return count;
}

std::vector<SurfaceSample> sample_surface(const TriangleMesh& mesh, double step) {
  std::vector<SurfaceSample> samples;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const Corners v = corners(mesh, t);
    const int n = subdivisions(v, step);
    const Vec3 du = (v.b - v.a) / n, dv = (v.c - v.a) / n;
    // Cell (i, j) holds the upward triangle at corner a + i du + j dv and, inside the
    // triangle, the downward one beside it.
    for (int i = 0; i < n; ++i) {
      for (int j = 0; i + j < n; ++j) {
        const Vec3 corner = v.a + i * du + j * dv;
        samples.push_back({corner + (du + dv) / 3.0, t});
        if (i + j + 1 < n) samples.push_back({corner + 2.0 * (du + dv) / 3.0, t});
      }
    }
  }
  return samples;
}

}  // namespace tenon::geometry
