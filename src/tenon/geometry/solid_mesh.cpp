#include "tenon/geometry/solid_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <unordered_map>

#include "tenon/core/error.h"

namespace tenon::geometry {
namespace {

std::string point_text(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return text;
}

std::string count_text(std::size_t count, const char* one, const char* many) {
  return std::to_string(count) + " " + (count == 1 ? one : many);
}

// Corners out of range, repeated corners and vertices that are not finite numbers.
std::string vertex_problem(const TriangleMesh& mesh) {
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    for (int corner = 0; corner < 3; ++corner) {
      if (triangle[corner] < 0 || triangle[corner] >= num_vertices) {
        return "a triangle refers to vertex " + std::to_string(triangle[corner]) +
               ", but the mesh has " + count_text(mesh.vertices.size(), "vertex", "vertices");
      }
    }
    if (triangle[0] == triangle[1] || triangle[1] == triangle[2] || triangle[2] == triangle[0]) {
      return "a triangle repeats a corner (vertex " + std::to_string(triangle[0]) + ", " +
             std::to_string(triangle[1]) + ", " + std::to_string(triangle[2]) + ")";
    }
  }
  std::size_t not_finite = 0;
  const Vec3* first = nullptr;
  for (const Vec3& vertex : mesh.vertices) {
    if (vertex.allFinite()) continue;
    if (not_finite++ == 0) first = &vertex;
  }
  if (not_finite == 0) return {};
  return count_text(not_finite, "vertex is", "vertices are") + " not finite (NaN or infinite), " +
         "e.g. " + point_text(*first) + "; every coordinate must be a finite number";
}

// How often each undirected edge is run along from its lower vertex index to its higher, and back.
struct EdgeUse {
  int forward = 0;
  int backward = 0;
};

std::unordered_map<std::uint64_t, EdgeUse> edge_uses(const TriangleMesh& mesh) {
  std::unordered_map<std::uint64_t, EdgeUse> uses;
  uses.reserve(3 * mesh.triangles.size());
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    for (int corner = 0; corner < 3; ++corner) {
      const auto from = static_cast<std::uint32_t>(triangle[corner]);
      const auto to = static_cast<std::uint32_t>(triangle[(corner + 1) % 3]);
      const std::uint64_t key = (std::uint64_t{std::min(from, to)} << 32) | std::max(from, to);
      EdgeUse& use = uses[key];
      (from < to ? use.forward : use.backward) += 1;
    }
  }
  return uses;
}

// The first edge of a kind and how many there are.
struct EdgeDefect {
  std::size_t count = 0;
  std::uint64_t example = 0;
  void add(std::uint64_t key) {
    if (count++ == 0 || key < example) example = key;  // the lowest key: same text every run
  }
};

std::string edge_text(const TriangleMesh& mesh, std::uint64_t key) {
  const auto& vertices = mesh.vertices;
  return "the edge from " + point_text(vertices[static_cast<std::size_t>(key >> 32)]) + " to " +
         point_text(vertices[static_cast<std::size_t>(key & 0xffffffffu)]);
}

std::string edge_problem(const TriangleMesh& mesh) {
  EdgeDefect open, crowded, flipped;
  for (const auto& [key, use] : edge_uses(mesh)) {
    const int total = use.forward + use.backward;
    if (total == 1) open.add(key);
    if (total > 2) crowded.add(key);
    if (total == 2 && use.forward != 1) flipped.add(key);
  }
  if (open.count > 0) {
    return "it is not closed: " + count_text(open.count, "edge belongs", "edges belong") +
           " to one triangle only, e.g. " + edge_text(mesh, open.example) +
           "; a mesh must be the whole closed surface of a solid";
  }
  if (crowded.count > 0) {
    return count_text(crowded.count, "edge is", "edges are") +
           " shared by more than two triangles, e.g. " + edge_text(mesh, crowded.example) +
           "; each edge of a solid's surface joins exactly two triangles";
  }
  if (flipped.count > 0) {
    return "its triangles are not consistently oriented: at " +
           count_text(flipped.count, "edge", "edges") + " both triangles run the same way, e.g. " +
           edge_text(mesh, flipped.example) +
           "; every triangle must list its corners counter-clockwise seen from outside";
  }
  return {};
}

