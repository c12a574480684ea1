#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tenon/core/ids.h"
#include "tenon/core/math.h"
#include "tenon/plan/plan_document.h"
#include "tenon/scene/problem.h"

namespace tenon::execution {

// Metres kept between the scene and the default parking row, and between parked robots.
inline constexpr double kParkingClearance = 1.0;
inline constexpr double kParkingGap = 0.5;

// The arm pose robots travel and park in: the middle of every joint's range (for the youBot,
// close to the upright candle pose), gripper open.
robot::RobotConfiguration stow_configuration(const robot::RobotModel& model,
                                             const PlanarPose& base);

// Where each robot stands before the plan runs: for arms on fixed mounts their mounts; the
// problem's `robots.start`, or else the default
// parking row: robots side by side along world x, facing +x, starting at the scene's smallest x,
// kParkingGap apart, with the row kParkingClearance in front of (at smaller y than) everything
// the scene holds (obstacles and every operation's parts).
std::vector<PlanarPose> start_poses(const scene::Problem& problem);

// How the robot of an input comes to hold it at its operation.
enum class Arrival {
  kCarried,   // it kept its grasp from the producer (a transfer) and carries the assembly on
  kPicked,    // it grasps the assembly where it lies: a part at its pick pose, a raw input in place
  kRegrasped  // it took the assembly over in a hand-off after the producer, with this input's grasp
};

struct InputTask {
  InputIndex input;
  int robot = -1;
  Arrival arrival = Arrival::kPicked;
  OperationId producer;  // invalid when the input has none
};

// A regrasp realized by hand-off: right after the producer, the giver (the robot of the
// producer's first input) holds the output up, the receiver takes it with the grasp the consumer
// needs, and the giver lets go.
struct HandOff {
  int giver = -1;
  int receiver = -1;
};

// One operation in execution order: who holds each input, then who keeps the output for the
// consumer (the transfer's robot, or the hand-off's receiver) and who lets go and drives back to
// its start pose.
struct OperationStep {
  OperationId operation;
  std::vector<InputTask> inputs;  // in the operation's input order
  std::optional<int> carrier;     // holds the output into the consumer
  std::optional<HandOff> hand_off;
  std::vector<int> released;  // in input order; the giver of a hand-off last
};

struct TeamSchedule {
  std::vector<PlanarPose> start;
  std::vector<OperationStep> steps;
  int robots_needed = 0;  // the most robots busy at once
};

// Assigns a physical robot to every variable of the plan (which must match the problem: validate
// it first). The operations run in post-order of the assembly tree, producers before their
// consumer; the producers of one operation by how many robots their subtrees need, most first
// (Sethi-Ullman order; a hand-off needs one robot more), ties in input order. A free robot is the
// one nearest (base to base) to where it is needed, ties by lowest index. Arms on fixed mounts:
// the arm of a configuration is the one on its mount (RobotModel::arm_of), and of the producers
// one whose output an arm keeps runs after the siblings that need that arm. Throws InfeasibleError
// naming the operation and input that no robot is free for, and what every robot is doing.
TeamSchedule assign_team(const scene::Problem& problem, const plan::PlanDocument& plan);

// The plan's entry for an operation's input, or an Error of kind kInput naming what is missing.
const plan::PlannedInput& planned_input(const scene::Problem& problem,
                                        const plan::PlanDocument& plan, OperationId operation,
                                        InputIndex input);
// The plan's pair from producer to consumer, or nullptr.
const plan::PlannedPair* planned_pair(const plan::PlanDocument& plan, const std::string& producer,
                                      const std::string& consumer);

}  // namespace tenon::execution
