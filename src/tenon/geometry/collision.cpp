#include "tenon/geometry/collision.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <variant>

#include "tenon/core/error.h"
#include "tenon/geometry/solid_mesh.h"

namespace tenon::geometry {

struct CollisionShape::Impl {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  fcl::NODE_TYPE type = fcl::BV_UNKNOWN;
  Shape shape;                                   // unset for the floor
  std::shared_ptr<const MeshInterior> interior;  // meshes that are not convex
  std::vector<Vec3> inner_points;  // in the shape's frame: one point inside each connected piece
  // A convex mesh's outward face planes (n . p <= d inside). FCL solves it as a convex polytope,
  // a solid, so it needs no interior.
  std::vector<std::pair<Vec3, double>> face_planes;
};

namespace {

// Separation with this much room (m) is certain: FCL reports touching boxes as colliding, never
// boxes this far apart.
constexpr double kApartMargin = 1e-6;
// Added to |R| so that near-parallel edges, whose cross product is near zero, cannot make an axis
// look separating by rounding (Ericson, Real-Time Collision Detection, 4.4.1).
constexpr double kParallelSlack = 1e-9;

// Whether two boxes (half extents, world poses) are proven apart by a separating axis among the
// 15 of the two boxes; false when no axis proves it, for FCL to decide. Most box pairs of two
// posed robots whose bounding boxes overlap are apart, and proving it here costs a fraction of
// FCL's box-box test, which also computes contact points.
bool boxes_apart(const Vec3& half_a, const Pose& X_WA, const Vec3& half_b, const Pose& X_WB) {
  const Mat3 R = X_WA.linear().transpose() * X_WB.linear();
  const Vec3 t = X_WA.linear().transpose() * (X_WB.translation() - X_WA.translation());
  const Mat3 absR = (R.cwiseAbs().array() + kParallelSlack).matrix();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t[i]) > half_a[i] + half_b.dot(absR.row(i)) + kApartMargin) return true;
  }
  for (int j = 0; j < 3; ++j) {
    if (std::abs(t.dot(R.col(j))) > half_a.dot(absR.col(j)) + half_b[j] + kApartMargin) {
      return true;
    }
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = half_a[i1] * absR(i2, j) + half_a[i2] * absR(i1, j);
      const double rb = half_b[j1] * absR(i, j2) + half_b[j2] * absR(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb + kApartMargin) return true;
    }
  }
  return false;
}

// Overlap by this much (m) along every axis is certain; FCL decides the pairs nearer to touching.
constexpr double kOverlapMargin = 1e-5;
// Edge pairs closer to parallel than this (the sine of their angle) give no axis of their own:
// with parallel edges the face normals decide, and this near parallel the face normals miss a
// separation by less than the angle times the boxes' size, far below kOverlapMargin.
constexpr double kParallelSine = 1e-6;

// Whether two boxes (half extents, world poses) are proven to overlap: none of the 15 axes of the
// two boxes separates them, each with kOverlapMargin to spare (no separating axis among them
// means that two boxes intersect). False proves nothing, for FCL to decide. Most box pairs that
// a separating axis does not prove apart overlap by far, and FCL's box-box test, which also
// builds contact points in a vector it allocates, took a tenth of a grid run.
bool boxes_overlap(const Vec3& half_a, const Pose& X_WA, const Vec3& half_b, const Pose& X_WB) {
  const Mat3 R = X_WA.linear().transpose() * X_WB.linear();
  const Vec3 t = X_WA.linear().transpose() * (X_WB.translation() - X_WA.translation());
  const Mat3 absR = R.cwiseAbs();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t[i]) + kOverlapMargin >= half_a[i] + half_b.dot(absR.row(i))) return false;
  }
  for (int j = 0; j < 3; ++j) {
    if (std::abs(t.dot(R.col(j))) + kOverlapMargin >= half_a.dot(absR.col(j)) + half_b[j]) {
      return false;
    }
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      // The axis a_i x b_j, not normalized: its length is the sine of the edges' angle.
      const double length = std::sqrt(std::max(0.0, 1.0 - R(i, j) * R(i, j)));
      if (length < kParallelSine) continue;
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = half_a[i1] * absR(i2, j) + half_a[i2] * absR(i1, j);
      const double rb = half_b[j1] * absR(i, j2) + half_b[j2] * absR(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) + kOverlapMargin * length >= ra + rb) {
        return false;
      }
    }
  }
  return true;
}

