#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tenon/core/math.h"
#include "tenon/execution/world.h"
#include "tenon/robot/robot_model.h"

namespace tenon::execution {

inline constexpr double kDegree = kPi / 180;

// How a robot moves between two waypoints: x, y, every joint and the gripper opening linearly,
// the base yaw along the shorter arc.
robot::RobotConfiguration interpolate(const robot::RobotConfiguration& a,
                                      const robot::RobotConfiguration& b, double s);

struct MotionOptions {
  std::uint64_t seed = 1;
  // RRT-Connect iterations (one tree extension each) before a motion counts as not found: a work
  // budget, so that the same seed gives the same motion on any machine.
  std::size_t iterations = 20000;
  int shortcut_attempts = 200;  // random shortcuts tried on a found path
  // Collision-checking resolution along a segment: at most this much base travel (m) and base
  // turn or joint motion (rad) between checked states; half of what `tenon validate` checks at.
  double base_step = 0.005;
  double angle_step = 0.5 * kDegree;
  double range = 1.5;  // RRT-Connect's longest extension, in the state space's distance
};

// The floor area the base may drive in (m).
struct DriveArea {
  double min_x = 0.0, max_x = 0.0, min_y = 0.0, max_y = 0.0;
};

struct MotionResult {
  std::vector<robot::RobotConfiguration> path;  // from the start to the goal; empty if not found
  std::string failure;                          // why not, when not found
  std::size_t iterations = 0;                   // RRT-Connect iterations used
  [[nodiscard]] bool found() const { return failure.empty(); }
};

// True if every state along the straight segment, at the options' resolution, is free.
bool segment_free(const MotionChecker& checker, const robot::RobotConfiguration& a,
                  const robot::RobotConfiguration& b, const MotionOptions& options);

// A collision-free path for the checker's robot from `from` to `to` (whose gripper opening it
// keeps): the straight segment when it is free, else OMPL's RRT-Connect over SE(2) x the arm
// joints, then shortcut. Deterministic for a seed: the sampler and the shortcuts draw from a
// generator of their own, the trees use linear nearest-neighbour search (OMPL's default structure
// draws from its process-wide generator), and the planner stops on an iteration budget.
MotionResult plan_motion(const MotionChecker& checker, const DriveArea& area,
                         const robot::RobotConfiguration& from, const robot::RobotConfiguration& to,
                         const MotionOptions& options);

// The time (s) each waypoint is reached, starting at `start`: every segment at constant velocity,
// as fast as the slowest of base travel, base turn and each joint allows.
std::vector<double> time_path(const std::vector<robot::RobotConfiguration>& path,
                              const robot::VelocityLimits& limits, double start);

}  // namespace tenon::execution
