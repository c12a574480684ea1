#include "tenon/scene/grasps.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <type_traits>

#include "tenon/geometry/mesh_ray.h"

namespace tenon::scene {
namespace {

using geometry::Box;
using geometry::CollisionBody;
using geometry::Cylinder;
using geometry::Primitive;
using geometry::Sphere;

// Off-centre closing beyond this leaves one finger short of the part.
constexpr double kCentringTolerance = 0.002;  // m
// Bisection on the closing width stops when the bracket is this narrow.
constexpr double kWidthResolution = 1e-6;  // m
// Sampled palm positions keep this much beyond the clearance, so the clearance test never hinges
// on an exact touch, which the collision library may call either way.
constexpr double kPalmSamplingMargin = 1e-4;  // m

std::string metres(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g m", value);
  return text;
}

// The finger pads' extent in G: along x (across the pad) and along z (approach).
struct PadWindow {
  double center_x = 0.0;
  double half_x = 0.0;
  double base_z = 0.0;  // palm side
  double tip_z = 0.0;
};

PadWindow pad_window(const robot::GripperGeometry& gripper) {
  return {.center_x = gripper.finger_center_x,
          .half_x = 0.5 * gripper.finger_size.x(),
          .base_z = gripper.finger_center_z - 0.5 * gripper.finger_size.z(),
          .tip_z = gripper.finger_center_z + 0.5 * gripper.finger_size.z()};
}

// The palm's foremost point along the approach axis, or -infinity without a palm.
double palm_front_z(const robot::GripperGeometry& gripper) {
  double front = -std::numeric_limits<double>::infinity();
  for (const Primitive& primitive : gripper.palm) {
    const geometry::Aabb box = geometry::local_aabb(primitive.shape).transformed(primitive.X_FS);
    if (!box.empty()) front = std::max(front, box.max.z());
  }
  return front;
}

// Positions along a face of the given length at which a pad of half width `half_pad` lies on the
// face (centred when the face is narrower than the pad): a grid of spacing `step` centred on the
// face, so results are symmetric and deterministic.
std::vector<double> positions_along_face(double length, double half_pad, double step) {
  const double free_length = length - 2.0 * std::min(half_pad, 0.5 * length);
  const int samples =
      checked_sample_count(std::floor(free_length / step + 1e-9) + 1.0, free_length, step,
                           kMaxSamplesPerAxis, "grasp_step (m), positions along a face");
  const int intervals = samples - 1;
  std::vector<double> positions;
  positions.reserve(static_cast<std::size_t>(samples));
  for (int m = 0; m <= intervals; ++m) positions.push_back((m - 0.5 * intervals) * step);
  return positions;
}

// The approach depths sampled: the deepest allowed (firmest) and, when it differs by a step or
// more, the shallowest (leaves most room for neighbouring parts). Depth matters far less than the
// position along the face, and every sample multiplies the configurations planned later.
std::vector<double> depth_samples(double deepest, double shallowest, double step) {
  const double range = shallowest - deepest;
  if (range < -1e-12) return {};
  if (range < step) return {deepest};
  return {deepest, shallowest};
}

struct Context {
  const CollisionBody& part_body;
  const robot::GripperGeometry& gripper;
  const GraspGenerationOptions& options;
  PadWindow pad;
  double palm_front = 0.0;
  std::vector<Grasp>& out;
};

// The allowed range of the z (in G) of the face's near edge for a flat face of extent `depth`
// along the approach: the pad overlaps it by min_finger_overlap at least, and the palm stays
// clear. Returned as {deepest, shallowest} near-edge z; deepest > shallowest when infeasible.
std::pair<double, double> flat_face_entry_range(const Context& c, double depth) {
  const double overlap = c.options.min_finger_overlap;
  if (depth < overlap || c.pad.tip_z - c.pad.base_z < overlap) return {1.0, 0.0};
  const double shallowest = c.pad.tip_z - overlap;
  double deepest = c.pad.base_z + overlap - depth;
  // The palm bound comes from its bounding box; when that box reaches past the pads it says
  // nothing reliable, and the collision test alone decides.
  const double palm_limit = c.palm_front + c.options.clearance + kPalmSamplingMargin;
  if (palm_limit <= shallowest) deepest = std::max(deepest, palm_limit);
  return {deepest, shallowest};
}

// The same for a round face of radius r, as z (in G) of the line where the fingers touch it: that
// line lies on the pads, the pads reach past it by min(min_finger_overlap, r), the palm stays
// clear.
std::pair<double, double> round_face_contact_range(const Context& c, double radius) {
  const double shallowest = c.pad.tip_z - std::min(c.options.min_finger_overlap, radius);
  double deepest = c.pad.base_z;
  const double palm_limit = c.palm_front + c.options.clearance + kPalmSamplingMargin + radius;
  if (palm_limit <= shallowest) deepest = std::max(deepest, palm_limit);
  return {deepest, shallowest};
}

Mat3 frame_from_axes(const Vec3& y_closing, const Vec3& z_approach) {
  Mat3 R;
  R.col(0) = y_closing.cross(z_approach);
  R.col(1) = y_closing;
  R.col(2) = z_approach;
  return R;
}

// Keeps the candidate when the gripper, opened by the clearance, touches no primitive of the part.
void keep_if_clear(const Context& c, const CollisionBody& gripper_body, const Pose& X_PG,
                   double width, int primitive) {
  if (geometry::intersects(gripper_body, X_PG, c.part_body, Pose::Identity())) return;
  c.out.push_back({.X_PG = X_PG, .width = width, .primitive = primitive, .explicit_grasp = false});
}

void box_grasps(const Context& c, const Box& box, const Pose& X_PS, int primitive) {
  const Vec3& size = box.size;
  for (int i = 0; i < 3; ++i) {  // closing axis
    const double width = size[i];
    if (width > c.gripper.max_opening) continue;
    const CollisionBody gripper_body =
        clearance_gripper_body(c.gripper, width, c.options.clearance);
    for (int j = 0; j < 3; ++j) {  // approach axis
      if (j == i) continue;
      const int k = 3 - i - j;  // along the face, across the approach
      const auto [deepest, shallowest] = flat_face_entry_range(c, size[j]);
      const std::vector<double> entries = depth_samples(deepest, shallowest, c.options.step);
      const std::vector<double> along = positions_along_face(size[k], c.pad.half_x, c.options.step);
      for (const double approach_sign : {1.0, -1.0}) {
        for (const double closing_sign : {1.0, -1.0}) {  // G and G * Rz(pi)
          const Vec3 y_closing = closing_sign * Vec3::Unit(i);
          const Vec3 z_approach = approach_sign * Vec3::Unit(j);
          const Mat3 R_SG = frame_from_axes(y_closing, z_approach);
          const double x_along_k = R_SG.col(0)[k];
          for (const double pad_center : along) {
            for (const double entry_z : entries) {
              // The face's near edge, -size_j/2 along the approach in S, lies at entry_z in G.
              Vec3 p_SG = (-0.5 * size[j] - entry_z) * z_approach;
              p_SG[k] = pad_center - c.pad.center_x * x_along_k;
              keep_if_clear(c, gripper_body, X_PS * make_pose(p_SG, R_SG), width, primitive);
            }
          }
        }
      }
    }
  }
}

int angle_count(double radius, double step) {
  const double circumference = 2.0 * kPi * radius;
  const int by_arc =
      checked_sample_count(std::ceil(circumference / step), circumference, step, kMaxSamplesPerAxis,
                           "grasp_step (m), approach angles around a cylinder");
  return std::max(8, 4 * ((by_arc + 3) / 4));  // a multiple of 4 keeps the axes themselves
}

void cylinder_grasps(const Context& c, const Cylinder& cylinder, const Pose& X_PS, int primitive) {
  const double r = cylinder.radius;
  const int angles = angle_count(r, c.options.step);
  const auto [deepest, shallowest] = round_face_contact_range(c, r);
  const std::vector<double> contacts = depth_samples(deepest, shallowest, c.options.step);
  const Vec3 axis = Vec3::UnitZ();

  // Across the diameter: the fingers close on the curved side, approach toward the axis.
  if (2.0 * r <= c.gripper.max_opening) {
    const CollisionBody gripper_body =
        clearance_gripper_body(c.gripper, 2.0 * r, c.options.clearance);
    const std::vector<double> along =
        positions_along_face(cylinder.length, c.pad.half_x, c.options.step);
    for (int a = 0; a < angles; ++a) {
      const double theta = 2.0 * kPi * a / angles;
      const Vec3 radial(std::cos(theta), std::sin(theta), 0.0);
      const Vec3 z_approach = -radial;
      for (const double closing_sign : {1.0, -1.0}) {
        const Vec3 y_closing = closing_sign * axis.cross(radial);
        const Mat3 R_SG = frame_from_axes(y_closing, z_approach);
        const double x_along_axis = R_SG.col(0).dot(axis);
        for (const double pad_center : along) {
          for (const double contact_z : contacts) {
            // The axis, where both fingers touch the widest chord, lies at contact_z in G.
            Vec3 p_SG = -contact_z * z_approach;
            p_SG += (pad_center - c.pad.center_x * x_along_axis) * axis;
            keep_if_clear(c, gripper_body, X_PS * make_pose(p_SG, R_SG), 2.0 * r, primitive);
          }
        }
      }
    }
  }

  // Across the length: the fingers close on the two end discs, approach perpendicular to the axis.
  if (cylinder.length <= c.gripper.max_opening) {
    const CollisionBody gripper_body =
        clearance_gripper_body(c.gripper, cylinder.length, c.options.clearance);
    for (int a = 0; a < angles; ++a) {
      const double theta = 2.0 * kPi * a / angles;
      const Vec3 radial(std::cos(theta), std::sin(theta), 0.0);
      const Vec3 z_approach = -radial;
      for (const double closing_sign : {1.0, -1.0}) {
        const Vec3 y_closing = closing_sign * axis;
        const Mat3 R_SG = frame_from_axes(y_closing, z_approach);
        for (const double contact_z : contacts) {
          // The pads straddle the discs' centre line; the line through both disc centres lies at
          // contact_z in G.
          const Vec3 p_SG = -contact_z * z_approach - c.pad.center_x * R_SG.col(0);
          keep_if_clear(c, gripper_body, X_PS * make_pose(p_SG, R_SG), cylinder.length, primitive);
        }
      }
    }
  }
}

// A ball: the fingers close across a diameter. Every approach is alike up to rotation, so the
// approaches are the six axes of the sphere's frame and, around each, the closing direction by
// arc as for a cylinder; the pads' centre lies on the line through the centre.
void sphere_grasps(const Context& c, const Sphere& sphere, const Pose& X_PS, int primitive) {
  const double r = sphere.radius;
  if (2.0 * r > c.gripper.max_opening) return;
  const int angles = angle_count(r, c.options.step);
  const auto [deepest, shallowest] = round_face_contact_range(c, r);
  const std::vector<double> contacts = depth_samples(deepest, shallowest, c.options.step);
  const CollisionBody gripper_body =
      clearance_gripper_body(c.gripper, 2.0 * r, c.options.clearance);
  for (int axis = 0; axis < 3; ++axis) {
    for (const double approach_sign : {1.0, -1.0}) {
      const Vec3 z_approach = approach_sign * Vec3::Unit(axis);
      const Vec3 across = Vec3::Unit((axis + 1) % 3);
      for (int a = 0; a < angles; ++a) {
        const double theta = 2.0 * kPi * a / angles;
        const Vec3 y_closing = Eigen::AngleAxisd(theta, z_approach) * across;
        const Mat3 R_SG = frame_from_axes(y_closing, z_approach);
        for (const double contact_z : contacts) {
          // The centre, where both fingers touch, lies at contact_z on G's z axis.
          const Vec3 p_SG = -contact_z * z_approach - c.pad.center_x * R_SG.col(0);
          keep_if_clear(c, gripper_body, X_PS * make_pose(p_SG, R_SG), 2.0 * r, primitive);
        }
      }
    }
  }
}

// ---- Meshes: contacts sampled on the surface, the opposite point along the inward normal.

// Rays start this far from a surface so they do not meet it again by rounding.
constexpr double kRayOffset = 1e-6;  // m

// Two generated poses are the same within the step when their origins lie less than a step apart
// and no point of the fingers (up to `finger_reach` from the origin) moves a step between them;
// poses of two different sampled approaches (at least `approach_spacing` apart) never are.
class PoseDeduplicator {
 public:
  PoseDeduplicator(double step, double finger_reach, double approach_spacing)
      : step_(step), max_angle_(std::min(step / finger_reach, 0.5 * approach_spacing)) {}

