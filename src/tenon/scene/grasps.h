#pragma once

#include <string>
#include <vector>

#include "tenon/geometry/shape.h"
#include "tenon/robot/robot_model.h"
#include "tenon/scene/problem.h"

namespace tenon::scene {

struct GraspGenerationOptions {
  double step = 0.01;        // m between sampled grasp positions along a face
  double clearance = 0.001;  // m: the gripper, opened this much wider on each side, must not
                             // touch the part; the palm must keep this distance too
  double min_finger_overlap = 0.01;  // m of finger pad that must lie on the face along approach
  double friction = kDefaultGraspFriction;  // meshes: half-angle atan(friction) of the cone
  int approach_directions = 4;  // meshes: approaches around the closing axis, evenly spaced
};

// Parallel-jaw grasps of a part: for each box or cylinder primitive, fingers closing across two
// opposite faces no farther apart than the gripper opens, approach perpendicular to the closing
// axis, positions sampled along the faces at `step`; a grasp whose palm or fingers (opened by the
// clearance) would penetrate any primitive of the part is dropped.
//
// For each mesh primitive: contacts sampled on its surface about `step` apart (sample_surface),
// the opposite contact where the inward normal leaves the mesh, kept when it is no farther than
// the gripper opens and its outward normal lies within the friction cone around the closing line;
// `approach_directions` approaches around the closing axis (the first along the contact
// triangle's shortest edge), both finger orientations, and the depths a box face of the mesh's
// extent along the approach would get. A pose is dropped when a finger pad would hang over one
// edge of the surface, when it is the same as a pose kept before within the step (origins less
// than `step` apart and no finger point moved by `step`), or when the opened fingers or the palm
// touch the part. Deterministic; `stats`, when given, receives what happened to the candidates.
std::vector<Grasp> generate_grasps(const geometry::CompositeShape& part,
                                   const geometry::CollisionBody& part_body,
                                   const robot::GripperGeometry& gripper,
                                   const GraspGenerationOptions& options,
                                   MeshGraspStats* stats = nullptr);

// Why an explicit grasp cannot be executed, or an empty string when it can: the finger inner
// faces must each touch the part, be no wider apart than the gripper opens, and the gripper must
// not penetrate the part.
std::string check_explicit_grasp(const Grasp& grasp, const geometry::CollisionBody& part_body,
                                 const robot::GripperGeometry& gripper,
                                 const GraspGenerationOptions& options);

// What the fingers find when they close at X_PG: the closing width and the primitive they close
// on, or why the grasp cannot be executed (`problem` non-empty; see check_explicit_grasp).
struct GraspMeasurement {
  std::string problem;  // empty when the gripper can close on the part
  double width = 0.0;   // m between the part's extreme points along G's y inside the finger pads
  int primitive = -1;   // first primitive of the part between the finger pads
};
GraspMeasurement measure_grasp(const Pose& X_PG, const geometry::CollisionBody& part_body,
                               const robot::GripperGeometry& gripper,
                               const GraspGenerationOptions& options);

// The gripper as tested for a grasp of the given width, in G: both fingers opened to
// width + 2 * clearance and the palm moved `clearance` toward the fingertips, so that a gripper
// that does not touch the part keeps the clearance on every side it approaches with.
geometry::CollisionBody clearance_gripper_body(const robot::GripperGeometry& gripper, double width,
                                               double clearance);

}  // namespace tenon::scene
