#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tenon/core/ids.h"
#include "tenon/core/stop.h"
#include "tenon/geometry/shape.h"
#include "tenon/robot/robot_model.h"
#include "tenon/scene/problem.h"

namespace tenon::domain {

// One value of a variable o x_a: a robot configuration grasping input a during operation o, with
// the identity of the grasp it realizes (transfer constraints compare these).
struct Value {
  robot::RobotConfiguration q;
  PartId part;    // the part of the input assembly the gripper holds
  GraspId grasp;  // index into that part's grasps
  int arm = -1;   // the fixed arm whose mount q.base is (RobotModel::arm_of); -1 for mobile robots

  [[nodiscard]] scene::GraspIdentity identity() const { return {part, grasp, arm}; }
};

// Why candidate configurations were rejected. A candidate is counted once, under the first check
// it fails, in the order of the fields below.
struct DomainStats {
  std::size_t grasps = 0;              // grasps of the input assembly (after blocking by its parts)
  std::size_t unreachable_grasps = 0;  // grasps no base pose reaches ("out of reach")
  std::size_t configurations = 0;      // configurations from the base-placement family and IK
  std::size_t self_collision = 0;
  std::size_t floor = 0;
  std::vector<std::pair<std::string, std::size_t>> obstacles;  // per obstacle, by name
  std::vector<std::pair<std::string, std::size_t>> parts;      // other inputs' parts, by name
  std::size_t held_assembly = 0;  // arm or base through the assembly it holds
  std::size_t accepted = 0;

  // Candidates = configurations + unreachable grasps (each counted as one candidate).
  [[nodiscard]] std::size_t candidates() const { return configurations + unreachable_grasps; }
  // "0 of 1840 candidates; 1240 out of reach, 600 collide with obstacle 'shelf'".
  [[nodiscard]] std::string summary() const;
};

// V(o x_a): the domain of one variable.
struct Variable {
  VariableId id;
  OperationId operation;
  InputIndex input;     // into the operation's inputs
  AssemblyId assembly;  // the input assembly a
  std::string name;     // "operation/assembly", for messages
  std::vector<Value> values;
  DomainStats stats;
  // The world AABB of each value's whole robot, for the broad phase of the robot-robot collision
  // query. Body poses are not kept: BodyPoseCache recomputes them for the narrow phase.
  std::vector<geometry::Aabb> robot_aabbs;
};

struct DomainOptions {
  // Sampling resolution; the problem's own when not set.
  std::optional<scene::Discretization> discretization;
  int threads = 0;  // 0: one per hardware core
  // Base poses tried per grasp at most, taken evenly from the sampled family in its order. A
  // top-down grasp's family has three parameters and tens of thousands of members at the default
  // steps; this keeps every grasp's share of the domain comparable. 0: no limit.
  std::size_t max_base_poses_per_grasp = 400;
  StopConditionPtr stop;  // may be null
  // Told after each variable is built (variables built so far, all variables); called from the
  // building threads, one call at a time. May be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

// All variables of a problem, in operation order then input order.
struct Domains {
  std::vector<Variable> variables;
  std::vector<std::vector<VariableId>> of_operation;  // indexed by OperationId
  std::size_t bodies_per_robot = 0;
  double floor_height = 0.0;  // the problem's, where the robots stand (m)
  bool complete = true;       // false if building stopped early

  [[nodiscard]] const Variable& variable(VariableId id) const { return variables.at(id.index()); }
  // The variable o x_a of input a of operation o.
  [[nodiscard]] VariableId variable_of(OperationId operation, InputIndex input) const {
    return of_operation.at(operation.index()).at(input.index());
  }
  [[nodiscard]] std::size_t total_values() const;
  // Variables with an empty domain.
  [[nodiscard]] std::vector<VariableId> empty_variables() const;
};

// Builds every domain: for each grasp of the input, the gripper's world pose at the operation, base
// poses sampled from the reaching family, IK for each, keeping configurations inside joint limits
// and free of self-collision and of collision with obstacles, the floor and every part of the
// operation (the held assembly may touch only the gripper). Deterministic; variables are built in
// parallel.
Domains build_domains(const scene::Problem& problem, const DomainOptions& options);

}  // namespace tenon::domain