  // False when a kept pose is the same within the step; else keeps this one.
  bool add(const Pose& X_PG) {
    const Cell home = cell(X_PG.translation());
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto found = kept_.find({home[0] + dx, home[1] + dy, home[2] + dz});
          if (found == kept_.end()) continue;
          for (const Pose& other : found->second) {
            if (translation_distance(other, X_PG) < step_ - 1e-9 &&
                rotation_distance(other, X_PG) < max_angle_) {
              return false;
            }
          }
        }
      }
    }
    kept_[home].push_back(X_PG);
    return true;
  }

 private:
  using Cell = std::array<long long, 3>;
  [[nodiscard]] Cell cell(const Vec3& p) const {
    return {std::llround(std::floor(p.x() / step_)), std::llround(std::floor(p.y() / step_)),
            std::llround(std::floor(p.z() / step_))};
  }
  double step_;
  double max_angle_;
  std::map<Cell, std::vector<Pose>> kept_;
};

double finger_reach(const robot::GripperGeometry& gripper, const PadWindow& pad) {
  return Vec3(std::abs(pad.center_x) + pad.half_x,
              0.5 * gripper.max_opening + gripper.finger_size.y(),
              std::max(std::abs(pad.base_z), std::abs(pad.tip_z)))
      .norm();
}