std::shared_ptr<fcl::CollisionGeometryd> make_fcl_geometry(const Shape& shape) {
  if (const auto* b = std::get_if<Box>(&shape)) {
    return std::make_shared<fcl::Boxd>(b->size.x(), b->size.y(), b->size.z());
  }
  if (const auto* c = std::get_if<Cylinder>(&shape)) {
    return std::make_shared<fcl::Cylinderd>(c->radius, c->length);
  }
  if (const auto* s = std::get_if<Sphere>(&shape)) return std::make_shared<fcl::Sphered>(s->radius);
  // Only reached for a mesh that MeshInterior accepted as the surface of a solid.
  const auto& mesh = std::get<std::shared_ptr<const TriangleMesh>>(shape);
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> vertices(mesh->vertices.begin(), mesh->vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh->triangles.size());
  for (const auto& t : mesh->triangles) {
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                           static_cast<std::size_t>(t[2]));
  }
  model->beginModel();
  model->addSubModel(vertices, triangles);
  model->endModel();
  return model;
}

// Meshes with more triangles than this are not tested for convexity (the test is quadratic).
constexpr std::size_t kMaxConvexTriangles = 5000;

using FacePlanes = std::vector<std::pair<Vec3, double>>;

// The outward planes of a closed mesh's triangles when every vertex lies on or inside each of
// them (within rounding of the coordinates), or nothing when the mesh is not convex.
std::optional<FacePlanes> convex_face_planes(const TriangleMesh& mesh) {
  if (mesh.triangles.size() > kMaxConvexTriangles) return std::nullopt;
  Aabb box;
  double volume = 0.0;
  for (const Vec3& v : mesh.vertices) box.extend(v);
  const auto corner = [&](int index) { return mesh.vertices[static_cast<std::size_t>(index)]; };
  for (const auto& t : mesh.triangles) volume += corner(t[0]).dot(corner(t[1]).cross(corner(t[2])));
  const double outward = volume < 0.0 ? -1.0 : 1.0;  // a mesh inside out as a whole
  const double tolerance = 1e-6 * (box.max - box.min).norm();
  FacePlanes planes;
  for (const auto& t : mesh.triangles) {
    const Vec3 n =
        outward * (corner(t[1]) - corner(t[0])).cross(corner(t[2]) - corner(t[0])).normalized();
    const double d = n.dot(corner(t[0]));
    for (const Vec3& v : mesh.vertices) {
      if (n.dot(v) > d + tolerance) return std::nullopt;
    }
    planes.emplace_back(n, d);
  }
  return planes;
}

// FCL's convex polytope of a convex mesh, its triangles counter-clockwise seen from outside.
std::shared_ptr<fcl::CollisionGeometryd> make_fcl_convex(const TriangleMesh& mesh,
                                                         const FacePlanes& planes) {
  auto vertices =
      std::make_shared<std::vector<fcl::Vector3d>>(mesh.vertices.begin(), mesh.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(4 * mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    const Vec3 listed = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                            .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    const bool turned = listed.dot(planes[i].first) < 0.0;
    faces->insert(faces->end(), {3, t[0], turned ? t[2] : t[1], turned ? t[1] : t[2]});
  }
  return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(mesh.triangles.size()), faces);
}

// The collision geometry of a mesh: a convex polytope when the mesh is convex, else its
// triangles in a bounding-volume hierarchy with the interior for containment. Built once per
// mesh: shapes of one mesh (parts loaded from one file) share it while any of them lives.
std::shared_ptr<const CollisionShape::Impl> mesh_impl(
    const std::shared_ptr<const TriangleMesh>& mesh) {
  static std::mutex mutex;
  static std::map<const TriangleMesh*, std::weak_ptr<const CollisionShape::Impl>> built;
  const std::lock_guard<std::mutex> lock(mutex);
  if (auto impl = built[mesh.get()].lock()) return impl;
  std::erase_if(built, [](const auto& entry) { return entry.second.expired(); });
  auto impl = std::make_shared<CollisionShape::Impl>();
  auto interior = std::make_shared<const MeshInterior>(mesh);  // refuses a mesh with no inside
  if (std::optional<FacePlanes> planes = convex_face_planes(*mesh)) {
    Vec3 centre = Vec3::Zero();
    for (const Vec3& v : mesh->vertices) centre += v;
    impl->inner_points = {centre / static_cast<double>(mesh->vertices.size())};
    impl->geometry = make_fcl_convex(*mesh, *planes);
    impl->face_planes = std::move(*planes);
  } else {
    impl->inner_points = interior->piece_points();
    impl->interior = std::move(interior);
    impl->geometry = make_fcl_geometry(mesh);
  }
  impl->type = impl->geometry->getNodeType();
  impl->shape = mesh;
  built[mesh.get()] = impl;
  return impl;
}

