#include "tenon/execution/team.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "tenon/core/error.h"
#include "tenon/robot/robot_in_world.h"

namespace tenon::execution {

robot::RobotConfiguration stow_configuration(const robot::RobotModel& model,
                                             const PlanarPose& base) {
  robot::RobotConfiguration q;
  q.base = base;
  const auto limits = model.joint_limits();
  q.arm.size = static_cast<int>(limits.size());
  for (int j = 0; j < q.arm.size; ++j) {
    const auto& limit = limits[static_cast<std::size_t>(j)];
    q.arm[j] = 0.5 * (limit.lower + limit.upper);
  }
  q.gripper_opening = model.gripper().max_opening;
  return q;
}

namespace {

geometry::Aabb scene_box(const scene::Problem& problem) {
  geometry::Aabb box;
  for (const auto& obstacle : problem.obstacles) {
    box.extend(obstacle.body.local_aabb().transformed(obstacle.X_WB));
  }
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    for (const auto& placed : scene::operation_parts(problem, OperationId(o))) {
      box.extend(problem.part(placed.part).body.local_aabb().transformed(placed.X_WP));
    }
  }
  if (box.empty()) box.extend(Vec3::Zero());
  return box;
}

}  // namespace

std::vector<PlanarPose> start_poses(const scene::Problem& problem) {
  const robot::RobotModel& model = *problem.team.model;
  const auto mounts = model.fixed_mounts();
  if (!mounts.empty()) return {mounts.begin(), mounts.end()};
  if (!problem.team.start.empty()) return problem.team.start;
  const auto world = robot::RobotInWorld::on_floor(model, problem.floor_height);
  robot::WorldBodies bodies;
  world.world_bodies(stow_configuration(model, PlanarPose{}), bodies);
  const geometry::Aabb robot_box = bodies.robot_aabb;  // about the base at the origin, facing +x
  const geometry::Aabb scene = scene_box(problem);
  const double y = scene.min.y() - kParkingClearance - robot_box.max.y();
  const double width = robot_box.max.x() - robot_box.min.x();
  std::vector<PlanarPose> poses;
  for (int r = 0; r < problem.team.count; ++r) {
    poses.push_back({scene.min.x() - robot_box.min.x() + r * (width + kParkingGap), y, 0.0});
  }
  return poses;
}

const plan::PlannedInput& planned_input(const scene::Problem& problem,
                                        const plan::PlanDocument& plan, OperationId operation,
                                        InputIndex input) {
  const scene::Operation& op = problem.operation(operation);
  const std::string& assembly = problem.assembly(op.input(input).assembly).name;
  for (const auto& planned : plan.operations) {
    if (planned.name != op.name) continue;
    for (const auto& entry : planned.inputs) {
      if (entry.assembly == assembly) return entry;
    }
  }
  throw Error("the plan has no configuration for input '" + assembly + "' of operation '" +
                  op.name + "'; is it a plan of this problem? Check it with `tenon validate`",
              ErrorKind::kInput);
}

const plan::PlannedPair* planned_pair(const plan::PlanDocument& plan, const std::string& producer,
                                      const std::string& consumer) {
  for (const auto& pair : plan.pairs) {
    if (pair.producer == producer && pair.consumer == consumer) return &pair;
  }
  return nullptr;
}

namespace {

// The assembly tree as the schedule walks it.
class Scheduler {
 public:
  Scheduler(const scene::Problem& problem, const plan::PlanDocument& plan)
      : problem_(problem), plan_(plan), producers_(problem.operations.size()) {
    for (auto& inputs : producers_) inputs.clear();
    for (std::size_t o = 0; o < problem.operations.size(); ++o) {
      producers_[o].assign(problem.operations[o].inputs.size(), OperationId());
    }
    for (const auto& pair : problem.sequential_pairs) {
      producers_[pair.consumer.index()][pair.consumer_input.index()] = pair.producer;
    }
    start_ = start_poses(problem);
    location_ = start_;
    holding_.assign(start_.size(), std::nullopt);
  }