struct MeshContext {
  const Context& c;
  const geometry::MeshRayCaster& caster;
  const Pose& X_PS;
  int primitive;
  double cos_friction_cone;
  const CollisionBody& palm;  // moved `clearance` toward the fingertips
  PoseDeduplicator& duplicates;
  MeshGraspStats& stats;
};

// A surface point, the unit closing direction into the part along its inward normal, and the
// opposite surface point `width` away; all in the mesh frame S.
struct Contact {
  Vec3 p_S;
  Vec3 closing_S;
  double width = 0.0;
  int triangle = -1;
  [[nodiscard]] Vec3 middle() const { return p_S + 0.5 * width * closing_S; }
};

std::optional<Contact> opposite_contact(const MeshContext& m, const geometry::SurfaceSample& s) {
  const Vec3 closing = -m.caster.outward_normal(s.triangle);
  const auto hit = m.caster.first_hit(s.p_M, closing, kRayOffset, 1e300, s.triangle);
  if (!hit || hit->distance > m.c.gripper.max_opening) {
    ++m.stats.too_wide;  // no hit at all only on a surface that does not close by rounding
    return std::nullopt;
  }
  if (closing.dot(hit->normal_M) < m.cos_friction_cone) {
    ++m.stats.not_opposed;
    return std::nullopt;
  }
  return Contact{
      .p_S = s.p_M, .closing_S = closing, .width = hit->distance, .triangle = s.triangle};
}