// The shape pairs FCL 0.7 answers with a real algorithm for the geometry we create. FCL itself
// prints a warning and reports "no contact" for the rest; we refuse instead.
bool supported_pair(fcl::NODE_TYPE a, fcl::NODE_TYPE b) {
  auto is_primitive = [](fcl::NODE_TYPE t) {
    return t == fcl::GEOM_BOX || t == fcl::GEOM_CYLINDER || t == fcl::GEOM_SPHERE ||
           t == fcl::GEOM_CONVEX;
  };
  auto is_mesh = [](fcl::NODE_TYPE t) { return t == fcl::BV_OBBRSS; };
  auto is_half_space = [](fcl::NODE_TYPE t) { return t == fcl::GEOM_HALFSPACE; };
  if (is_primitive(a) && is_primitive(b)) return true;
  if ((is_primitive(a) && is_half_space(b)) || (is_half_space(a) && is_primitive(b))) return true;
  if ((is_primitive(a) && is_mesh(b)) || (is_mesh(a) && is_primitive(b))) return true;
  if (is_mesh(a) && is_mesh(b)) return true;
  if ((is_mesh(a) && is_half_space(b)) || (is_half_space(a) && is_mesh(b))) return true;
  return false;
}

std::string type_name(fcl::NODE_TYPE t) {
  switch (t) {
    case fcl::GEOM_BOX:
      return "box";
    case fcl::GEOM_CYLINDER:
      return "cylinder";
    case fcl::GEOM_SPHERE:
      return "sphere";
    case fcl::GEOM_HALFSPACE:
      return "half-space";
    case fcl::BV_OBBRSS:
      return "mesh";
    case fcl::GEOM_CONVEX:
      return "convex mesh";
    default:
      return "FCL node type " + std::to_string(static_cast<int>(t));
  }
}

// True if p_S, in the shape's frame, lies inside the solid shape (or on its surface).
bool solid_contains(const CollisionShape::Impl& impl, const Vec3& p_S) {
  if (impl.interior) return impl.interior->contains(p_S);
  if (!impl.face_planes.empty()) {
    return std::all_of(impl.face_planes.begin(), impl.face_planes.end(),
                       [&](const auto& plane) { return plane.first.dot(p_S) <= plane.second; });
  }
  if (const auto* box = std::get_if<Box>(&impl.shape)) {
    return (p_S.cwiseAbs().array() <= 0.5 * box->size.array()).all();
  }
  if (const auto* sphere = std::get_if<Sphere>(&impl.shape)) {
    return p_S.squaredNorm() <= sphere->radius * sphere->radius;
  }
  const auto& cylinder = std::get<Cylinder>(impl.shape);
  return std::abs(p_S.z()) <= 0.5 * cylinder.length &&
         p_S.head<2>().squaredNorm() <= cylinder.radius * cylinder.radius;
}

// True if one of `inner`'s inner points lies inside `outer`: with no surfaces crossing, the piece
// of `inner` it belongs to then lies inside `outer` as a whole. Only points inside outer's bounding
// box are tested.
bool holds_a_point_of(const CollisionShape& outer, const Pose& X_WO, const CollisionShape& inner,
                      const Pose& X_WI) {
  const Pose X_OI = X_WO.inverse(Eigen::Isometry) * X_WI;
  const Aabb& box = outer.local_aabb();
  for (const Vec3& p_I : inner.impl().inner_points) {
    const Vec3 p_O = X_OI * p_I;
    if ((p_O.array() < box.min.array()).any() || (p_O.array() > box.max.array()).any()) continue;
    if (solid_contains(outer.impl(), p_O)) return true;
  }
  return false;
}

}  // namespace

CollisionShape::CollisionShape(const Shape& shape) {
  if (!has_positive_size(shape)) {
    throw Error("collision geometry: " + describe(shape) + " has no positive size");
  }
  local_aabb_ = geometry::local_aabb(shape);
  if (const auto* mesh = std::get_if<std::shared_ptr<const TriangleMesh>>(&shape)) {
    impl_ = mesh_impl(*mesh);
    return;
  }
  auto impl = std::make_shared<Impl>();
  impl->inner_points = {Vec3::Zero()};  // boxes, cylinders and spheres are centred on their frame
  impl->geometry = make_fcl_geometry(shape);
  impl->type = impl->geometry->getNodeType();
  impl->shape = shape;
  impl_ = std::move(impl);
}

