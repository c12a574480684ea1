#include "tenon/execution/execute.h"

#include <algorithm>
#include <optional>

#include "tenon/core/error.h"
#include "tenon/execution/world.h"
#include "tenon/robot/robot_in_world.h"

namespace tenon::execution {

int ExecutionDocument::unplanned() const {
  return static_cast<int>(
      std::count_if(motions.begin(), motions.end(), [](const auto& m) { return !m.planned; }));
}

namespace {

using robot::RobotConfiguration;

// What a motion is for, for its record and its exemptions.
struct MotionGoal {
  int robot = -1;
  RobotConfiguration q;
  std::string purpose;
  std::string operation;
  std::string input;
  int exempt_item = -1;  // the item grasped at the goal or released at the start
  Pose X_WG_exempt = Pose::Identity();
  double grasp_opening = 0.0;  // of an approach: the gripper's opening once it grasps
};

class Executor {
 public:
  Executor(const scene::Problem& problem, const plan::PlanDocument& plan,
           const ExecutionOptions& options)
      : problem_(problem),
        plan_(plan),
        options_(options),
        world_(robot::RobotInWorld::on_floor(*problem.team.model, problem.floor_height)),
        open_(problem.team.model->gripper().max_opening) {}

  ExecutionDocument run() {
    const TeamSchedule schedule = assign_team(problem_, plan_);
    start(schedule);
    for (const OperationStep& step : schedule.steps) execute(step);
    document_.makespan = now_;
    return std::move(document_);
  }

 private:
  void start(const TeamSchedule& schedule);
  void place_raw_inputs();
  void execute(const OperationStep& step);
  MotionGoal arrival_goal(const scene::Operation& op, OperationId operation,
                          const InputTask& task) const;
  void bring_all(const OperationStep& step);
  void arrive(WorldState& world, const MotionGoal& goal, const InputTask& task,
              std::vector<int>& placed) const;
  void complete_arrival(const scene::Operation& op, OperationId operation, const InputTask& task,
                        const MotionGoal& goal, const MotionResult& result);
  void assemble(const OperationStep& step);
  void depart_all(const OperationStep& step);
  MotionGoal departure_goal(const OperationStep& step, int robot) const;
  void let_go(WorldState& world, int robot) const;
  void release(const OperationStep& step, int robot);
  void release_event(const OperationStep& step, int robot);
  void move(const MotionGoal& goal);
  MotionResult plan_in(const WorldState& world, const MotionGoal& goal,
                       const std::vector<int>& placed);
  void apply(const MotionGoal& goal, const MotionResult& result);
  void grasp(int robot, int item, const std::string& operation, const std::string& input,
             const plan::PlannedInput& planned, double opening);
  void hand_off(const OperationStep& step);
  struct HandOffPlace {
    Pose X_WA;  // where the assembly is handed over
    RobotConfiguration giver;
    RobotConfiguration receiver;
  };
  std::optional<HandOffPlace> hand_off_place(int giver, int receiver, int item,
                                             const plan::PlannedInput& taken,
                                             const Pose& X_WA_consumer);
  std::vector<Pose> hand_off_candidates(const WorldItem& item, const Pose& X_WA_consumer, int giver,
                                        int receiver) const;
  std::optional<RobotConfiguration> grasping_configuration(const WorldState& state, int robot,
                                                           int item, const Pose& X_WG,
                                                           double opening) const;
  void record_waypoint(int robot) {
    document_.robots[static_cast<std::size_t>(robot)].waypoints.push_back(
        {now_, state_.robots[static_cast<std::size_t>(robot)].q});
  }
  // A robot that stood still since its last waypoint stood there until now: its gripper opening
  // changes at this instant, not over the time it stood.
  void hold_until_now(int robot) {
    if (document_.robots[static_cast<std::size_t>(robot)].waypoints.back().t < now_) {
      record_waypoint(robot);
    }
  }
  RobotState& robot_state(int robot) { return state_.robots[static_cast<std::size_t>(robot)]; }
  const std::string& input_name(const scene::Operation& op, InputIndex input) const {
    return problem_.assembly(op.input(input).assembly).name;
  }
  int item_of(const std::string& assembly) const {
    for (std::size_t i = 0; i < state_.items.size(); ++i) {
      if (state_.items[i].assembly == assembly && !state_.items[i].parts.empty()) {
        return static_cast<int>(i);
      }
    }
    throw Error("internal: assembly '" + assembly + "' is nowhere in the world");
  }