// Approach 0 lies along the contact triangle's shortest edge, so that on faces drawn from
// rectangles (a box's) the approaches run along the face's sides.
Vec3 reference_approach(const geometry::TriangleMesh& mesh, int triangle, const Vec3& closing) {
  const Eigen::Vector3i& t = mesh.triangles[static_cast<std::size_t>(triangle)];
  Vec3 shortest = Vec3::Zero();
  for (int e = 0; e < 3; ++e) {
    const Vec3 edge = mesh.vertices[t[(e + 1) % 3]] - mesh.vertices[t[e]];
    if (e == 0 || edge.squaredNorm() < shortest.squaredNorm()) shortest = edge;
  }
  Vec3 across = shortest - shortest.dot(closing) * closing;
  if (across.norm() < 1e-9 * (1.0 + shortest.norm())) {
    int axis = 0;
    closing.cwiseAbs().minCoeff(&axis);
    across = Vec3::Unit(axis) - closing[axis] * closing;
  }
  return across.normalized();
}

// The pad must lie on the surface across its width (x), or the surface be narrower than the
// pad on both sides: a pad hanging over one edge grips the edge alone.
bool pad_on_surface(const MeshContext& m, const Contact& contact, const Vec3& x_S) {
  int on_surface = 0;
  for (const double side : {1.0, -1.0}) {
    const Vec3 start = contact.p_S + side * m.c.pad.half_x * x_S - kRayOffset * contact.closing_S;
    if (m.caster.first_hit(start, contact.closing_S, 0.0, 2.0 * kRayOffset)) ++on_surface;
  }
  return on_surface != 1;
}

