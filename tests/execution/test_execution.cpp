// The execution planner: the team's start poses, the assignment of robots to a plan's variables,
// and the motions between the planned configurations, on real problems and real plans.

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "cli/run_tenon.h"
#include "tenon/core/error.h"
#include "tenon/execution/execute.h"
#include "tenon/execution/execution_json.h"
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

TEST(ExecutableModels, MobileRobotsWithSpeedsAreAcceptedFixedArmsAndMissingSpeedsRefused) {
  EXPECT_NO_THROW(
      check_model_can_execute(*io::load_problem(kSource + "/examples/chair.yaml").team.model));
  const std::string urdf_chair = kSource + "/examples/chair-urdf.yaml";
  EXPECT_NO_THROW(check_model_can_execute(*io::load_problem(urdf_chair).team.model));
  expect_refused(io::load_problem(kSource + "/examples/cell-arms.yaml"), "fixed mounts");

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