  const scene::Problem& problem_;
  const plan::PlanDocument& plan_;
  const ExecutionOptions& options_;
  const robot::RobotInWorld world_;
  const double open_;
  WorldState state_;
  DriveArea area_;
  std::vector<PlanarPose> start_;
  ExecutionDocument document_;
  double now_ = 0.0;
  std::uint64_t motions_ = 0;
  std::vector<int> placed_items_;  // the items already brought to the current operation
};

void Executor::start(const TeamSchedule& schedule) {
  start_ = schedule.start;
  document_.seed = options_.seed;
  document_.problem_name = problem_.name;
  document_.problem_sha256 = plan_.problem_sha256;
  document_.velocity_limits = problem_.team.model->velocity_limits();
  geometry::Aabb box;
  for (const auto& pose : start_) {
    state_.robots.push_back({stow_configuration(*problem_.team.model, pose), -1});
    document_.robots.push_back({pose, {}});
    record_waypoint(static_cast<int>(state_.robots.size()) - 1);
    box.extend(Vec3(pose.x, pose.y, 0));
  }
  for (const auto& obstacle : problem_.obstacles) {
    box.extend(obstacle.body.local_aabb().transformed(obstacle.X_WB));
  }
  for (const auto& planned : plan_.operations) {
    for (const auto& input : planned.inputs) box.extend(Vec3(input.q.base.x, input.q.base.y, 0));
  }
  const double margin = 2.0;  // m: room to drive around everything
  area_ = {box.min.x() - margin, box.max.x() + margin, box.min.y() - margin, box.max.y() + margin};
  place_raw_inputs();
}

// Every input no operation produces lies at its place from the start: a part at its pick pose.
void Executor::place_raw_inputs() {
  for (const auto& [operation, index] : scene::unproduced_inputs(problem_)) {
    const scene::Operation& op = problem_.operation(operation);
    const scene::OperationInput& input = op.input(index);
    const scene::Assembly& assembly = problem_.assembly(input.assembly);
    WorldItem item{assembly.name, {}, {}};
    for (const auto& placed : assembly.parts) {
      item.parts.emplace_back(placed.part, op.X_WO * input.X_OI * placed.X_AP);
    }
    state_.items.push_back(std::move(item));
  }
}

void Executor::execute(const OperationStep& step) {
  bring_all(step);
  assemble(step);
  depart_all(step);
}

MotionGoal Executor::arrival_goal(const scene::Operation& op, OperationId operation,
                                  const InputTask& task) const {
  const plan::PlannedInput& planned = planned_input(problem_, plan_, operation, task.input);
  const std::string& input = input_name(op, task.input);
  MotionGoal goal{task.robot, planned.q, "carry", op.name, input, -1, Pose::Identity()};
  if (task.arrival == Arrival::kPicked) {
    goal.purpose = "approach";
    goal.q.gripper_opening = open_;
    goal.exempt_item = item_of(input);
    goal.X_WG_exempt = world_.gripper_pose(planned.q);
    goal.grasp_opening = planned.q.gripper_opening;
  }
  return goal;
}

// The world as it is once `task`'s robot stands at its goal holding its input.
void Executor::arrive(WorldState& world, const MotionGoal& goal, const InputTask& task,
                      std::vector<int>& placed) const {
  RobotState& robot = world.robots[static_cast<std::size_t>(goal.robot)];
  const Pose X_WG_before = world_.gripper_pose(robot.q);
  const double opening = robot.q.gripper_opening;
  robot.q = goal.q;
  robot.q.gripper_opening = opening;
  if (task.arrival == Arrival::kPicked) {
    robot.held_item = goal.exempt_item;
    robot.q.gripper_opening = goal.grasp_opening;
    return;
  }
  if (robot.held_item < 0) return;
  const Pose X_move = world_.gripper_pose(robot.q) * X_WG_before.inverse();
  for (auto& entry : world.items[static_cast<std::size_t>(robot.held_item)].parts) {
    entry.second = X_move * entry.second;
  }
  placed.push_back(robot.held_item);
}

// The arrival order: backward, as late as it can be. Of the inputs still to arrive, the last one
// is the latest in input order whose motion is found with all the others already in place; its
// path, planned in exactly the world it will meet, is kept, and the rest is ordered the same way.
// Adding robots can only block a motion, never free one, so when any order lets every robot in,
// this one does (up to the motion planner's own misses). When no input left can arrive last, the
// latest one is recorded as not planned.
void Executor::bring_all(const OperationStep& step) {
  const scene::Operation& op = problem_.operation(step.operation);
  std::vector<std::size_t> remaining(step.inputs.size());
  for (std::size_t k = 0; k < remaining.size(); ++k) remaining[k] = k;
  std::vector<MotionGoal> goals;
  for (const InputTask& task : step.inputs) {
    goals.push_back(arrival_goal(op, step.operation, task));
  }
  std::vector<std::pair<std::size_t, MotionResult>> backwards;
  while (!remaining.empty()) {
    std::optional<std::pair<std::size_t, MotionResult>> chosen;
    for (auto candidate = remaining.rbegin(); candidate != remaining.rend(); ++candidate) {
      WorldState world = state_;
      std::vector<int> placed;
      for (std::size_t other : remaining) {
        if (other != *candidate) arrive(world, goals[other], step.inputs[other], placed);
      }
      MotionResult result = plan_in(world, goals[*candidate], placed);
      const bool found = result.found();
      if (found || !chosen) chosen.emplace(*candidate, std::move(result));
      if (found) break;
    }
    remaining.erase(std::find(remaining.begin(), remaining.end(), chosen->first));
    backwards.push_back(std::move(*chosen));
  }
  for (auto entry = backwards.rbegin(); entry != backwards.rend(); ++entry) {
    const InputTask& task = step.inputs[entry->first];
    complete_arrival(op, step.operation, task, goals[entry->first], entry->second);
  }
}

void Executor::complete_arrival(const scene::Operation& op, OperationId operation,
                                const InputTask& task, const MotionGoal& goal,
                                const MotionResult& result) {
  apply(goal, result);
  if (task.arrival == Arrival::kPicked) {
    const plan::PlannedInput& planned = planned_input(problem_, plan_, operation, task.input);
    grasp(task.robot, goal.exempt_item, op.name, goal.input, planned, planned.q.gripper_opening);
    return;
  }
  placed_items_.push_back(robot_state(task.robot).held_item);
}

void Executor::grasp(int robot, int item, const std::string& operation, const std::string& input,
                     const plan::PlannedInput& planned, double opening) {
  RobotState& state = robot_state(robot);
  hold_until_now(robot);
  state.q.gripper_opening = opening;
  state.held_item = item;
  state_.items[static_cast<std::size_t>(item)].holders.push_back(robot);
  record_waypoint(robot);
  document_.events.push_back({now_, "grasp", robot, operation, input,
                              state_.items[static_cast<std::size_t>(item)].assembly, planned.part,
                              planned.grasp_index.value(), planned.X_PG});
}

void Executor::move(const MotionGoal& goal) {
  apply(goal, plan_in(state_, goal, placed_items_));
}

// Plans the goal's motion in `world`, with `placed` the items already brought to the operation.
MotionResult Executor::plan_in(const WorldState& world, const MotionGoal& goal,
                               const std::vector<int>& placed) {
  const RobotState& state = world.robots[static_cast<std::size_t>(goal.robot)];
  MotionChecker checker(problem_, world_, world, goal.robot, goal.exempt_item, goal.X_WG_exempt);
  if (goal.purpose == "carry" || goal.purpose == "hand_off_carry") {
    checker.allow_contact_near(placed, world_.gripper_pose(goal.q));
    checker.allow_lift_off(world_.gripper_pose(state.q));
  }
  MotionOptions motion = options_.motion;
  motion.seed = options_.seed * 0x100000001b3ULL + motions_++;
  return plan_motion(checker, area_, state.q, goal.q, motion);
}

// Records the motion planned from where the goal's robot stands now, and moves it there.
void Executor::apply(const MotionGoal& goal, const MotionResult& result) {
  RobotState& state = robot_state(goal.robot);
  const Pose X_WG_before = world_.gripper_pose(state.q);
  MotionRecord record{goal.robot, goal.purpose, goal.operation, goal.input,        now_,
                      now_,       true,         result.failure, result.iterations, 0};
  RobotConfiguration target = goal.q;
  target.gripper_opening = state.q.gripper_opening;
  hold_until_now(goal.robot);  // the motion starts now
  if (result.found()) {
    const auto times = time_path(result.path, document_.velocity_limits, now_);
    for (std::size_t k = 1; k < result.path.size(); ++k) {
      document_.robots[static_cast<std::size_t>(goal.robot)].waypoints.push_back(
          {times[k], result.path[k]});
    }
    now_ = times.back();
    record.waypoints = result.path.size();
  } else {
    record.planned = false;
  }
  state.q = target;
  if (!result.found()) record_waypoint(goal.robot);  // placed at the goal, so the rest goes on
  record.end_time = now_;
  document_.motions.push_back(record);
  if (state.held_item >= 0) {
    const Pose X_GW_move = world_.gripper_pose(state.q) * X_WG_before.inverse();
    for (auto& entry : state_.items[static_cast<std::size_t>(state.held_item)].parts) {
      entry.second = X_GW_move * entry.second;
    }
  }
}

void Executor::assemble(const OperationStep& step) {
  const scene::Operation& op = problem_.operation(step.operation);
  WorldItem output{problem_.assembly(op.output).name, {}, {}};
  for (const InputTask& task : step.inputs) {
    const scene::OperationInput& input = op.input(task.input);
    for (const auto& placed : problem_.assembly(input.assembly).parts) {
      output.parts.emplace_back(placed.part, op.X_WO * input.X_OI * placed.X_AP);
    }
    RobotState& holder = robot_state(task.robot);
    WorldItem& held = state_.items[static_cast<std::size_t>(holder.held_item)];
    held.parts.clear();
    held.holders.clear();
    output.holders.push_back(task.robot);
  }
  state_.items.push_back(std::move(output));
  for (const InputTask& task : step.inputs) {
    robot_state(task.robot).held_item = static_cast<int>(state_.items.size()) - 1;
  }
  placed_items_.clear();
  document_.events.push_back(
      {now_, "assemble", -1, op.name, "", problem_.assembly(op.output).name, "", -1, {}});
}

// The departure order: forward, as early as it can be. Of the robots still to let go (the giver
// of a hand-off last, the transfer's robot staying), the first to leave is the earliest in
// input order whose way out is found with the others still standing; fewer robots standing can
// only make a way out easier, so the later ones are tried again after each departure. When none
// can leave, the earliest is recorded as not planned.
void Executor::depart_all(const OperationStep& step) {
  std::vector<int> remaining;
  for (int robot : step.released) {
    if (!(step.hand_off && step.hand_off->giver == robot)) remaining.push_back(robot);
  }
  while (!remaining.empty()) {
    std::optional<std::pair<int, MotionResult>> chosen;
    for (int candidate : remaining) {
      WorldState world = state_;
      let_go(world, candidate);
      MotionResult result = plan_in(world, departure_goal(step, candidate), {});
      const bool found = result.found();
      if (found || !chosen) chosen.emplace(candidate, std::move(result));
      if (found || remaining.size() == 1) break;
    }
    remaining.erase(std::find(remaining.begin(), remaining.end(), chosen->first));
    const MotionGoal goal = departure_goal(step, chosen->first);
    release_event(step, chosen->first);
    apply(goal, chosen->second);
  }
  if (step.hand_off) hand_off(step);
}

void Executor::let_go(WorldState& world, int robot) const {
  RobotState& state = world.robots[static_cast<std::size_t>(robot)];
  auto& holders = world.items[static_cast<std::size_t>(state.held_item)].holders;
  holders.erase(std::remove(holders.begin(), holders.end(), robot), holders.end());
  state.held_item = -1;
  state.q.gripper_opening = open_;
}

// Back to its start pose, from where it lets go of what it held.
MotionGoal Executor::departure_goal(const OperationStep& step, int robot) const {
  const scene::Operation& op = problem_.operation(step.operation);
  const RobotState& state = state_.robots[static_cast<std::size_t>(robot)];
  std::string input;
  for (const InputTask& task : step.inputs) {
    if (task.robot == robot) input = input_name(op, task.input);
  }
  const RobotConfiguration home =
      stow_configuration(*problem_.team.model, start_[static_cast<std::size_t>(robot)]);
  return {robot, home, "depart", op.name, input, state.held_item, world_.gripper_pose(state.q)};
}

void Executor::release(const OperationStep& step, int robot) {
  const MotionGoal goal = departure_goal(step, robot);
  release_event(step, robot);
  move(goal);
}

void Executor::release_event(const OperationStep& step, int robot) {
  const scene::Operation& op = problem_.operation(step.operation);
  RobotState& state = robot_state(robot);
  const int item = state.held_item;
  hold_until_now(robot);
  let_go(state_, robot);
  record_waypoint(robot);
  std::string input;
  for (const InputTask& task : step.inputs) {
    if (task.robot == robot) input = input_name(op, task.input);
  }
  document_.events.push_back({now_,
                              "release",
                              robot,
                              op.name,
                              input,
                              state_.items[static_cast<std::size_t>(item)].assembly,
                              "",
                              -1,
                              {}});
}

void Executor::hand_off(const OperationStep& step) {
  const scene::Operation& op = problem_.operation(step.operation);
  const scene::Assembly& output = problem_.assembly(op.output);
  const scene::Operation& next = problem_.operation(output.consumer);
  InputIndex input;
  for (std::size_t i = 0; i < next.inputs.size(); ++i) {
    if (next.inputs[i].assembly == op.output) input = InputIndex(i);
  }
  const plan::PlannedInput& taken = planned_input(problem_, plan_, output.consumer, input);
  const auto [giver, receiver] = *step.hand_off;
  const int item = robot_state(giver).held_item;
  // Where the item's frame (its first part) will be at the consumer.
  const auto& first = state_.items[static_cast<std::size_t>(item)].parts.front().first;
  Pose X_WA_consumer = next.X_WO * next.input(input).X_OI;
  for (const auto& placed : output.parts) {
    if (placed.part == first) X_WA_consumer = X_WA_consumer * placed.X_AP;
  }
  if (auto place = hand_off_place(giver, receiver, item, taken, X_WA_consumer)) {
    move({giver, place->giver, "hand_off_carry", op.name, output.name, -1, Pose::Identity()});
    RobotConfiguration approach = place->receiver;
    approach.gripper_opening = open_;
    move({receiver, approach, "hand_off_approach", op.name, output.name, item,
          world_.gripper_pose(approach)});
  } else {
    document_.motions.push_back(
        {receiver, "hand_off_approach", op.name, output.name, now_, now_, false,
         "no hand-off found for the regrasp of '" + output.name + "' between '" + op.name +
             "' and '" + next.name + "': no pose tried lets robot " + std::to_string(giver) +
             " hold it with its grasp while robot " + std::to_string(receiver) +
             " takes it with the grasp '" + next.name + "' needs",
         0, 0});
    robot_state(receiver).q = taken.q;  // placed holding it at the consumer, so the rest goes on
    record_waypoint(receiver);
    auto& parts = state_.items[static_cast<std::size_t>(item)].parts;
    parts.clear();
    for (const auto& placed : output.parts) {
      parts.emplace_back(placed.part, next.X_WO * next.input(input).X_OI * placed.X_AP);
    }
  }
  grasp(receiver, item, next.name, output.name, taken, taken.q.gripper_opening);
  release(step, giver);
}

std::optional<Executor::HandOffPlace> Executor::hand_off_place(int giver, int receiver, int item,
                                                               const plan::PlannedInput& taken,
                                                               const Pose& X_WA_consumer) {
  const WorldItem& held = state_.items[static_cast<std::size_t>(item)];
  const auto part = problem_.find_part(taken.part);
  const Pose X_WA = held.parts.front().second;  // the item's frame: its first part
  const Pose X_WG_giver = world_.gripper_pose(robot_state(giver).q);
  for (const Pose& X_WA_new : hand_off_candidates(held, X_WA_consumer, giver, receiver)) {
    const Pose X_moved = X_WA_new * X_WA.inverse();
    const auto q_giver = grasping_configuration(state_, giver, -1, X_moved * X_WG_giver,
                                                robot_state(giver).q.gripper_opening);
    if (!q_giver) continue;
    WorldState there = state_;
    there.robots[static_cast<std::size_t>(giver)].q = *q_giver;
    Pose X_WG_receiver = Pose::Identity();
    for (auto& [id, X_WP] : there.items[static_cast<std::size_t>(item)].parts) {
      X_WP = X_moved * X_WP;
      if (part && id == *part) X_WG_receiver = X_WP * taken.X_PG;
    }
    if (auto q = grasping_configuration(there, receiver, item, X_WG_receiver, open_)) {
      q->gripper_opening = taken.q.gripper_opening;
      return HandOffPlace{X_WA_new, *q_giver, *q};
    }
  }
  return std::nullopt;
}

// Poses of the item's frame to try: beside where it is and where it stands, its lowest point a
// little above the floor, as it is now or as the consumer holds it (turned about the vertical in
// quarter turns).
std::vector<Pose> Executor::hand_off_candidates(const WorldItem& item, const Pose& X_WA_consumer,
                                                int giver, int receiver) const {
  const Pose X_WA = item.parts.front().second;
  std::vector<Mat3> rotations{X_WA.linear()};
  for (int k = 0; k < 4; ++k) rotations.push_back(rot_z(k * kPi / 2) * X_WA_consumer.linear());
  // Then tipped over, so that two grasps from the same side of the item can come from opposite
  // sides of it (from above, say), where two robots have room.
  for (const Mat3& upright : {Mat3(X_WA.linear()), Mat3(X_WA_consumer.linear())}) {
    for (const double angle : {kPi / 2, -kPi / 2, kPi}) {
      rotations.push_back(rot_x(angle) * upright);
      rotations.push_back(rot_y(angle) * upright);
    }
  }
  std::vector<Pose> poses;
  if (!problem_.team.model->fixed_mounts().empty()) {
    // Arms on fixed mounts meet between their mounts: first poses there, at the height the item
    // is held at now and above it, then the ones around where it is.
    const PlanarPose& a = start_[static_cast<std::size_t>(giver)];
    const PlanarPose& b = start_[static_cast<std::size_t>(receiver)];
    for (const Mat3& rotation : rotations) {
      for (const double between : {0.5, 0.4, 0.6}) {
        for (const double rise : {0.0, 0.1, 0.2, 0.3}) {
          const Vec3 at(a.x + between * (b.x - a.x), a.y + between * (b.y - a.y),
                        X_WA.translation().z() + rise);
          poses.push_back(make_pose(at, rotation));
        }
      }
    }
  }
  for (const Mat3& rotation : rotations) {
    double bottom = 1e300;  // of the turned item, relative to its frame's height
    for (const auto& [id, X_WP] : item.parts) {
      const Pose X_AP = X_WA.inverse() * X_WP;
      const Pose X_turned = make_pose(Vec3::Zero(), rotation) * X_AP;
      bottom = std::min(bottom, problem_.part(id).body.local_aabb().transformed(X_turned).min.z());
    }
    for (const double clearance : {0.05, 0.15, 0.25, 0.35, 0.45}) {
      for (const double distance : {0.0, 0.8, 1.4}) {
        for (int k = 0; k < (distance == 0.0 ? 1 : 8); ++k) {
          const double angle = k * kPi / 4;
          const Vec3 at(X_WA.translation().x() + distance * std::cos(angle),
                        X_WA.translation().y() + distance * std::sin(angle),
                        problem_.floor_height + clearance - bottom);
          poses.push_back(make_pose(at, rotation));
        }
      }
    }
  }
  // Last, where the item is (the giver stays) and where the consumer holds it (the receiver
  // takes it at its planned configuration): for a large assembly in a crowded cell, where no
  // pose in the air nearby admits both robots.
  poses.push_back(X_WA);
  poses.push_back(X_WA_consumer);
  return poses;
}

std::optional<RobotConfiguration> Executor::grasping_configuration(const WorldState& state,
                                                                   int robot, int item,
                                                                   const Pose& X_WG,
                                                                   double opening) const {
  const robot::RobotModel& model = *problem_.team.model;
  const Pose X_RG = world_.X_RW() * X_WG;
  const MotionChecker checker(problem_, world_, state, robot, item, X_WG);
  const robot::BasePlacementResolution resolution{problem_.discretization.base_distance_step,
                                                  problem_.discretization.base_yaw_step};
  for (const PlanarPose& base : model.base_placements(X_RG, resolution)) {
    if (!model.fixed_mounts().empty() && model.arm_of(base) != robot) continue;  // not its mount
    for (const robot::IkSolution& solution : model.inverse_kinematics(X_RG, base)) {
      const RobotConfiguration q{base, solution.arm, opening};
      if (checker.free(q)) return q;
    }
  }
  return std::nullopt;
}

}  // namespace

// What the motion planner relies on: a speed for every axis that moves, to time paths (an arm on
// a fixed mount never moves its base, so it needs no base speed).
void check_model_can_execute(const robot::RobotModel& model) {
  const robot::VelocityLimits limits = model.velocity_limits();
  if (model.fixed_mounts().empty() &&
      (!(limits.base_speed > 0.0) || !(limits.base_yaw_rate > 0.0))) {
    throw Error("robot model '" + std::string(model.name()) +
                    "' gives no top speed or turning rate for its base, which timing a motion "
                    "needs; give the robot's base_speed (m/s) and base_yaw_rate (rad/s)",
                ErrorKind::kInput);
  }
  const auto joints = model.joint_limits();
  for (int j = 0; j < limits.joint_speed.size; ++j) {
    if (!(limits.joint_speed[j] > 0.0)) {
      throw Error("robot model '" + std::string(model.name()) + "' gives no speed for arm joint '" +
                      joints[static_cast<std::size_t>(j)].name +
                      "', which timing a motion needs; give the joint's <limit velocity> in the "
                      "URDF (rad/s)",
                  ErrorKind::kInput);
    }
  }
}

ExecutionDocument plan_execution(const scene::Problem& problem, const plan::PlanDocument& plan,
                                 const ExecutionOptions& options) {
  check_model_can_execute(*problem.team.model);
  return Executor(problem, plan, options).run();
}

}  // namespace tenon::execution
