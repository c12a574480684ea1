#include "tenon/geometry/shape.h"

#include <sstream>

namespace tenon::geometry {

Aabb Aabb::transformed(const Pose& X_AB) const {
  Aabb result;
  if (empty()) return result;
  // Centre-extent form: the rotated box's half extents are |R| times the original half extents.
  const Vec3 center = 0.5 * (min + max);
  const Vec3 half = 0.5 * (max - min);
  const Vec3 new_center = X_AB * center;
  const Vec3 new_half = X_AB.linear().cwiseAbs() * half;
  result.min = new_center - new_half;
  result.max = new_center + new_half;
  return result;
}

Aabb local_aabb(const Shape& shape) {
  Aabb box;
  if (const auto* b = std::get_if<Box>(&shape)) {
    box.min = -0.5 * b->size;
    box.max = 0.5 * b->size;
  } else if (const auto* c = std::get_if<Cylinder>(&shape)) {
    box.min = Vec3(-c->radius, -c->radius, -0.5 * c->length);
    box.max = Vec3(c->radius, c->radius, 0.5 * c->length);
  } else if (const auto* s = std::get_if<Sphere>(&shape)) {
    box.min = Vec3::Constant(-s->radius);
    box.max = Vec3::Constant(s->radius);
  } else if (const auto* m = std::get_if<std::shared_ptr<const TriangleMesh>>(&shape)) {
    if (*m) {
      for (const auto& v : (*m)->vertices) box.extend(v);
    }
  }
  return box;
}

Aabb CompositeShape::aabb() const {
  Aabb box;
  for (const auto& p : primitives) box.extend(local_aabb(p.shape).transformed(p.X_FS));
  return box;
}

bool has_positive_size(const Shape& shape) {
  if (const auto* b = std::get_if<Box>(&shape)) return (b->size.array() > 0.0).all();
  if (const auto* c = std::get_if<Cylinder>(&shape)) return c->radius > 0.0 && c->length > 0.0;
  if (const auto* s = std::get_if<Sphere>(&shape)) return s->radius > 0.0;
  const auto& mesh = std::get<std::shared_ptr<const TriangleMesh>>(shape);
  return mesh && !mesh->triangles.empty();
}

std::string describe(const Shape& shape) {
  std::ostringstream out;
  if (const auto* b = std::get_if<Box>(&shape)) {
    out << "box " << b->size.x() << " x " << b->size.y() << " x " << b->size.z() << " m";
  } else if (const auto* c = std::get_if<Cylinder>(&shape)) {
    out << "cylinder r " << c->radius << " m, length " << c->length << " m";
  } else if (const auto* s = std::get_if<Sphere>(&shape)) {
    out << "sphere r " << s->radius << " m";
  } else {
    const auto& mesh = std::get<std::shared_ptr<const TriangleMesh>>(shape);
    out << "mesh";
    if (mesh) out << " '" << mesh->source << "' (" << mesh->triangles.size() << " triangles)";
  }
  return out.str();
}

}  // namespace tenon::geometry