// One vertex of each connected piece of the surface, in the order the triangles first reach them.
std::vector<Vec3> first_vertex_of_each_piece(const TriangleMesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto up = [&](int v) -> int& { return parent[static_cast<std::size_t>(v)]; };
  const auto root = [&](int v) {
    while (up(v) != v) {
      up(v) = up(up(v));  // path halving keeps the trees flat
      v = up(v);
    }
    return v;
  };
  for (const Eigen::Vector3i& t : mesh.triangles) {
    up(root(t[1])) = root(t[0]);
    up(root(t[2])) = root(t[0]);
  }
  std::vector<bool> seen(mesh.vertices.size(), false);
  std::vector<Vec3> points;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const auto piece = static_cast<std::size_t>(root(t[0]));
    if (seen[piece]) continue;
    seen[piece] = true;
    points.push_back(mesh.vertices[static_cast<std::size_t>(t[0])]);
  }
  return points;
}

// Which side of the edge u -> v the (y, z) projection of p lies on: +1 left, -1 right. The edge is
// evaluated from its lower vertex index whichever way a triangle runs along it, so that both of
// its triangles see the same value; a point on the edge's line is moved by (epsilon, epsilon^2).
// 0 when the edge projects to a point.
int side_of_edge(const std::vector<Vec3>& vertices, int u, int v, const Vec3& p) {
  const Vec3& s = vertices[static_cast<std::size_t>(std::min(u, v))];
  const Vec3& t = vertices[static_cast<std::size_t>(std::max(u, v))];
  const double dy = t.y() - s.y();
  const double dz = t.z() - s.z();
  const double e = dy * (p.z() - s.z()) - dz * (p.y() - s.y());
  int side = 0;
  if (e != 0.0) {
    side = e > 0.0 ? 1 : -1;
  } else if (dz != 0.0) {
    side = dz < 0.0 ? 1 : -1;
  } else if (dy != 0.0) {
    side = dy > 0.0 ? 1 : -1;
  }
  return u < v ? side : -side;
}

constexpr int kMaxCellsPerAxis = 256;

}  // namespace

std::string solid_mesh_problem(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return "it holds no triangles";
  if (std::string problem = vertex_problem(mesh); !problem.empty()) return problem;
  return edge_problem(mesh);
}

namespace {

// The mesh, once it is known to bound a solid: everything below relies on that.
std::shared_ptr<const TriangleMesh> checked_solid(std::shared_ptr<const TriangleMesh> mesh) {
  if (!mesh) throw Error("a mesh primitive holds no mesh", ErrorKind::kInput);
  if (const std::string problem = solid_mesh_problem(*mesh); !problem.empty()) {
    throw Error("mesh '" + mesh->source + "' does not bound a solid: " + problem,
                ErrorKind::kInput);
  }
  return mesh;
}

}  // namespace

MeshInterior::MeshInterior(std::shared_ptr<const TriangleMesh> mesh)
    : mesh_(checked_solid(std::move(mesh))), piece_points_(first_vertex_of_each_piece(*mesh_)) {
  for (const Vec3& vertex : mesh_->vertices) box_.extend(vertex);
  // About one triangle per cell for a mesh spread evenly over its (y, z) extent.
  const double triangles = static_cast<double>(mesh_->triangles.size());
  const double cells =
      std::clamp(std::ceil(std::sqrt(triangles)), 1.0, static_cast<double>(kMaxCellsPerAxis));
  const double extent_y = box_.max.y() - box_.min.y();
  const double extent_z = box_.max.z() - box_.min.z();
  if (std::isfinite(extent_y) && extent_y > 0.0) {
    cells_y_ = static_cast<int>(cells);
    cells_per_m_y_ = cells / extent_y;
  }
  if (std::isfinite(extent_z) && extent_z > 0.0) {
    cells_z_ = static_cast<int>(cells);
    cells_per_m_z_ = cells / extent_z;
  }
  fill_grid();
}

