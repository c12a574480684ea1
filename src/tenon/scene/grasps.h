#pragma once

#include <string>
#include <vector>

#include "tenon/geometry/shape.h"
#include "tenon/robot/robot_model.h"
#include "tenon/scene/problem.h"

namespace tenon::scene {

struct GraspGenerationOptions {
  double step = 0.01;          // m between sampled grasp positions along a face
  double clearance = 0.001;    // m: the gripper, opened this much wider on each side, must not
                               // touch the part; the palm must keep this distance too
  double min_finger_overlap = 0.01;  // m of finger pad that must lie on the face along approach
};

// Parallel-jaw grasps of a part: for each box or cylinder primitive, fingers closing across two
// opposite faces no farther apart than the gripper opens, approach perpendicular to the closing
// axis, positions sampled along the faces at `step`; a grasp whose palm or fingers (opened by the
// clearance) would penetrate any primitive of the part is dropped. Mesh primitives get no
// generated grasps (give explicit grasps instead).
std::vector<Grasp> generate_grasps(const geometry::CompositeShape& part,
                                   const geometry::CollisionBody& part_body,
                                   const robot::GripperGeometry& gripper,
                                   const GraspGenerationOptions& options);

// Why an explicit grasp cannot be executed, or an empty string when it can: the finger inner
// faces must each touch the part, be no wider apart than the gripper opens, and the gripper must
// not penetrate the part.
std::string check_explicit_grasp(const Grasp& grasp, const geometry::CollisionBody& part_body,
                                 const robot::GripperGeometry& gripper,
                                 const GraspGenerationOptions& options);

}  // namespace tenon::scene