  TeamSchedule run() {
    for (std::size_t o = 0; o < problem_.operations.size(); ++o) {
      if (!problem_.operations[o].output.valid() ||
          !problem_.assembly(problem_.operations[o].output).consumer.valid()) {
        visit(OperationId(o));
      }
    }
    return {start_, std::move(steps_), robots_needed_};
  }

 private:
  bool transfers(OperationId producer, OperationId consumer) const {
    const auto* pair =
        planned_pair(plan_, problem_.operation(producer).name, problem_.operation(consumer).name);
    if (pair == nullptr) {
      throw Error("the plan lists no sequential pair from '" + problem_.operation(producer).name +
                      "' to '" + problem_.operation(consumer).name +
                      "'; check it with `tenon validate`",
                  ErrorKind::kInput);
    }
    return pair->transfer;
  }

  // How many robots the subtree under `operation` keeps busy at its busiest, up to and including
  // the hand-off of its output when it is regrasped.
  int need(OperationId operation) {
    if (auto found = need_.find(operation.value()); found != need_.end()) return found->second;
    int most = static_cast<int>(problem_.operation(operation).inputs.size());
    int held = 0;
    for (OperationId child : children_in_order(operation)) {
      most = std::max(most, held + need(child));
      ++held;
    }
    const OperationId consumer = problem_.assembly(problem_.operation(operation).output).consumer;
    if (consumer.valid() && !transfers(operation, consumer)) most = std::max(most, 2);
    need_[operation.value()] = most;
    return most;
  }

  std::vector<OperationId> children_in_order(OperationId operation) {
    std::vector<OperationId> children;
    for (OperationId producer : producers_[operation.index()]) {
      if (producer.valid()) children.push_back(producer);
    }
    std::stable_sort(children.begin(), children.end(),
                     [this](OperationId a, OperationId b) { return need(a) > need(b); });
    if (model_.fixed_mounts().empty()) return children;
    // Fixed arms cannot stand in for each other: a subtree whose output an arm keeps for the
    // consumer must come after every sibling subtree that needs that arm too. Of the children
    // left, the first in the order above whose keeping arm no other one needs goes next; when
    // each one's arm is needed by another, no order works and staffing says so.
    std::vector<OperationId> ordered;
    while (!children.empty()) {
      auto next = children.begin();
      for (auto candidate = children.begin(); candidate != children.end(); ++candidate) {
        const int keeper = keeping_arm(*candidate, operation);
        const bool needed_elsewhere =
            std::any_of(children.begin(), children.end(), [&](OperationId other) {
              return other != *candidate && arms_used(other).count(keeper) != 0;
            });
        if (!needed_elsewhere) {
          next = candidate;
          break;
        }
      }
      ordered.push_back(*next);
      children.erase(next);
    }
    return ordered;
  }

  // The fixed arm that holds `producer`'s output into `consumer`: the one whose mount the
  // consumer's configuration for that input stands on (whether carried on or handed over).
  int keeping_arm(OperationId producer, OperationId consumer) const {
    const auto& inputs = producers_[consumer.index()];
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      if (inputs[i] == producer) {
        return model_.arm_of(planned_input(problem_, plan_, consumer, InputIndex(i)).q.base);
      }
    }
    return -1;
  }

  // Every fixed arm the operations of the subtree under `operation` are configured on.
  std::set<int> arms_used(OperationId operation) const {
    std::set<int> arms;
    const scene::Operation& op = problem_.operation(operation);
    for (std::size_t i = 0; i < op.inputs.size(); ++i) {
      arms.insert(model_.arm_of(planned_input(problem_, plan_, operation, InputIndex(i)).q.base));
      const OperationId producer = producers_[operation.index()][i];
      if (producer.valid()) arms.merge(arms_used(producer));
    }
    return arms;
  }

