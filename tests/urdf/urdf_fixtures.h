#pragma once

#include <string>

#include "tenon/robot/chain_robot.h"
#include "tenon/robot/urdf.h"
#include "tenon/robot/youbot.h"

namespace tenon::robot::testing {

inline const std::string kRobots = std::string(TENON_SOURCE_DIR) + "/data/robots/";

// The youBot URDF as the generic model, with the closed-form model's gripper and grasp frame.
inline ChainRobotOptions youbot_chain_options() {
  ChainRobotOptions options;
  options.name = "youbot-urdf";
  options.X_TG = make_pose(Vec3(0.004, 0.0, 0.0564));
  options.gripper = {.max_opening = 0.023,
                     .finger_size = Vec3(0.014, 0.019, 0.045),
                     .finger_center_x = 0.0,
                     .finger_center_z = 0.0};
  return options;
}

inline KinematicChain youbot_chain() {
  return read_urdf(kRobots + "youbot/youbot.urdf",
                   {.base_link = "base_link", .tool_link = "arm_link_5"});
}

inline KinematicChain ur5e_chain() {
  return read_urdf(kRobots + "ur5e/ur5e.urdf", {.base_link = "base_link", .tool_link = "tool0"});
}

inline ChainRobotOptions ur5e_options() {
  ChainRobotOptions options;
  options.name = "ur5e";
  options.X_TG = make_pose(Vec3(0.0, 0.0, 0.095));
  options.gripper = {.max_opening = 0.085,
                     .finger_size = Vec3(0.02, 0.01, 0.05),
                     .finger_center_x = 0.0,
                     .finger_center_z = 0.0};
  return options;
}

// The UR5e-class arm on its omnidirectional platform, as a mobile manipulator.
inline KinematicChain ur5e_mobile_chain(const std::string& file = kRobots +
                                                                  "ur5e-mobile/ur5e-mobile.urdf") {
  return read_urdf(file, {.base_link = "base_footprint", .tool_link = "tool0"});
}

inline ChainRobotOptions ur5e_mobile_options() {
  ChainRobotOptions options = ur5e_options();
  options.name = "ur5e-mobile";
  options.base = BaseMode::kMobile;
  options.ik_restarts = 4;
  return options;
}

}  // namespace tenon::robot::testing