CollisionShape CollisionShape::half_space_below(double height) {
  CollisionShape shape;
  auto impl = std::make_shared<Impl>();
  // FCL's half-space n.x <= d keeps the side the normal points away from.
  impl->geometry = std::make_shared<fcl::Halfspaced>(fcl::Vector3d(0, 0, 1), height);
  impl->type = impl->geometry->getNodeType();
  shape.impl_ = std::move(impl);
  shape.local_aabb_.min = Vec3(-1e300, -1e300, -1e300);
  shape.local_aabb_.max = Vec3(1e300, 1e300, height);
  shape.half_space_ = true;
  return shape;
}

bool intersects(const CollisionShape& a, const Pose& X_WA, const CollisionShape& b,
                const Pose& X_WB) {
  const auto& ia = a.impl();
  const auto& ib = b.impl();
  if (!supported_pair(ia.type, ib.type)) {
    throw UnsupportedQuery("collision query between a " + type_name(ia.type) + " and a " +
                           type_name(ib.type) + " is not supported by the collision library");
  }
  // A half-space is defined in world coordinates.
  const Pose& pose_a = a.is_half_space() ? Pose::Identity() : X_WA;
  const Pose& pose_b = b.is_half_space() ? Pose::Identity() : X_WB;
  fcl::CollisionRequestd request;  // one contact, no penetration depth: a yes/no question
  fcl::CollisionResultd result;
  fcl::collide(ia.geometry.get(), pose_a, ib.geometry.get(), pose_b, request, result);
  if (result.isCollision()) return true;
  // FCL meets a mesh only where surfaces cross: a body wholly inside a mesh, or a mesh wholly
  // inside a body, touches no triangle. Boxes, cylinders, spheres, convex meshes and the floor are
  // solid to FCL already.
  if (a.is_half_space() || b.is_half_space() || (!ia.interior && !ib.interior)) return false;
  return holds_a_point_of(a, X_WA, b, X_WB) || holds_a_point_of(b, X_WB, a, X_WA);
}

CollisionBody::CollisionBody(std::string name, std::vector<Primitive> primitives)
    : name_(std::move(name)), primitives_(std::move(primitives)) {
  shapes_.reserve(primitives_.size());
  for (const auto& p : primitives_) {
    shapes_.emplace_back(p.shape);
    local_aabb_.extend(shapes_.back().local_aabb().transformed(p.X_FS));
  }
}

bool intersects(const CollisionBody& a, const Pose& X_WA, const CollisionBody& b,
                const Pose& X_WB) {
  if (a.empty() || b.empty()) return false;
  if (!a.local_aabb().transformed(X_WA).overlaps(b.local_aabb().transformed(X_WB))) return false;
  return primitives_intersect(a, X_WA, b, X_WB);
}

namespace {

// A primitive posed in the world, its world box, and its shape when that is a box (for the
// separating-axis shortcuts).
struct PosedPrimitive {
  Pose X_WS;
  Aabb box;
  const Box* cuboid = nullptr;
};

PosedPrimitive pose_primitive(const CollisionBody& body, std::size_t i, const Pose& X_WB) {
  PosedPrimitive posed;
  posed.X_WS = X_WB * body.primitives()[i].X_FS;
  posed.box = body.shapes()[i].local_aabb().transformed(posed.X_WS);
  posed.cuboid = std::get_if<Box>(&body.primitives()[i].shape);
  return posed;
}

// A shape's own bounding box (in its frame) as an oriented box in the world: its half extents and
// its centre's pose.
struct OrientedBox {
  Vec3 half;
  Pose X_WO;
};

OrientedBox oriented_box(const CollisionShape& shape, const Pose& X_WS) {
  const Aabb& local = shape.local_aabb();
  Pose X_WO = X_WS;
  X_WO.translation() = X_WS * ((local.min + local.max) / 2);
  return {(local.max - local.min) / 2, X_WO};
}

bool posed_primitives_intersect(const CollisionShape& shape_a, const PosedPrimitive& a,
                                const CollisionShape& shape_b, const PosedPrimitive& b) {
  if (!a.box.overlaps(b.box)) return false;
  if (a.cuboid != nullptr && b.cuboid != nullptr) {
    if (boxes_apart(a.cuboid->size / 2, a.X_WS, b.cuboid->size / 2, b.X_WS)) return false;
    if (boxes_overlap(a.cuboid->size / 2, a.X_WS, b.cuboid->size / 2, b.X_WS)) return true;
  } else if (!shape_a.is_half_space() && !shape_b.is_half_space()) {
    // A cylinder or a mesh lies inside its own bounding box, so boxes proven apart prove the
    // shapes apart, for the price of a fraction of FCL's cylinder-box or mesh test. World boxes
    // that overlap often hide oriented boxes that do not: a robot's link beside a part's leg.
    const OrientedBox box_a = oriented_box(shape_a, a.X_WS);
    const OrientedBox box_b = oriented_box(shape_b, b.X_WS);
    if (boxes_apart(box_a.half, box_a.X_WO, box_b.half, box_b.X_WO)) return false;
  }
  return intersects(shape_a, a.X_WS, shape_b, b.X_WS);
}

}  // namespace