  void visit(OperationId operation) {
    for (OperationId child : children_in_order(operation)) visit(child);
    steps_.push_back(staff(operation));
  }

  OperationStep staff(OperationId operation);
  void free_robot(int robot, OperationStep& step) {
    step.released.push_back(robot);
    holding_[static_cast<std::size_t>(robot)].reset();
    location_[static_cast<std::size_t>(robot)] = start_[static_cast<std::size_t>(robot)];
  }
  InputIndex consumer_input(const scene::Operation& producer) const {
    for (const auto& pair : problem_.sequential_pairs) {
      if (problem_.operation(pair.producer).name == producer.name) return pair.consumer_input;
    }
    return InputIndex(0);
  }
  int free_robot_near(const PlanarPose& where, OperationId operation, InputIndex input) const;
  // The robot that takes up an input configured with base pose `base`: for fixed arms the arm on
  // that mount (it must be free), else the free robot nearest to it.
  int free_robot_for(const PlanarPose& base, OperationId operation, InputIndex input) const;
  [[noreturn]] void fail_arm_busy(int arm, OperationId operation, InputIndex input) const;
  [[noreturn]] void fail_staffing(OperationId operation, InputIndex input) const;
  void count_busy() {
    int busy = 0;
    for (const auto& held : holding_) busy += held ? 1 : 0;
    robots_needed_ = std::max(robots_needed_, busy);
  }

  const scene::Problem& problem_;
  const plan::PlanDocument& plan_;
  const robot::RobotModel& model_ = *problem_.team.model;
  std::vector<std::vector<OperationId>> producers_;  // per operation, per input
  std::map<int, int> need_;
  std::vector<PlanarPose> start_;
  std::vector<PlanarPose> location_;
  std::vector<std::optional<std::string>> holding_;  // what each robot holds, by operation
  std::map<int, int> carrier_of_;                    // producer operation -> robot keeping it
  std::vector<OperationStep> steps_;
  int robots_needed_ = 0;
};

OperationStep Scheduler::staff(OperationId operation) {
  const scene::Operation& op = problem_.operation(operation);
  OperationStep step;
  step.operation = operation;
  for (std::size_t i = 0; i < op.inputs.size(); ++i) {
    const InputIndex input(i);
    InputTask task;
    task.input = input;
    task.producer = producers_[operation.index()][i];
    if (task.producer.valid()) {
      task.arrival = transfers(task.producer, operation) ? Arrival::kCarried : Arrival::kRegrasped;
      task.robot = carrier_of_.at(task.producer.value());
    } else {
      task.arrival = Arrival::kPicked;
      task.robot =
          free_robot_for(planned_input(problem_, plan_, operation, input).q.base, operation, input);
    }
    holding_[static_cast<std::size_t>(task.robot)] = op.name;
    location_[static_cast<std::size_t>(task.robot)] =
        planned_input(problem_, plan_, operation, input).q.base;
    step.inputs.push_back(task);
  }
  count_busy();
  const scene::Assembly& output = problem_.assembly(op.output);
  const plan::PlannedPair* pair =
      output.consumer.valid()
          ? planned_pair(plan_, op.name, problem_.operation(output.consumer).name)
          : nullptr;
  const bool hand_off = pair != nullptr && !pair->transfer;
  for (const InputTask& task : step.inputs) {
    const std::string& held = problem_.assembly(op.input(task.input).assembly).name;
    if (pair != nullptr && pair->transfer && pair->via_input == held) {
      step.carrier = task.robot;
      carrier_of_[operation.value()] = task.robot;
      continue;
    }
    if (hand_off && task.robot == step.inputs.front().robot) continue;
    free_robot(task.robot, step);
  }
  if (hand_off) {
    const int giver = step.inputs.front().robot;
    const InputIndex taken = consumer_input(op);
    if (!model_.fixed_mounts().empty()) {
      const int arm = model_.arm_of(planned_input(problem_, plan_, output.consumer, taken).q.base);
      if (arm == giver) {
        throw InfeasibleError(
            "the regrasp of '" + output.name + "' between '" + op.name + "' and '" +
            problem_.operation(output.consumer).name + "' keeps it in arm " +
            std::to_string(arm + 1) +
            " with another grasp: a hand-off needs two arms, and a regrasp within one fixed "
            "arm (setting the assembly down and grasping it again) is not supported; plan "
            "again with fewer regrasps");
      }
    }
    const int receiver =
        model_.fixed_mounts().empty()
            ? free_robot_near(location_[static_cast<std::size_t>(giver)], output.consumer, taken)
            : free_robot_for(planned_input(problem_, plan_, output.consumer, taken).q.base,
                             output.consumer, taken);
    holding_[static_cast<std::size_t>(receiver)] = op.name;
    location_[static_cast<std::size_t>(receiver)] = location_[static_cast<std::size_t>(giver)];
    step.hand_off = HandOff{giver, receiver};
    step.carrier = receiver;
    carrier_of_[operation.value()] = receiver;
    count_busy();
    free_robot(giver, step);
  }
  return step;
}

