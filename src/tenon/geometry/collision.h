#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tenon/geometry/shape.h"

namespace tenon::geometry {

// The collision layer: our own interface over FCL. Every query is answered by FCL's narrow phase
// on the real shapes. A shape pair FCL has no algorithm for throws UnsupportedQuery; it is never
// reported as "no contact". Meshes are solids: FCL finds where surfaces cross, and when a mesh is
// involved and they do not, a point of each connected piece of one shape is tested for lying
// inside the other (MeshInterior), so a body wholly inside a mesh, or a mesh wholly inside a body,
// collides too. Building a CollisionShape of a mesh that does not bound a solid throws an Error of
// kind ErrorKind::kInput.
//
// CollisionShape is immutable after construction and safe to share between threads.
class CollisionShape {
 public:
  explicit CollisionShape(const Shape& shape);
  // The floor: the half-space z <= height in world coordinates (pose ignored when queried).
  static CollisionShape half_space_below(double height);

  [[nodiscard]] const Aabb& local_aabb() const { return local_aabb_; }
  [[nodiscard]] bool is_half_space() const { return half_space_; }

  struct Impl;
  [[nodiscard]] const Impl& impl() const { return *impl_; }

 private:
  CollisionShape() = default;
  std::shared_ptr<const Impl> impl_;
  Aabb local_aabb_;
  bool half_space_ = false;
};

// True if the two shapes at the given world poses overlap (touching counts as overlap).
bool intersects(const CollisionShape& a, const Pose& X_WA, const CollisionShape& b,
                const Pose& X_WB);

// A rigid body made of primitives: a robot link, a part, an obstacle. Holds the FCL geometry of
// each primitive (built once) and its bounding box, so queries only transform.
class CollisionBody {
 public:
  CollisionBody() = default;
  CollisionBody(std::string name, std::vector<Primitive> primitives);

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const std::vector<Primitive>& primitives() const { return primitives_; }
  [[nodiscard]] const std::vector<CollisionShape>& shapes() const { return shapes_; }
  [[nodiscard]] const Aabb& local_aabb() const { return local_aabb_; }
  [[nodiscard]] bool empty() const { return primitives_.empty(); }

 private:
  std::string name_;
  std::vector<Primitive> primitives_;
  std::vector<CollisionShape> shapes_;
  Aabb local_aabb_;
};

// Body-against-body test: AABB rejects first (per body, then per primitive), then FCL.
bool intersects(const CollisionBody& a, const Pose& X_WA, const CollisionBody& b, const Pose& X_WB);
// The same without the bodies' own boxes, for a caller that has found them overlapping already.
bool primitives_intersect(const CollisionBody& a, const Pose& X_WA, const CollisionBody& b,
                          const Pose& X_WB);
// Body against a single shape (e.g. the floor).
bool intersects(const CollisionBody& a, const Pose& X_WA, const CollisionShape& b,
                const Pose& X_WB);

}  // namespace tenon::geometry

namespace tenon::geometry {

// How deep two shapes interpenetrate (m): the largest penetration depth among the contacts FCL
// reports, 0 when they are apart or only touch. Only as exact as FCL's contact generation: exact
// for box-box and for primitives against the floor, an estimate (GJK/EPA, triangle contacts) for
// the rest. Like intersects(), a mesh counts where its surface is, not inside it.
double penetration_depth(const CollisionShape& a, const Pose& X_WA, const CollisionShape& b,
                         const Pose& X_WB);
// The deepest penetration over all primitive pairs of two bodies, or of a body and a shape.
double penetration_depth(const CollisionBody& a, const Pose& X_WA, const CollisionBody& b,
                         const Pose& X_WB);
double penetration_depth(const CollisionBody& a, const Pose& X_WA, const CollisionShape& b,
                         const Pose& X_WB);

}  // namespace tenon::geometry