// Keeps the pose when the opened fingers and the palm both keep clear of the part.
void keep_mesh_grasp_if_clear(const MeshContext& m, const Pose& X_PG, double width) {
  const CollisionBody fingers("fingers", m.c.gripper.fingers(width + 2.0 * m.c.options.clearance));
  if (geometry::intersects(fingers, X_PG, m.c.part_body, Pose::Identity())) {
    ++m.stats.fingers_collide;
    return;
  }
  if (geometry::intersects(m.palm, X_PG, m.c.part_body, Pose::Identity())) {
    ++m.stats.palm_collides;
    return;
  }
  ++m.stats.kept;
  m.c.out.push_back(
      {.X_PG = X_PG, .width = width, .primitive = m.primitive, .explicit_grasp = false});
}

// The poses of one contact approached along z_S, both finger orientations, at the depths the
// surface's extent along the approach allows (as for a box face, see flat_face_entry_range).
void mesh_grasps_along(const MeshContext& m, const Contact& contact, const Vec3& z_S) {
  const Vec3 middle = contact.middle();
  const auto near = m.caster.first_hit(middle, -z_S);
  const auto far = m.caster.first_hit(middle, z_S);
  if (!near || !far) return;  // the middle of a chord lies inside; only rounding gets here
  const auto [deepest, shallowest] = flat_face_entry_range(m.c, near->distance + far->distance);
  const std::vector<double> entries = depth_samples(deepest, shallowest, m.c.options.step);
  for (const double closing_sign : {1.0, -1.0}) {
    const Mat3 R_SG = frame_from_axes(closing_sign * contact.closing_S, z_S);
    m.stats.poses += std::max<std::size_t>(entries.size(), 1);
    if (!pad_on_surface(m, contact, R_SG.col(0))) {
      m.stats.pad_off_face += std::max<std::size_t>(entries.size(), 1);
      continue;
    }
    if (entries.empty()) ++m.stats.too_shallow;
    for (const double entry_z : entries) {
      // The surface's near point along the approach lies at entry_z in G.
      const Vec3 p_SG = middle - (near->distance + entry_z) * z_S - m.c.pad.center_x * R_SG.col(0);
      const Pose X_PG = m.X_PS * make_pose(p_SG, R_SG);
      if (!m.duplicates.add(X_PG)) {
        ++m.stats.duplicates;
        continue;
      }
      keep_mesh_grasp_if_clear(m, X_PG, contact.width);
    }
  }
}

void mesh_grasps(const MeshContext& m) {
  const geometry::TriangleMesh& mesh = m.caster.mesh();
  const int approaches = m.c.options.approach_directions;
  for (const geometry::SurfaceSample& sample : geometry::sample_surface(mesh, m.c.options.step)) {
    ++m.stats.contacts;
    const std::optional<Contact> contact = opposite_contact(m, sample);
    if (!contact) continue;
    const Vec3 reference = reference_approach(mesh, contact->triangle, contact->closing_S);
    const Vec3 side = contact->closing_S.cross(reference);
    for (int a = 0; a < approaches; ++a) {
      const double angle = 2.0 * kPi * a / approaches;
      mesh_grasps_along(m, *contact, std::cos(angle) * reference + std::sin(angle) * side);
    }
  }
}