int Scheduler::free_robot_near(const PlanarPose& where, OperationId operation,
                               InputIndex input) const {
  int best = -1;
  double best_distance = 0.0;
  for (std::size_t r = 0; r < holding_.size(); ++r) {
    if (holding_[r]) continue;
    const double distance = std::hypot(location_[r].x - where.x, location_[r].y - where.y);
    if (best < 0 || distance < best_distance) {
      best = static_cast<int>(r);
      best_distance = distance;
    }
  }
  if (best < 0) fail_staffing(operation, input);
  return best;
}

int Scheduler::free_robot_for(const PlanarPose& base, OperationId operation,
                              InputIndex input) const {
  if (model_.fixed_mounts().empty()) return free_robot_near(base, operation, input);
  const int arm = model_.arm_of(base);
  const scene::Operation& op = problem_.operation(operation);
  if (arm < 0) {
    throw Error("the plan's configuration for input '" +
                    problem_.assembly(op.input(input).assembly).name + "' of operation '" +
                    op.name + "' has its base on no arm's mount; is it a plan of this problem? " +
                    "Check it with `tenon validate`",
                ErrorKind::kInput);
  }
  if (holding_[static_cast<std::size_t>(arm)]) fail_arm_busy(arm, operation, input);
  return arm;
}

void Scheduler::fail_arm_busy(int arm, OperationId operation, InputIndex input) const {
  const scene::Operation& op = problem_.operation(operation);
  throw InfeasibleError("operation '" + op.name + "' cannot be staffed: input '" +
                        problem_.assembly(op.input(input).assembly).name + "' is planned for arm " +
                        std::to_string(arm + 1) + ", which still holds its input of '" +
                        *holding_[static_cast<std::size_t>(arm)] +
                        "'; an arm on a fixed mount serves only its own mount, so this plan "
                        "cannot run in this order: plan again (a fixed arm is busy until the "
                        "operation it holds for is done)");
}

void Scheduler::fail_staffing(OperationId operation, InputIndex input) const {
  const scene::Operation& op = problem_.operation(operation);
  std::string message = "operation '" + op.name + "' cannot be staffed: input '" +
                        problem_.assembly(op.input(input).assembly).name +
                        "' needs a robot, and all " + std::to_string(holding_.size()) +
                        " robots are busy (";
  for (std::size_t r = 0; r < holding_.size(); ++r) {
    message += (r == 0 ? "" : ", ") +
               ("robot " + std::to_string(r) + " holds its input of '" + *holding_[r] + "'");
  }
  throw InfeasibleError(message + "); the plan needs at least " +
                        std::to_string(holding_.size() + 1) +
                        " robots in this order; raise robots.count");
}

}  // namespace

TeamSchedule assign_team(const scene::Problem& problem, const plan::PlanDocument& plan) {
  return Scheduler(problem, plan).run();
}

}  // namespace tenon::execution
