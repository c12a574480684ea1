#pragma once

#include <string>
#include <vector>

#include "tenon/plan/plan_document.h"
#include "tenon/scene/problem.h"

namespace tenon::validate {

// One way a plan breaks the problem. `kind` is one of: scene (the scene itself cannot exist, see
// scene/scene_check.h), structure, grasp, joint_limits,
// gripper_pose, self_collision, floor, obstacle, part, robot_robot, transfer, count, problem_hash.
struct Violation {
  std::string kind;
  std::string operation;  // empty when not about one operation
  std::string input;      // the input assembly, when about one robot
  std::string message;
};

struct ValidationOptions {
  double position_tolerance = 1e-6;  // m, gripper pose and grasp pose
  double angle_tolerance = 1e-6;     // rad
  double joint_tolerance = 1e-9;     // rad beyond a joint limit
  // m between the gripper opening and the grasp's closing width. The planner writes the width
  // itself; 0.1 mm allows for rounding by other writers, far below any part a gripper holds.
  double opening_tolerance = 1e-4;
};

struct ValidationReport {
  std::vector<Violation> violations;
  int transfers_checked = 0;
  int configurations_checked = 0;
  [[nodiscard]] bool valid() const { return violations.empty(); }
};

// Checks a plan against its problem from first principles, with no solver state: forward
// kinematics puts every gripper on its grasp pose at the operation; joint limits hold; no robot
// collides with itself, another robot, an obstacle, the floor or a part of the operation (the held
// assembly may touch only the gripper); the gripper is opened to the grasp's closing width; every
// sequential pair of the problem is listed once and no other; every claimed transfer keeps the
// same grasp on the same part; the totals are right. Every violation is listed.
ValidationReport validate_plan(const scene::Problem& problem, const plan::PlanDocument& plan,
                               const ValidationOptions& options = {});

}  // namespace tenon::validate
