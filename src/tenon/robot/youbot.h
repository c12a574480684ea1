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
// docs/youbot.md). Angles are URDF joint values (0 at the mechanical stops).
std::shared_ptr<const RobotModel> make_youbot(const YouBotOptions& options = {});

}  // namespace tenon::robot
