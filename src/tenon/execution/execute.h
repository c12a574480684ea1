#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tenon/execution/motion.h"
#include "tenon/execution/team.h"
#include "tenon/plan/plan_document.h"
#include "tenon/scene/problem.h"

namespace tenon::execution {

// The execution semantics, as written into every execution file.
inline constexpr const char* kSemantics =
    "sequential: one robot moves at a time and the others stand still; grasp and release are "
    "instantaneous; between waypoints x, y, the joints and the gripper opening move linearly and "
    "the base yaw along the shorter arc, at constant velocity";

struct Waypoint {
  double t = 0.0;  // s from the start of the execution
  robot::RobotConfiguration q;
};

struct RobotTrack {
  PlanarPose start;
  std::vector<Waypoint> waypoints;  // the first is the start, at t = 0
};

// grasp, release, or assemble (the inputs of `operation` become its output).
struct ExecutionEvent {
  double t = 0.0;
  std::string kind;
  int robot = -1;  // -1 for assemble
  std::string operation;
  std::string input;     // the input assembly of the operation it is about
  std::string assembly;  // what is grasped or released
  std::string part;      // grasp: the part gripped
  int grasp_index = -1;  // grasp: into that part's grasps
  Pose X_PG = Pose::Identity();
};

// approach (to grasp where it lies), regrasp_approach (to take it where its producer left it),
// carry (holding it, to the operation), depart (after releasing, back to the start pose).
struct MotionRecord {
  int robot = -1;
  std::string purpose;
  std::string operation;
  std::string input;
  double start_time = 0.0;
  double end_time = 0.0;
  bool planned = true;
  std::string reason;  // why not planned
  std::size_t iterations = 0;
  std::size_t waypoints = 0;
};

struct ExecutionDocument {
  int format_version = 1;
  std::string problem_name;
  std::string problem_sha256;
  std::string plan_sha256;
  std::uint64_t seed = 0;
  robot::VelocityLimits velocity_limits;
  double makespan = 0.0;
  std::vector<RobotTrack> robots;
  std::vector<ExecutionEvent> events;
  std::vector<MotionRecord> motions;
  [[nodiscard]] int unplanned() const;
};

struct ExecutionOptions {
  MotionOptions motion;  // its seed is set per motion from `seed`
  std::uint64_t seed = 1;
};

// Refuses, with an input error that says what to give, a robot model whose motions tenon cannot
// time: a mobile base or an arm joint without a speed (an arm on a fixed mount needs no base
// speed). plan_execution calls it first.
void check_model_can_execute(const robot::RobotModel& model);

// Runs the plan in simulation: assigns the team (assign_team, which may throw InfeasibleError),
// then plans, shortens and times every motion in the schedule's order. A motion that cannot be
// planned is recorded with its reason and the robot is placed at its goal, so that the rest is
// still planned; the document then counts it as unplanned.
ExecutionDocument plan_execution(const scene::Problem& problem, const plan::PlanDocument& plan,
                                 const ExecutionOptions& options);

}  // namespace tenon::execution
