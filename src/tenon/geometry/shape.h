#pragma once

#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "tenon/core/math.h"

namespace tenon::geometry {

// A box centred on its frame's origin; size holds the full side lengths along x, y, z (m).
struct Box {
  Vec3 size = Vec3::Zero();
};

// A solid cylinder centred on its frame's origin with its axis along local z (m).
struct Cylinder {
  double radius = 0.0;
  double length = 0.0;
};

// A solid ball centred on its frame's origin (m).
struct Sphere {
  double radius = 0.0;
};

// A closed triangle mesh in its own frame (m), e.g. loaded from STL or OBJ: the surface of a solid,
// with each edge shared by two triangles listed the same way round (see solid_mesh_problem).
// Collision treats it as the solid; CollisionShape refuses a mesh that is not closed.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::string source;  // file it came from, for messages
};

using Shape = std::variant<Box, Cylinder, Sphere, std::shared_ptr<const TriangleMesh>>;

// Axis-aligned bounding box. An empty box has min > max.
struct Aabb {
  Vec3 min = Vec3::Constant(1e300);
  Vec3 max = Vec3::Constant(-1e300);

  [[nodiscard]] bool empty() const { return (min.array() > max.array()).any(); }
  [[nodiscard]] bool overlaps(const Aabb& other) const {
    return (min.array() <= other.max.array()).all() && (other.min.array() <= max.array()).all();
  }
  void extend(const Vec3& point) {
    min = min.cwiseMin(point);
    max = max.cwiseMax(point);
  }
  void extend(const Aabb& other) {
    if (other.empty()) return;
    min = min.cwiseMin(other.min);
    max = max.cwiseMax(other.max);
  }
  // The AABB, in frame A, of this box given in frame B, for X_AB.
  [[nodiscard]] Aabb transformed(const Pose& X_AB) const;
};

// Bounding box of a shape in its own frame.
Aabb local_aabb(const Shape& shape);

// One solid in a composite: the shape S at X_FS in the composite's frame F.
struct Primitive {
  Shape shape;
  Pose X_FS = Pose::Identity();
  std::string name;  // optional, for messages ("leg_front")
};

// A union of primitives in one frame: the chair's h-shaped side frame is three boxes.
struct CompositeShape {
  std::vector<Primitive> primitives;
  [[nodiscard]] Aabb aabb() const;  // in the composite's frame
};

// True if the shape has positive extent in every dimension it has.
bool has_positive_size(const Shape& shape);
std::string describe(const Shape& shape);

}  // namespace tenon::geometry
