#pragma once

#include <vector>

#include "tenon/robot/robot_model.h"

namespace tenon::robot {

// Options of the built-in KUKA youBot model (omnidirectional base, 5-DOF arm, two-finger gripper).
struct YouBotOptions {
  double max_gripper_opening = 0.023;  // m; 0.0115 per finger with the standard mounting
  bool hardware_joint_limits = false;  // driver encoder ranges instead of the URDF ranges
  double collision_padding = 0.0;      // m added to every collision box and cylinder
};

// The KUKA youBot with the kinematic and collision model of the youbot_description URDF (see
// docs/youbot.md). Angles are URDF joint values (0 at the mechanical stops), joints named
// arm_joint_1..arm_joint_5.
//
// Floor and base: the model's floor is world z = 0. base_link is base_height() = 0.084 m above it,
// so the base pose (x, y, yaw) puts base_link at X_WL = Trans(x, y, 0.084) * Rz(yaw). A scene
// whose floor is at another height places the model with robot::RobotInWorld::on_floor.
//
// Grasp frame G: origin at the centre between the finger pads, (0.004, 0, 0.0564) m in
// gripper_palm_link (= arm_link_5), axes equal to the palm axes (z approach, y closing axis).
// gripper_pose() returns X_WG.
//
// Collision bodies, in order: chassis (a box down to the floor that also covers the wheels),
// top_cover, rear_plate, front_laser, arm_link_0 (all role kBase, fixed to base_link), arm_link_1
// (cylinder) .. arm_link_5, palm (kPalm), finger_left, finger_right (kFinger). A finger body's
// frame is G moved by +-opening/2 along G's y axis, i.e. the centre of its inner face.
// collision_padding grows every dimension by the padding (each face moves out by half of it);
// the fingers grow away from their inner faces only, so the opening stays exact.
//
// inverse_kinematics() is closed form and returns every solution inside the joint limits,
// including each 2*pi shift that fits. A 5-joint arm reaches a 6-D pose only when the wrist point
// (arm_link_5 origin) and the approach lie in a vertical plane through the joint-1 axis; a pose
// off that plane by more than 1e-6 m, or an approach tilted out of it by more than 1e-9, has no
// solution. IkSolution::branch: bit 0 set = flipped (the arm plane turned by pi from the approach
// direction, the arm leaning back over its base), bit 1 set = elbow down (net elbow angle < 0).
// The gripper is symmetric, but X_WG * Rz(pi) is a different pose of G: grasp generation emits
// both finger orientations as separate grasps, so IK never swaps the fingers to help itself.
//
// base_placements() samples the base poses from which X_WG is reachable: the joint-1 axis on the
// horizontal line through the wrist point along the approach (reach sampled at distance_step over
// the feasible intervals, front and flipped branch), base yaw sampled at yaw_step over the window
// joint 1 allows; for a vertical approach the azimuth of that line is sampled at yaw_step too.
// Every returned pose has an IK solution. The order is fixed: azimuth, reach, branch, yaw.
std::shared_ptr<const RobotModel> make_youbot(const YouBotOptions& options = {});

}  // namespace tenon::robot