bool primitives_intersect(const CollisionBody& a, const Pose& X_WA, const CollisionBody& b,
                          const Pose& X_WB) {
  // b's primitives are posed once, not once per primitive of a: robot links have few, and a
  // robot-robot check asks this for every pair of links whose boxes overlap.
  constexpr std::size_t kPosedOnStack = 8;
  const std::size_t nb = b.shapes().size();
  std::array<PosedPrimitive, kPosedOnStack> posed_b;
  if (nb <= kPosedOnStack) {
    for (std::size_t j = 0; j < nb; ++j) posed_b[j] = pose_primitive(b, j, X_WB);
  }
  PosedPrimitive posed_now;  // past kPosedOnStack, one at a time
  for (std::size_t i = 0; i < a.shapes().size(); ++i) {
    const PosedPrimitive posed_a = pose_primitive(a, i, X_WA);
    for (std::size_t j = 0; j < nb; ++j) {
      if (nb > kPosedOnStack) posed_now = pose_primitive(b, j, X_WB);
      const PosedPrimitive& posed = nb <= kPosedOnStack ? posed_b[j] : posed_now;
      if (posed_primitives_intersect(a.shapes()[i], posed_a, b.shapes()[j], posed)) return true;
    }
  }
  return false;
}

bool intersects(const CollisionBody& a, const Pose& X_WA, const CollisionShape& b,
                const Pose& X_WB) {
  if (a.empty()) return false;
  const Aabb box_b = b.is_half_space() ? b.local_aabb() : b.local_aabb().transformed(X_WB);
  if (!a.local_aabb().transformed(X_WA).overlaps(box_b)) return false;
  for (std::size_t i = 0; i < a.shapes().size(); ++i) {
    const Pose X_WSa = X_WA * a.primitives()[i].X_FS;
    if (!a.shapes()[i].local_aabb().transformed(X_WSa).overlaps(box_b)) continue;
    if (intersects(a.shapes()[i], X_WSa, b, X_WB)) return true;
  }
  return false;
}

}  // namespace tenon::geometry

namespace tenon::geometry {

double penetration_depth(const CollisionShape& a, const Pose& X_WA, const CollisionShape& b,
                         const Pose& X_WB) {
  if (!intersects(a, X_WA, b, X_WB)) return 0.0;  // also refuses unsupported pairs
  const Pose& pose_a = a.is_half_space() ? Pose::Identity() : X_WA;
  const Pose& pose_b = b.is_half_space() ? Pose::Identity() : X_WB;
  fcl::CollisionRequestd request(/*num_max_contacts=*/1000, /*enable_contact=*/true);
  fcl::CollisionResultd result;
  fcl::collide(a.impl().geometry.get(), pose_a, b.impl().geometry.get(), pose_b, request, result);
  double depth = 0.0;
  for (std::size_t i = 0; i < result.numContacts(); ++i) {
    depth = std::max(depth, result.getContact(i).penetration_depth);
  }
  return depth;
}

double penetration_depth(const CollisionBody& a, const Pose& X_WA, const CollisionBody& b,
                         const Pose& X_WB) {
  double depth = 0.0;
  for (std::size_t j = 0; j < b.shapes().size(); ++j) {
    depth =
        std::max(depth, penetration_depth(a, X_WA, b.shapes()[j], X_WB * b.primitives()[j].X_FS));
  }
  return depth;
}

double penetration_depth(const CollisionBody& a, const Pose& X_WA, const CollisionShape& b,
                         const Pose& X_WB) {
  double depth = 0.0;
  for (std::size_t i = 0; i < a.shapes().size(); ++i) {
    depth =
        std::max(depth, penetration_depth(a.shapes()[i], X_WA * a.primitives()[i].X_FS, b, X_WB));
  }
  return depth;
}

}  // namespace tenon::geometry