void MeshInterior::fill_grid() {
  const auto num_cells = static_cast<std::size_t>(cells_y_) * static_cast<std::size_t>(cells_z_);
  // Two passes over the triangles' (y, z) bounding boxes: count per cell, then place.
  std::vector<int> fill(num_cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t t = 0; t < mesh_->triangles.size(); ++t) {
      Aabb box;
      for (int corner = 0; corner < 3; ++corner) {
        box.extend(mesh_->vertices[static_cast<std::size_t>(mesh_->triangles[t][corner])]);
      }
      for (int cy = cell_y(box.min.y()); cy <= cell_y(box.max.y()); ++cy) {
        for (int cz = cell_z(box.min.z()); cz <= cell_z(box.max.z()); ++cz) {
          const auto cell = static_cast<std::size_t>(cy * cells_z_ + cz);
          if (pass == 0) {
            ++fill[cell + 1];
          } else {
            cell_triangles_[static_cast<std::size_t>(fill[cell]++)] = static_cast<int>(t);
          }
        }
      }
    }
    if (pass == 0) {
      std::partial_sum(fill.begin(), fill.end(), fill.begin());
      cell_start_ = fill;
      cell_triangles_.resize(static_cast<std::size_t>(fill.back()));
    }
  }
}

int MeshInterior::cell_y(double y) const {
  const double cell = std::floor((y - box_.min.y()) * cells_per_m_y_);
  return cell >= 0.0 ? static_cast<int>(std::min(cell, cells_y_ - 1.0)) : 0;  // NaN goes to 0
}

int MeshInterior::cell_z(double z) const {
  const double cell = std::floor((z - box_.min.z()) * cells_per_m_z_);
  return cell >= 0.0 ? static_cast<int>(std::min(cell, cells_z_ - 1.0)) : 0;
}

bool MeshInterior::ray_crosses(int triangle, const Vec3& p_M, bool& on_surface) const {
  const auto& vertices = mesh_->vertices;
  const Eigen::Vector3i& t = mesh_->triangles[static_cast<std::size_t>(triangle)];
  const int side = side_of_edge(vertices, t[0], t[1], p_M);
  if (side == 0 || side_of_edge(vertices, t[1], t[2], p_M) != side ||
      side_of_edge(vertices, t[2], t[0], p_M) != side) {
    return false;
  }
  const Vec3& a = vertices[static_cast<std::size_t>(t[0])];
  const Vec3 normal = (vertices[static_cast<std::size_t>(t[1])] - a)
                          .cross(vertices[static_cast<std::size_t>(t[2])] - a);
  if (normal.x() == 0.0) return false;  // parallel to the ray
  const double x_hit =
      a.x() - (normal.y() * (p_M.y() - a.y()) + normal.z() * (p_M.z() - a.z())) / normal.x();
  if (x_hit == p_M.x()) on_surface = true;
  return x_hit > p_M.x();
}

bool MeshInterior::contains(const Vec3& p_M) const {
  const bool in_box =
      (p_M.array() >= box_.min.array()).all() && (p_M.array() <= box_.max.array()).all();
  if (!in_box) return false;  // also for NaN
  const auto cell = static_cast<std::size_t>(cell_y(p_M.y()) * cells_z_ + cell_z(p_M.z()));
  bool inside = false;
  bool on_surface = false;
  for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
    if (ray_crosses(cell_triangles_[static_cast<std::size_t>(k)], p_M, on_surface)) {
      inside = !inside;
    }
    if (on_surface) return true;
  }
  return inside;
}

}  // namespace tenon::geometry