CollisionBody clearance_palm_body(const robot::GripperGeometry& gripper, double clearance) {
  std::vector<Primitive> shifted = gripper.palm;
  for (Primitive& primitive : shifted) {
    primitive.X_FS = make_pose(Vec3(0.0, 0.0, clearance)) * primitive.X_FS;
  }
  return CollisionBody("palm", std::move(shifted));
}

void check_options(const GraspGenerationOptions& options) {
  if (!(options.step > 0.0)) {
    throw Error("generate_grasps: step must be positive, got " + metres(options.step));
  }
  if (!(options.friction > 0.0) || !std::isfinite(options.friction)) {
    throw Error("generate_grasps: friction must be a positive number, got " +
                std::to_string(options.friction));
  }
  if (options.approach_directions < 1) {
    throw Error("generate_grasps: approach_directions must be at least 1, got " +
                std::to_string(options.approach_directions));
  }
}

}  // namespace

CollisionBody clearance_gripper_body(const robot::GripperGeometry& gripper, double width,
                                     double clearance) {
  std::vector<Primitive> primitives = gripper.fingers(width + 2.0 * clearance);
  const Pose X_GPalmShift = make_pose(Vec3(0.0, 0.0, clearance));
  for (Primitive palm : gripper.palm) {
    palm.X_FS = X_GPalmShift * palm.X_FS;
    primitives.push_back(std::move(palm));
  }
  return CollisionBody("gripper", std::move(primitives));
}

std::vector<Grasp> generate_grasps(const geometry::CompositeShape& part,
                                   const geometry::CollisionBody& part_body,
                                   const robot::GripperGeometry& gripper,
                                   const GraspGenerationOptions& options, MeshGraspStats* stats) {
  check_options(options);
  std::vector<Grasp> grasps;
  Context context{.part_body = part_body,
                  .gripper = gripper,
                  .options = options,
                  .pad = pad_window(gripper),
                  .palm_front = palm_front_z(gripper),
                  .out = grasps};
  MeshGraspStats mesh_stats;
  PoseDeduplicator duplicates(options.step, finger_reach(gripper, context.pad),
                              2.0 * kPi / options.approach_directions);
  const CollisionBody palm = clearance_palm_body(gripper, options.clearance);
  const double cos_friction_cone = 1.0 / std::sqrt(1.0 + options.friction * options.friction);
  for (std::size_t index = 0; index < part.primitives.size(); ++index) {
    const Primitive& primitive = part.primitives[index];
    const int primitive_index = static_cast<int>(index);
    std::visit(
        [&](const auto& shape) {
          using T = std::decay_t<decltype(shape)>;
          if constexpr (std::is_same_v<T, Box>) {
            box_grasps(context, shape, primitive.X_FS, primitive_index);
          } else if constexpr (std::is_same_v<T, Cylinder>) {
            cylinder_grasps(context, shape, primitive.X_FS, primitive_index);
          } else if constexpr (std::is_same_v<T, Sphere>) {
            sphere_grasps(context, shape, primitive.X_FS, primitive_index);
          } else {
            const geometry::MeshRayCaster caster(shape);
            mesh_grasps({.c = context,
                         .caster = caster,
                         .X_PS = primitive.X_FS,
                         .primitive = primitive_index,
                         .cos_friction_cone = cos_friction_cone,
                         .palm = palm,
                         .duplicates = duplicates,
                         .stats = mesh_stats});
          }
        },
        primitive.shape);
  }
  if (stats != nullptr) *stats = mesh_stats;
  return grasps;
}

