// The execution planner: the team's start poses, the assignment of robots to a plan's variables,
// and the motions between the planned configurations, on real problems and real plans.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include "cli/run_tenon.h"
#include "tenon/core/error.h"
#include "tenon/execution/execute.h"
#include "tenon/execution/execution_json.h"
#include "tenon/execution/hand_off_timing.h"
#include "tenon/execution/team.h"
#include "tenon/io/problem_writer.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/plan_json.h"
#include "tenon/robot/robot_in_world.h"

namespace tenon::execution {
namespace {

using tenon::testing::run_tenon;
using tenon::testing::TempFolder;

const std::string kSource = TENON_SOURCE_DIR;

struct Planned {
  scene::Problem problem;
  plan::PlanDocument plan;
};

// The problem and the plan `tenon plan` makes of it (default planner and seed).
Planned plan_of(const std::string& problem_file, const TempFolder& folder) {
  const std::string plan_file = (folder.path() / "plan.json").string();
  const auto result = run_tenon({"plan", problem_file, "--out", plan_file});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return {io::load_problem(problem_file), plan::read_plan_file(plan_file)};
}

TEST(StartPoses, DefaultParkingRowIsClearOfTheSceneAndOfEachOther) {
  const auto problem = io::load_problem(kSource + "/examples/chair.yaml");
  const auto poses = start_poses(problem);
  ASSERT_EQ(poses.size(), 4u);
  const auto world = robot::RobotInWorld::on_floor(*problem.team.model, problem.floor_height);
  std::vector<geometry::Aabb> boxes;
  for (const auto& pose : poses) {
    robot::WorldBodies bodies;
    world.world_bodies(stow_configuration(*problem.team.model, pose), bodies);
    for (const auto& obstacle : problem.obstacles) {
      EXPECT_FALSE(
          bodies.robot_aabb.overlaps(obstacle.body.local_aabb().transformed(obstacle.X_WB)))
          << obstacle.name;
    }
    for (const auto& other : boxes) EXPECT_FALSE(bodies.robot_aabb.overlaps(other));
    boxes.push_back(bodies.robot_aabb);
  }
}

TEST(StartPoses, ProblemFileGivesThem) {
  const auto problem = io::load_problem_from_string(
      "tenon: 1\nrobots: {model: youbot, count: 2, start: [{x: 1, y: 2, yaw_deg: 90}, {x: -1, "
      "y: 0}]}\nparts:\n  - {name: p, shapes: [{box: [0.02, 0.02, 0.02]}]}\noperations:\n  - "
      "{name: pick_p, pick: p, pose: {xyz: [0, 0, 0.01]}}\n",
      "start.yaml");
  const auto poses = start_poses(problem);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_DOUBLE_EQ(poses[0].x, 1.0);
  EXPECT_DOUBLE_EQ(poses[0].y, 2.0);
  EXPECT_NEAR(poses[0].yaw, kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(poses[1].x, -1.0);
  // The writer keeps them.
  const auto again = io::load_problem_from_string(io::to_yaml(problem), "again.yaml");
  ASSERT_EQ(again.team.start.size(), 2u);
  EXPECT_DOUBLE_EQ(again.team.start[0].yaw, poses[0].yaw);
  EXPECT_DOUBLE_EQ(again.team.start[1].y, 0.0);
}

TEST(StartPoses, WrongCountIsRefusedAtItsLine) {
  try {
    io::load_problem_from_string(
        "tenon: 1\nrobots: {model: youbot, count: 2, start: [{x: 1, y: 2}]}\nparts: []\n"
        "operations: []\n",
        "start.yaml");
    FAIL() << "accepted one start pose for two robots";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(error.what()).find("start.yaml:2"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("1 poses for a team of 2"), std::string::npos)
        << error.what();
  }
}

TEST(Team, SmallPairEveryVariableStaffedTransfersKeepTheirRobot) {
  TempFolder folder;
  const auto [problem, plan] = plan_of(kSource + "/tests/data/small_pair.yaml", folder);
  const TeamSchedule schedule = assign_team(problem, plan);
  ASSERT_EQ(schedule.steps.size(), problem.operations.size());
  std::set<std::string> done;
  std::map<std::string, int> carrier;  // producer -> robot holding its output
  for (const auto& step : schedule.steps) {
    const auto& op = problem.operation(step.operation);
    std::set<int> robots;
    for (const auto& task : step.inputs) {
      EXPECT_TRUE(robots.insert(task.robot).second) << "a robot in two places at " << op.name;
      if (task.producer.valid()) {
        const auto& producer = problem.operation(task.producer).name;
        EXPECT_TRUE(done.count(producer)) << producer << " runs after " << op.name;
        EXPECT_EQ(task.robot, carrier.at(producer)) << op.name;
      }
    }
    if (step.carrier) carrier[op.name] = *step.carrier;
    done.insert(op.name);
  }
  EXPECT_LE(schedule.robots_needed, problem.team.count);
}

TEST(Team, TooSmallTeamNamesTheOperation) {
  TempFolder folder;
  auto [problem, plan] = plan_of(kSource + "/tests/data/small_pair.yaml", folder);
  problem.team.count = 1;  // the join needs two robots at once
  try {
    assign_team(problem, plan);
    FAIL() << "one robot staffed an operation of two inputs";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::kInfeasible);
    EXPECT_NE(std::string(error.what()).find("cannot be staffed"), std::string::npos)
        << error.what();
  }
}

void expect_refused(const scene::Problem& problem, const std::string& fragment) {
  try {
    check_model_can_execute(*problem.team.model);
    FAIL() << "the robots of '" << problem.name << "' were accepted";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
  }
}

TEST(ExecutableModels, MobileRobotsWithSpeedsAndFixedArmsAreAcceptedMissingSpeedsRefused) {
  EXPECT_NO_THROW(
      check_model_can_execute(*io::load_problem(kSource + "/examples/chair.yaml").team.model));
  const std::string urdf_chair = kSource + "/examples/chair-urdf.yaml";
  EXPECT_NO_THROW(check_model_can_execute(*io::load_problem(urdf_chair).team.model));
  // Fixed arms never move their base, so they need no base speed.
  EXPECT_NO_THROW(
      check_model_can_execute(*io::load_problem(kSource + "/examples/cell-arms.yaml").team.model));

  std::string text = tenon::testing::slurp(urdf_chair);
  const std::string speed = "  base_speed: 0.8\n";
  ASSERT_NE(text.find(speed), std::string::npos);
  text.erase(text.find(speed), speed.size());
  expect_refused(io::load_problem_from_string(text, urdf_chair), "base_speed (m/s)");
}

TEST(Execution, SmallPairAllMotionsPlannedAndSameSeedSameFile) {
  TempFolder folder;
  const auto [problem, plan] = plan_of(kSource + "/tests/data/small_pair.yaml", folder);
  ExecutionOptions options;
  options.seed = 7;
  const auto first = plan_execution(problem, plan, options);
  EXPECT_EQ(first.unplanned(), 0);
  EXPECT_GT(first.makespan, 0.0);
  EXPECT_EQ(to_json_text(first), to_json_text(plan_execution(problem, plan, options)));
  // One robot moves at a time: the motions follow one another.
  for (std::size_t m = 1; m < first.motions.size(); ++m) {
    EXPECT_GE(first.motions[m].start_time, first.motions[m - 1].end_time - 1e-12);
  }
}

// Two arms on fixed mounts: each configuration is served by the arm on its mount, the bases never
// leave the mounts, the arms start and end in their rest configuration, and every motion is
// planned and timed with the URDF's joint velocity limits alone.
TEST(FixedArms, SmallArmsEveryMotionPlannedOnItsOwnMount) {
  TempFolder folder;
  const auto [problem, plan] = plan_of(kSource + "/tests/data/small_arms.yaml", folder);
  const robot::RobotModel& model = *problem.team.model;
  const auto mounts = model.fixed_mounts();
  ASSERT_EQ(mounts.size(), 2U);

  const TeamSchedule schedule = assign_team(problem, plan);
  for (const OperationStep& step : schedule.steps) {
    for (const InputTask& task : step.inputs) {
      const auto& planned = planned_input(problem, plan, step.operation, task.input);
      EXPECT_EQ(task.robot, model.arm_of(planned.q.base)) << problem.operation(step.operation).name;
    }
  }

  ExecutionOptions options;
  const auto execution = plan_execution(problem, plan, options);
  EXPECT_EQ(execution.unplanned(), 0);
  EXPECT_GT(execution.makespan, 0.0);
  ASSERT_EQ(execution.robots.size(), 2U);
  for (std::size_t r = 0; r < execution.robots.size(); ++r) {
    const RobotTrack& track = execution.robots[r];
    const auto rest = stow_configuration(model, mounts[r]);
    for (const Waypoint& waypoint : track.waypoints) {
      EXPECT_EQ(waypoint.q.base.x, mounts[r].x);
      EXPECT_EQ(waypoint.q.base.y, mounts[r].y);
      EXPECT_EQ(waypoint.q.base.yaw, mounts[r].yaw);
    }
    for (const auto* end : {&track.waypoints.front(), &track.waypoints.back()}) {
      for (int j = 0; j < rest.arm.size; ++j) EXPECT_EQ(end->q.arm[j], rest.arm[j]);
    }
  }
  // Timed by the joints: every segment that moves takes as long as its slowest joint needs, and
  // no longer (between motions, a standing arm's waypoints only mark how long it stood).
  const auto limits = model.velocity_limits();
  for (const RobotTrack& track : execution.robots) {
    for (std::size_t k = 1; k < track.waypoints.size(); ++k) {
      const auto& a = track.waypoints[k - 1];
      const auto& b = track.waypoints[k];
      double needed = 0.0;
      for (int j = 0; j < a.q.arm.size; ++j) {
        needed = std::max(needed, std::abs(b.q.arm[j] - a.q.arm[j]) / limits.joint_speed[j]);
      }
      if (needed > 0.0) {
        EXPECT_NEAR(b.t - a.t, needed, 1e-9);
      }
    }
  }
  EXPECT_EQ(to_json_text(execution), to_json_text(plan_execution(problem, plan, options)));
}

// The default plan of cell-arms (seed 1) uses arm 1 for long_a at corner_a, which it carries on
// into join, and for short_b at corner_b: only corner_b's subtree first lets arm 1 serve both, so
// the schedule must put it first although input order and Sethi-Ullman order say corner_a.
TEST(ExecutionSlow, FixedArmsCellArmsSiblingOrderFreesTheKeepingArm) {
  TempFolder folder;
  const auto [problem, plan] = plan_of(kSource + "/examples/cell-arms.yaml", folder);
  const robot::RobotModel& model = *problem.team.model;
  const TeamSchedule schedule = assign_team(problem, plan);
  ASSERT_EQ(schedule.steps.size(), problem.operations.size());
  std::vector<std::string> order;
  for (const OperationStep& step : schedule.steps) {
    order.push_back(problem.operation(step.operation).name);
    std::set<int> arms;
    for (const InputTask& task : step.inputs) {
      EXPECT_EQ(task.robot,
                model.arm_of(planned_input(problem, plan, step.operation, task.input).q.base));
      EXPECT_TRUE(arms.insert(task.robot).second) << order.back();
    }
  }
  // Whatever the plan's arm choices, each operation after its producers, join last.
  EXPECT_EQ(order.back(), "join");
  const auto at = [&](const std::string& name) {
    return std::find(order.begin(), order.end(), name) - order.begin();
  };
  EXPECT_LT(at("corner_a"), at("join"));
  EXPECT_LT(at("corner_b"), at("join"));
  EXPECT_LT(at("pick_long_a"), at("corner_a"));
  EXPECT_LT(at("pick_short_b"), at("corner_b"));
  // The arm that keeps half_a into join is the one of join's half_a configuration; when corner_b
  // needs it as well, corner_b's subtree comes first.
  const auto arm_in = [&](const std::string& operation, const std::string& assembly) {
    for (const auto& planned : plan.operations) {
      if (planned.name != operation) continue;
      for (const auto& input : planned.inputs) {
        if (input.assembly == assembly) return model.arm_of(input.q.base);
      }
    }
    return -2;
  };
  const int keeper = arm_in("join", "half_a");
  if (keeper == arm_in("corner_b", "long_b") || keeper == arm_in("corner_b", "short_b")) {
    EXPECT_LT(at("corner_b"), at("corner_a"));
  }
  EXPECT_EQ(keeper, arm_in("corner_b", "short_b")) << "the plan no longer exercises the reorder";
}

// small_arms' first plan regrasps short_a in the arm that picked it: no second arm can take it,
// so the regrasp is refused by name (exit 3), not executed as a hand-off of an arm to itself.
TEST(FixedArms, RegraspWithinOneArmIsRefusedNamingIt) {
  TempFolder folder;
  const std::string problem_file = kSource + "/tests/data/small_arms.yaml";
  const std::string plan_file = (folder.path() / "plan.json").string();
  ASSERT_EQ(
      run_tenon({"plan", problem_file, "--target-regrasps", "1", "--out", plan_file}).exit_code, 0);
  const auto result = run_tenon(
      {"execute", problem_file, plan_file, "--out", (folder.path() / "execution.json").string()});
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_NE(result.err.find("the regrasp of 'short_a'"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("a hand-off needs two arms"), std::string::npos) << result.err;
}

TEST(FixedArms, StartPosesInTheProblemAreRefusedAtTheirLine) {
  const std::string small_arms = kSource + "/tests/data/small_arms.yaml";
  std::string text = tenon::testing::slurp(small_arms);
  const std::string count = "  count: 2\n";
  ASSERT_NE(text.find(count), std::string::npos);
  text.insert(text.find(count) + count.size(),
              "  start: [{x: 0, y: -1, yaw: 0}, {x: 1, y: -1, yaw: 0}]\n");
  try {
    (void)io::load_problem_from_string(text, small_arms);
    FAIL() << "robots.start was accepted for fixed arms";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::kInput);
    const std::string message = error.what();
    EXPECT_NE(message.find("small_arms.yaml"), std::string::npos) << message;
    EXPECT_NE(message.find("remove robots.start"), std::string::npos) << message;
  }
}

TEST(ExecuteCommand, WritesTheFileAndRefusesAnInvalidPlan) {
  TempFolder folder;
  const std::string problem = kSource + "/tests/data/small_pair.yaml";
  const std::string plan = (folder.path() / "plan.json").string();
  ASSERT_EQ(run_tenon({"plan", problem, "--out", plan}).exit_code, 0);
  const std::string out = (folder.path() / "execution.json").string();
  const auto result = run_tenon({"execute", problem, plan, "--out", out});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(tenon::testing::slurp(out).find("\"makespan\""), std::string::npos);
  const auto wrong =
      run_tenon({"execute", kSource + "/examples/chair.yaml", plan, "--out", out + ".other"});
  EXPECT_EQ(wrong.exit_code, 2) << wrong.err;
}

// The instant of an event: the robot's configuration then, the last waypoint at or before it.
robot::RobotConfiguration configuration_at(const RobotTrack& track, double t) {
  robot::RobotConfiguration q = track.waypoints.front().q;
  for (const auto& waypoint : track.waypoints) {
    if (waypoint.t <= t) q = waypoint.q;
  }
  return q;
}

const ExecutionEvent* find_event(const ExecutionDocument& execution, const std::string& kind,
                                 const std::string& operation, const std::string& assembly) {
  for (const auto& event : execution.events) {
    if (event.kind == kind && event.operation == operation && event.assembly == assembly) {
      return &event;
    }
  }
  return nullptr;
}

// forced_handoff: the rod's pick and the join share no grasp, so the plan must regrasp it, and
// the execution realizes the regrasp as a hand-off between two robots.
TEST(HandOff, ForcedRegraspIsHandedOverBetweenTwoRobotsAndValidates) {
  TempFolder folder;
  const std::string problem_file = kSource + "/tests/data/forced_handoff.yaml";
  const auto [problem, plan] = plan_of(problem_file, folder);
  ASSERT_GE(plan.regrasps, 1);
  const auto* pair = planned_pair(plan, "pick_rod", "join");
  ASSERT_NE(pair, nullptr);
  ASSERT_FALSE(pair->transfer);
  const auto& picked =
      planned_input(problem, plan, *problem.find_operation("pick_rod"), InputIndex(0));
  const auto& joined = planned_input(problem, plan, *problem.find_operation("join"), InputIndex(1));
  ASSERT_EQ(joined.assembly, "rod");
  ASSERT_NE(picked.grasp_index, joined.grasp_index);

  const auto execution = plan_execution(problem, plan, ExecutionOptions{});
  EXPECT_EQ(execution.unplanned(), 0);
  // The giver grasps the rod with the pick's grasp; the taker with the join's, at the hand-off.
  const ExecutionEvent* give_grasp = find_event(execution, "grasp", "pick_rod", "rod");
  const ExecutionEvent* take_grasp = find_event(execution, "grasp", "join", "rod");
  const ExecutionEvent* give_release = find_event(execution, "release", "pick_rod", "rod");
  ASSERT_NE(give_grasp, nullptr);
  ASSERT_NE(take_grasp, nullptr);
  ASSERT_NE(give_release, nullptr);
  const int giver = give_grasp->robot;
  const int taker = take_grasp->robot;
  EXPECT_NE(giver, taker);
  EXPECT_EQ(give_release->robot, giver);
  EXPECT_EQ(give_grasp->grasp_index, picked.grasp_index.value());
  EXPECT_EQ(take_grasp->grasp_index, joined.grasp_index.value());
  EXPECT_EQ(take_grasp->input, "rod");
  // Take-grasp before give-release, at one instant.
  EXPECT_LT(take_grasp - execution.events.data(), give_release - execution.events.data());
  EXPECT_DOUBLE_EQ(take_grasp->t, give_release->t);
  // One hand-off pose: both grippers put the rod at the same place.
  const auto world = robot::RobotInWorld::on_floor(*problem.team.model, problem.floor_height);
  const double t = take_grasp->t;
  const Pose X_WP_giver =
      world.gripper_pose(configuration_at(execution.robots[static_cast<std::size_t>(giver)], t)) *
      picked.X_PG.inverse();
  const Pose X_WP_taker =
      world.gripper_pose(configuration_at(execution.robots[static_cast<std::size_t>(taker)], t)) *
      joined.X_PG.inverse();
  EXPECT_LT(translation_distance(X_WP_giver, X_WP_taker), 2e-3);
  EXPECT_LT((X_WP_giver.linear() - X_WP_taker.linear()).norm(), 1e-2);
  int carries = 0, approaches = 0;
  for (const auto& motion : execution.motions) {
    carries += motion.purpose == "hand_off_carry" && motion.robot == giver && motion.planned;
    approaches += motion.purpose == "hand_off_approach" && motion.robot == taker && motion.planned;
  }
  EXPECT_EQ(carries, 1);
  EXPECT_EQ(approaches, 1);
  // Its time, for --regrasp-cost: from the giver's carry to the receiver holding the rod.
  const auto timings = hand_off_timings(execution);
  ASSERT_EQ(timings.size(), 1U);
  EXPECT_EQ(timings[0].producer, "pick_rod");
  EXPECT_EQ(timings[0].assembly, "rod");
  EXPECT_EQ(timings[0].giver, giver);
  EXPECT_EQ(timings[0].receiver, taker);
  EXPECT_GT(timings[0].seconds(), 0.0);
  EXPECT_DOUBLE_EQ(timings[0].end_time, take_grasp->t);
  EXPECT_DOUBLE_EQ(mean_hand_off_seconds(timings), timings[0].seconds());

  // The command's file passes the independent check.
  const std::string plan_file = (folder.path() / "plan.json").string();
  const std::string out = (folder.path() / "execution.json").string();
  const auto written = run_tenon({"execute", problem_file, plan_file, "--out", out});
  ASSERT_EQ(written.exit_code, 0) << written.err;
  EXPECT_NE(written.err.find("hand-offs: 1,"), std::string::npos) << written.err;
  EXPECT_NE(written.err.find("--regrasp-cost"), std::string::npos) << written.err;
  const auto checked = run_tenon({"validate", problem_file, plan_file, "--execution", out});
  EXPECT_EQ(checked.exit_code, 0) << checked.out << checked.err;
  EXPECT_NE(checked.out.find("valid execution"), std::string::npos) << checked.out;
}

// unrealizable_handoff: a rod too short for two grippers; its regrasp has no hand-off, and the
// command says which regrasp, with exit 3.
TEST(HandOff, UnrealizableHandOffIsReportedNamingTheRegrasp) {
  TempFolder folder;
  const std::string problem_file = kSource + "/tests/data/unrealizable_handoff.yaml";
  const auto [problem, plan] = plan_of(problem_file, folder);
  ASSERT_GE(plan.regrasps, 1);
  const std::string plan_file = (folder.path() / "plan.json").string();
  const std::string out = (folder.path() / "execution.json").string();
  const auto result = run_tenon({"execute", problem_file, plan_file, "--out", out});
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_NE(result.err.find("no hand-off found for the regrasp of 'rod' between 'pick_rod' and "
                            "'join'"),
            std::string::npos)
      << result.err;
  // A hand-off that was not found has no time to feed --regrasp-cost.
  EXPECT_EQ(result.err.find("hand-offs:"), std::string::npos) << result.err;
  EXPECT_TRUE(hand_off_timings(plan_execution(problem, plan, ExecutionOptions{})).empty());
}

TEST(ExecutionSlow, ChairAllMotionsPlanned) {
  TempFolder folder;
  const auto [problem, plan] = plan_of(kSource + "/examples/chair.yaml", folder);
  const auto execution = plan_execution(problem, plan, ExecutionOptions{});
  EXPECT_EQ(execution.unplanned(), 0);
  int hand_offs = 0;
  for (const auto& motion : execution.motions) hand_offs += motion.purpose == "hand_off_approach";
  EXPECT_EQ(hand_offs, plan.regrasps);
}

}  // namespace
}  // namespace tenon::execution
