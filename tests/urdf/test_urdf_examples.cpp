// The examples with robots read from URDF files: they load, plan to their documented optimum and
// validate.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "planners/budget.h"
#include "planners/small_problems.h"
#include "tenon/io/problem_writer.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/plan_json.h"
#include "tenon/planners/plan_export.h"
#include "tenon/planners/registry.h"
#include "tenon/robot/chain_robot.h"
#include "tenon/robot/robot_in_world.h"
#include "tenon/validate/validate.h"

namespace tenon {
namespace {

const std::string kExamples = std::string(TENON_SOURCE_DIR) + "/examples/";

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The file from `tenon: 1` on, without its robots block (the lines from `robots:` up to the next
// top-level key).
std::string without_robots(const std::string& text) {
  std::istringstream in(text.substr(text.find("tenon: 1")));
  std::ostringstream out;
  bool in_robots = false;
  for (std::string line; std::getline(in, line);) {
    const bool top_level = !line.empty() && line[0] != ' ' && line[0] != '#';
    if (top_level) in_robots = line.rfind("robots:", 0) == 0;
    if (!in_robots) out << line << "\n";
  }
  return out.str();
}

TEST(ChairUrdf, DiffersFromTheChairInItsRobotsOnly) {
  EXPECT_EQ(without_robots(text_of(kExamples + "chair-urdf.yaml")),
            without_robots(text_of(kExamples + "chair.yaml")));
}

// Exact planning proves the optimum: one regrasp, as with the built-in youBot.
planners::PlannerResult exact_optimum(const testing::LoadedProblem& p) {
  planners::GraspCsp csp(p.problem, p.domains);
  return testing::solve_within(*planners::make_planner(planners::kExactPlanner), csp,
                               {.threads = 2}, {.budget = {.solver_calls = 100'000'000}});
}

TEST(ChairUrdf, ReachesTheChairsOptimumAndValidates) {
  const testing::LoadedProblem& p = testing::loaded(kExamples + "chair-urdf.yaml");
  ASSERT_EQ(p.problem.team.model->name(), "urdf:youbot");
  const planners::PlannerResult result = exact_optimum(p);
  ASSERT_TRUE(result.best.has_value());
  EXPECT_TRUE(result.optimal);
  EXPECT_EQ(result.regrasps, 1);
  std::printf("[ figures  ] chair with the youBot URDF, exact: %d regrasps, optimal %d\n",
              result.regrasps, result.optimal ? 1 : 0);
  planners::GraspCsp csp(p.problem, p.domains);
  const auto document =
      planners::make_plan_document(csp, result, std::string(planners::kExactPlanner), 1, {});
  EXPECT_TRUE(validate::validate_plan(p.problem, document).valid());
}

// The cell of four fixed arms: every transfer can be kept, so the optimum is no regrasp; in the
// plan each kept transfer stays with one arm and no operation uses an arm twice.
TEST(CellArms, ExactOptimum) {
  const testing::LoadedProblem& p = testing::loaded(kExamples + "cell-arms.yaml");
  const robot::RobotModel& model = *p.problem.team.model;
  ASSERT_EQ(model.fixed_mounts().size(), 4u);
  ASSERT_TRUE(p.domains.empty_variables().empty());
  const planners::PlannerResult result = exact_optimum(p);
  ASSERT_TRUE(result.best.has_value());
  EXPECT_TRUE(result.optimal);
  EXPECT_EQ(result.regrasps, 0);
  planners::GraspCsp csp(p.problem, p.domains);
  const auto document =
      planners::make_plan_document(csp, result, std::string(planners::kExactPlanner), 1, {});
  const auto report = validate::validate_plan(p.problem, document);
  EXPECT_TRUE(report.valid());
  EXPECT_EQ(report.transfers_checked, 6);
  for (const auto& operation : document.operations) {
    std::set<int> arms;
    for (const auto& input : operation.inputs) {
      const int arm = model.arm_of(input.q.base);
      EXPECT_GE(arm, 0) << operation.name;
      EXPECT_TRUE(arms.insert(arm).second) << operation.name << " uses arm " << arm + 1 << " twice";
      EXPECT_EQ(input.arm, arm + 1) << operation.name;  // the plan names the arm
    }
  }
  // The plan file names the arm and reads back with it.
  const std::string json = plan::to_json(document);
  EXPECT_NE(json.find("\"arm\": "), std::string::npos);
  const plan::PlanDocument read = plan::parse_plan(json, "cell.json");
  EXPECT_EQ(read.operations[0].inputs[0].arm, document.operations[0].inputs[0].arm);
  auto misnamed = document;
  misnamed.operations[0].inputs[0].arm = misnamed.operations[0].inputs[0].arm % 4 + 1;
  std::string misnamed_messages;
  for (const auto& v : validate::validate_plan(p.problem, misnamed).violations) {
    misnamed_messages += v.message + "\n";
  }
  EXPECT_NE(misnamed_messages.find("the plan names arm"), std::string::npos) << misnamed_messages;
  std::printf("[ figures  ] cell-arms, exact: %d regrasps, optimal %d, %d transfers\n",
              result.regrasps, result.optimal ? 1 : 0, result.transfers);

  // A transfer that changes the arm is refused by the validator, and so is one arm holding two
  // inputs (which the robot-robot collision check catches as well).
  auto moved = document;
  for (auto& operation : moved.operations) {
    if (operation.name != "join") continue;
    operation.inputs[0].q.base = operation.inputs[1].q.base;
  }
  const auto broken = validate::validate_plan(p.problem, moved);
  std::set<std::string> kinds;
  std::string messages;
  for (const auto& v : broken.violations) {
    kinds.insert(v.kind);
    messages += v.message + "\n";
  }
  EXPECT_TRUE(kinds.contains("robot_robot")) << messages;
  EXPECT_NE(messages.find("holds both 'half_a' and 'half_b'"), std::string::npos) << messages;
  EXPECT_NE(messages.find("collides with the robot holding"), std::string::npos) << messages;
  EXPECT_NE(messages.find("changes the arm"), std::string::npos) << messages;
}

// Two configurations of one arm always collide (their base bodies coincide), so the grasp CSP's
// robot-robot constraint already keeps two variables of one operation off one arm.
TEST(CellArms, OneArmTwiceAlwaysCollides) {
  const testing::LoadedProblem& p = testing::loaded(kExamples + "cell-arms.yaml");
  const robot::RobotModel& model = *p.problem.team.model;
  const auto world = robot::RobotInWorld::on_floor(model, p.problem.floor_height);
  const auto& values = p.domains.variables[0].values;
  std::vector<Pose> X_a, X_b;
  int pairs = 0;
  for (std::size_t i = 0; i + 1 < values.size() && pairs < 50; ++i) {
    const auto& a = values[i].q;
    robot::RobotConfiguration b = values[i + 1].q;
    b.base = a.base;
    world.body_poses(a, X_a);
    world.body_poses(b, X_b);
    bool hit = false;
    for (std::size_t x = 0; x < X_a.size() && !hit; ++x) {
      for (std::size_t y = 0; y < X_b.size() && !hit; ++y) {
        hit = geometry::intersects(model.bodies()[x].geometry, X_a[x], model.bodies()[y].geometry,
                                   X_b[y]);
      }
    }
    EXPECT_TRUE(hit);
    ++pairs;
  }
  EXPECT_EQ(pairs, 50);
}

// The grasp identity includes the arm: the same grasp by two arms is two labels.
TEST(CellArms, GraspIdentityIncludesTheArm) {
  const scene::GraspIdentity one{PartId(1), GraspId(3), 0}, other{PartId(1), GraspId(3), 1};
  EXPECT_NE(one, other);
  EXPECT_NE(planners::GraspCsp::grasp_label(one), planners::GraspCsp::grasp_label(other));
  const scene::GraspIdentity mobile{PartId(1), GraspId(3)};
  EXPECT_EQ(planners::GraspCsp::grasp_label(mobile), (std::int64_t{1} << 32) | 3);
}

// The writer writes the urdf options back as given; read back next to the example, they give the
// same robots.
TEST(CellArms, ReadsBackEqual) {
  for (const char* example : {"cell-arms.yaml", "chair-urdf.yaml", "cell-mobile.yaml"}) {
    const scene::Problem loaded = io::load_problem(kExamples + example);
    const scene::Problem back =
        io::load_problem_from_string(io::to_yaml(loaded), kExamples + "written.yaml");
    EXPECT_EQ(back.team.options, loaded.team.options) << example;
    EXPECT_EQ(back.team.count, loaded.team.count) << example;
    EXPECT_EQ(back.team.model->bodies().size(), loaded.team.model->bodies().size()) << example;
    EXPECT_EQ(back.team.model->self_collision_pairs().size(),
              loaded.team.model->self_collision_pairs().size())
        << example;
  }
}

// The cell of three mobile manipulators: the optimum is two regrasps (four of the six transfers
// kept), which the exact planner proves; the plan validates and names no arm, since mobile robots
// are interchangeable.
TEST(CellMobile, ExactOptimum) {
  const testing::LoadedProblem& p = testing::loaded(kExamples + "cell-mobile.yaml");
  const robot::RobotModel& model = *p.problem.team.model;
  ASSERT_TRUE(model.fixed_mounts().empty());
  ASSERT_NE(robot::chain_robot_map(model).map, nullptr);
  ASSERT_TRUE(p.domains.empty_variables().empty());
  const planners::PlannerResult result = exact_optimum(p);
  ASSERT_TRUE(result.best.has_value());
  EXPECT_TRUE(result.optimal);
  EXPECT_EQ(result.regrasps, 2);
  EXPECT_EQ(result.transfers, 4);
  planners::GraspCsp csp(p.problem, p.domains);
  const auto document =
      planners::make_plan_document(csp, result, std::string(planners::kExactPlanner), 1, {});
  const auto report = validate::validate_plan(p.problem, document);
  EXPECT_TRUE(report.valid());
  EXPECT_EQ(report.transfers_checked, 4);
  for (const auto& operation : document.operations) {
    for (const auto& input : operation.inputs) {
      EXPECT_EQ(input.arm, 0) << operation.name;
      EXPECT_EQ(model.arm_of(input.q.base), -1);
    }
  }
  EXPECT_EQ(plan::to_json(document).find("\"arm\": "), std::string::npos);
  std::printf("[ figures  ] cell-mobile, exact: %d regrasps, optimal %d, %d transfers\n",
              result.regrasps, result.optimal ? 1 : 0, result.transfers);
}

TEST(CellArms, CountMustMatchTheMounts) {
  std::string text = text_of(kExamples + "cell-arms.yaml");
  text.replace(text.find("count: 4"), 8, "count: 3");
  const std::string urdf = "../data/robots/ur5e/ur5e.urdf";
  text.replace(text.find(urdf), urdf.size(),
               std::string(TENON_SOURCE_DIR) + "/data/robots/ur5e/ur5e.urdf");
  const std::string path = std::string(TENON_BINARY_DIR) + "/cell-arms-count.yaml";
  std::ofstream(path) << text;
  try {
    io::load_problem(path);
    ADD_FAILURE() << "a count that differs from the mounts was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot count 3 but 4 mounts"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tenon