GraspMeasurement measure_grasp(const Pose& X_PG, const geometry::CollisionBody& part_body,
                               const robot::GripperGeometry& gripper,
                               const GraspGenerationOptions& options) {
  const PadWindow pad = pad_window(gripper);
  const double half_open = 0.5 * gripper.max_opening;
  // The slab y in [y_low, y_high] of G, as wide and as long as the finger pads.
  const auto slab = [&](double y_low, double y_high) {
    const Box box{Vec3(2.0 * pad.half_x, y_high - y_low, pad.tip_z - pad.base_z)};
    const Pose X_GSlab =
        make_pose(Vec3(pad.center_x, 0.5 * (y_low + y_high), 0.5 * (pad.base_z + pad.tip_z)));
    return std::make_pair(geometry::CollisionShape(box), X_PG * X_GSlab);
  };
  const auto slab_touches_part = [&](double y_low, double y_high) {
    if (y_high - y_low <= 0.0) return false;
    const auto [shape, X_PSlab] = slab(y_low, y_high);
    return geometry::intersects(part_body, Pose::Identity(), shape, X_PSlab);
  };

  GraspMeasurement result;
  if (!slab_touches_part(-half_open, half_open)) {
    result.problem =
        "nothing lies between the fingers: the part does not reach the finger pads "
        "(opened to " +
        metres(gripper.max_opening) + ")";
    return result;
  }
  const CollisionBody open_fingers("fingers", gripper.fingers(gripper.max_opening));
  if (geometry::intersects(open_fingers, X_PG, part_body, Pose::Identity())) {
    result.problem = "the part is wider than the gripper opens: the fingers, fully open at " +
                     metres(gripper.max_opening) + ", still touch it";
    return result;
  }

  // The part's extreme y inside the pad window, from both sides.
  double inside = -half_open, outside = half_open;
  while (outside - inside > kWidthResolution) {
    const double middle = 0.5 * (inside + outside);
    (slab_touches_part(middle, half_open) ? inside : outside) = middle;
  }
  const double y_max = 0.5 * (inside + outside);
  inside = half_open;
  outside = -half_open;
  while (inside - outside > kWidthResolution) {
    const double middle = 0.5 * (inside + outside);
    (slab_touches_part(-half_open, middle) ? inside : outside) = middle;
  }
  const double y_min = 0.5 * (inside + outside);

  const double offset = 0.5 * (y_max + y_min);
  if (std::abs(offset) > kCentringTolerance) {
    result.problem =
        "the part is not centred between the fingers: along the closing axis it spans "
        "y = " +
        metres(y_min) + " to " + metres(y_max) + " in the grasp frame, " +
        metres(std::abs(offset)) + " off centre (tolerance " + metres(kCentringTolerance) +
        "), so the " + (offset > 0 ? "-y" : "+y") + " finger would not touch it";
    return result;
  }

  const CollisionBody palm("palm", [&] {
    std::vector<Primitive> shifted = gripper.palm;
    for (Primitive& primitive : shifted) {
      primitive.X_FS = make_pose(Vec3(0.0, 0.0, options.clearance)) * primitive.X_FS;
    }
    return shifted;
  }());
  if (!palm.empty() && geometry::intersects(palm, X_PG, part_body, Pose::Identity())) {
    result.problem = "the palm penetrates the part (it must stay " + metres(options.clearance) +
                     " clear along the approach); move the grasp out along -z of the grasp frame";
    return result;
  }

  result.width = y_max - y_min;
  const auto [between, X_PSlab] = slab(-half_open, half_open);
  for (std::size_t index = 0; index < part_body.shapes().size(); ++index) {
    if (geometry::intersects(part_body.shapes()[index], part_body.primitives()[index].X_FS, between,
                             X_PSlab)) {
      result.primitive = static_cast<int>(index);
      break;
    }
  }
  return result;
}

std::string check_explicit_grasp(const Grasp& grasp, const geometry::CollisionBody& part_body,
                                 const robot::GripperGeometry& gripper,
                                 const GraspGenerationOptions& options) {
  return measure_grasp(grasp.X_PG, part_body, gripper, options).problem;
}

}  // namespace tenon::scene
