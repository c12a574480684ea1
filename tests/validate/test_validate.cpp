// The validator against corrupted plans: a valid chair plan, produced here by the planner, broken
// in each way of the validator's contract. Each corruption must be reported with its kind by
// validate_plan, and `tenon validate` must exit 4 listing it.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/run_tenon.h"
#include "tenon/domain/domain.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/files.h"
#include "tenon/plan/plan_json.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/plan_export.h"
#include "tenon/planners/planner.h"
#include "tenon/scene/problem.h"
#include "tenon/validate/validate.h"

namespace tenon::validate {
namespace {

using tenon::testing::run_tenon;
using tenon::testing::TempFolder;

const std::string kChair = std::string(TENON_SOURCE_DIR) + "/examples/chair.yaml";

// The chair and one valid plan of it, made once per test program. The domains are built with
// fewer base poses per grasp than the default to keep this quick; the plan is a plan of the
// chair problem all the same, and the validator knows nothing of domains.
struct ChairPlan {
  scene::Problem problem;
  plan::PlanDocument plan;
};

const ChairPlan& chair() {
  static const std::unique_ptr<ChairPlan> made = [] {
    auto result = std::make_unique<ChairPlan>();
    result->problem = io::load_problem(kChair);
    domain::DomainOptions options;
    options.discretization = result->problem.discretization;
    options.max_base_poses_per_grasp = 60;
    const auto domains = domain::build_domains(result->problem, options);
    EXPECT_TRUE(domains.empty_variables().empty());
    planners::GraspCsp csp(result->problem, domains);
    auto progress = std::make_shared<planners::PlannerProgress>();
    const auto solved = planners::make_planner("anytime")->solve(
        csp, {.seed = 1}, stop_any({planners::stop_on_target(progress, 1), stop_after(300.0)}),
        nullptr, progress);
    EXPECT_TRUE(solved.best.has_value()) << "no chair plan to corrupt";
    if (solved.best) result->plan = planners::make_plan_document(csp, solved, "anytime", 1, {});
    return result;
  }();
  return *made;
}

std::string describe(const ValidationReport& report) {
  std::ostringstream out;
  for (const auto& v : report.violations)
    out << "[" << v.kind << "] " << v.operation << " " << v.input << ": " << v.message << "\n";
  return out.str();
}

std::vector<std::string> kinds(const ValidationReport& report) {
  std::vector<std::string> result;
  for (const auto& v : report.violations) result.push_back(v.kind);
  return result;
}

bool has(const ValidationReport& report, const std::string& kind, const std::string& operation = "",
         const std::string& input = "") {
  return std::any_of(report.violations.begin(), report.violations.end(), [&](const Violation& v) {
    return v.kind == kind && (operation.empty() || v.operation == operation) &&
           (input.empty() || v.input == input);
  });
}

class CorruptedChairPlan : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(chair().plan.operations.empty());
    plan_ = chair().plan;
  }

  plan::PlannedOperation& operation(const std::string& name) {
    for (auto& o : plan_.operations) {
      if (o.name == name) return o;
    }
    throw std::runtime_error("no operation " + name);
  }
  plan::PlannedInput& input(const std::string& op, const std::string& assembly) {
    for (auto& i : operation(op).inputs) {
      if (i.assembly == assembly) return i;
    }
    throw std::runtime_error("no input " + assembly + " in " + op);
  }

  // Validates the corrupted plan with the library and with `tenon validate`, which must exit 4 and
  // list the kind; returns the library's report.
  ValidationReport expect_rejected(const std::string& kind,
                                   const std::string& problem_file = kChair) {
    const scene::Problem problem =
        problem_file == kChair ? chair().problem : io::load_problem(problem_file);
    const auto report = validate_plan(problem, plan_);
    EXPECT_FALSE(report.valid());
    EXPECT_TRUE(has(report, kind)) << "expected a '" << kind << "' violation, got:\n"
                                   << describe(report);
    const std::string plan_file = folder_.file("corrupted.json");
    plan::write_file_atomically(plan_file, plan::to_json(plan_));
    const auto run = run_tenon({"validate", problem_file, plan_file});
    EXPECT_EQ(run.exit_code, 4) << run.out << run.err;
    EXPECT_NE(run.out.find("[" + kind + "]"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("invalid: " + std::to_string(report.violations.size()) + " violation"),
              std::string::npos)
        << run.out;
    return report;
  }

  plan::PlanDocument plan_;
  TempFolder folder_;
};

TEST_F(CorruptedChairPlan, TheUncorruptedPlanIsValid) {
  const auto report = validate_plan(chair().problem, plan_);
  EXPECT_TRUE(report.valid()) << describe(report);
  EXPECT_EQ(report.configurations_checked, 18);
  EXPECT_EQ(report.transfers_checked, plan_.transfers);
  EXPECT_EQ(plan_.potential_transfers, 10);
  const std::string plan_file = folder_.file("plan.json");
  plan::write_file_atomically(plan_file, plan::to_json(plan_));
  const auto run = run_tenon({"validate", kChair, plan_file});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_EQ(run.out.rfind("valid:", 0), 0u) << run.out;
}

// A problem changed after it was built, so that the wall passes through the chair: the plan fits
// its robots but the scene cannot exist, and the validator says so.
TEST_F(CorruptedChairPlan, SceneThatCannotExistWhenTheWallStandsInTheChair) {
  scene::Problem problem = chair().problem;
  for (scene::Obstacle& obstacle : problem.obstacles) {
    if (obstacle.name == "wall") obstacle.X_WB = make_pose(Vec3(0.0, 0.0, 0.3));
  }
  const auto report = validate_plan(problem, plan_);
  EXPECT_TRUE(has(report, "scene", "attach_back")) << describe(report);
  bool names_the_wall = false;
  for (const auto& v : report.violations) {
    if (v.kind == "scene" && v.message.find("obstacle 'wall'") != std::string::npos) {
      names_the_wall = true;
    }
  }
  EXPECT_TRUE(names_the_wall) << describe(report);
}

TEST_F(CorruptedChairPlan, GripperNotOnTheGraspPoseWhenABaseMoves) {
  input("attach_seat", "seat").q.base.x += 0.05;
  const auto report = expect_rejected("gripper_pose");
  EXPECT_TRUE(has(report, "gripper_pose", "attach_seat", "seat")) << describe(report);
}

TEST_F(CorruptedChairPlan, JointOutsideItsLimits) {
  const auto limits = chair().problem.team.model->joint_limits();
  input("pick_seat", "seat").q.arm[1] = limits[1].upper + 0.2;
  const auto report = expect_rejected("joint_limits");
  EXPECT_TRUE(has(report, "joint_limits", "pick_seat", "seat")) << describe(report);
}

TEST_F(CorruptedChairPlan, RobotRobotCollisionWhenTwoRobotsShareOneConfiguration) {
  auto& attach = operation("attach_back");
  ASSERT_GE(attach.inputs.size(), 2u);
  attach.inputs[1].q = attach.inputs[0].q;
  const auto report = expect_rejected("robot_robot");
  EXPECT_TRUE(has(report, "robot_robot", "attach_back")) << describe(report);
}

TEST_F(CorruptedChairPlan, RobotObstacleCollisionWhenABaseStandsInTheWall) {
  // The wall of the first assembly operation stands at x = 0.175 m, 1.6 m long along y.
  auto& held = input("attach_back", "rod_back");
  held.q.base.x = 0.175;
  held.q.base.y = 0.0;
  const auto report = expect_rejected("obstacle");
  EXPECT_TRUE(has(report, "obstacle", "attach_back", "rod_back")) << describe(report);
  bool names_the_wall = false;
  for (const auto& v : report.violations) {
    if (v.kind == "obstacle" && v.message.find("'wall'") != std::string::npos)
      names_the_wall = true;
  }
  EXPECT_TRUE(names_the_wall) << describe(report);
}

TEST_F(CorruptedChairPlan, RobotFloorCollisionWhenTheArmReachesDown) {
  // Arm joints (URDF values, within limits) for which forward kinematics puts the grasp frame
  // 5 cm or more below the floor: the fingers are then in the floor.
  const auto& model = *chair().problem.team.model;
  auto& held = input("pick_rod_back", "rod_back");
  const auto limits = model.joint_limits();
  robot::RobotConfiguration q = held.q;
  bool found = false;
  for (int a = 0; a <= 20 && !found; ++a) {
    for (int b = 0; b <= 20 && !found; ++b) {
      for (int c = 0; c <= 20 && !found; ++c) {
        q.arm[1] = limits[1].lower + (limits[1].upper - limits[1].lower) * a / 20.0;
        q.arm[2] = limits[2].lower + (limits[2].upper - limits[2].lower) * b / 20.0;
        q.arm[3] = limits[3].lower + (limits[3].upper - limits[3].lower) * c / 20.0;
        found = model.gripper_pose(q).translation().z() + chair().problem.floor_height < -0.05;
      }
    }
  }
  ASSERT_TRUE(found) << "no arm configuration reaching below the floor";
  held.q = q;
  const auto report = expect_rejected("floor");
  EXPECT_TRUE(has(report, "floor", "pick_rod_back", "rod_back")) << describe(report);
}

TEST_F(CorruptedChairPlan, RobotPartCollisionWhenAGripperIsMovedIntoAnotherPart) {
  // Move the robot holding the lower back rod so that its gripper lands on the rear post of side
  // frame A, at the gripper's own height, which lies within the post's height.
  const auto& problem = chair().problem;
  const auto attach = problem.find_operation("attach_back").value();
  const auto side_a = problem.find_part("side_a").value();
  Pose X_WP = Pose::Identity();
  for (const auto& placed : scene::operation_parts(problem, attach)) {
    if (placed.part == side_a) X_WP = placed.X_WP;
  }
  const Vec3 post = X_WP * Vec3(0, -0.10, 0.17);  // rear_post centre in side_a's frame
  auto& held = input("attach_back", "rod_back");
  const Vec3 gripper = problem.team.model->gripper_pose(held.q).translation();
  ASSERT_LT(std::abs(gripper.z() + problem.floor_height - post.z()), 0.17)
      << "gripper not within the post's height";
  held.q.base.x += post.x() - gripper.x();
  held.q.base.y += post.y() - gripper.y();
  const auto report = expect_rejected("part");
  EXPECT_TRUE(has(report, "part", "attach_back", "rod_back")) << describe(report);
  bool names_side_a = false;
  for (const auto& v : report.violations) {
    if (v.kind == "part" && v.input == "rod_back" &&
        v.message.find("'side_a'") != std::string::npos)
      names_side_a = true;
  }
  EXPECT_TRUE(names_side_a) << describe(report);
}

TEST_F(CorruptedChairPlan, ClaimedTransferThatChangesTheGrasp) {
  // pick_side_a -> attach_back shares no grasp, so claiming it as a transfer must fail; the
  // totals are kept consistent with the claim so that only the transfer itself is wrong.
  auto it = std::find_if(plan_.pairs.begin(), plan_.pairs.end(), [](const plan::PlannedPair& p) {
    return p.producer == "pick_side_a" && p.consumer == "attach_back";
  });
  ASSERT_NE(it, plan_.pairs.end());
  ASSERT_FALSE(it->transfer);
  it->transfer = true;
  it->via_input = "side_a";
  ++plan_.transfers;
  --plan_.regrasps;
  plan_.trace.clear();  // the reader refuses a trace that does not end at the plan's regrasps
  if (plan_.regrasp_cost) *plan_.regrasp_cost -= 1.0;
  plan_.lower_bound.reset();  // the planner's proof is of the plan with the regrasp
  const auto report = expect_rejected("transfer");
  EXPECT_EQ(kinds(report), std::vector<std::string>{"transfer"}) << describe(report);
  EXPECT_TRUE(has(report, "transfer", "attach_back", "side_a"));
}

TEST_F(CorruptedChairPlan, WrongRegraspCount) {
  ++plan_.regrasps;
  plan_.trace.clear();  // the reader refuses a trace that does not end at the plan's regrasps
  const auto report = expect_rejected("count");
  EXPECT_EQ(kinds(report), std::vector<std::string>{"count"}) << describe(report);
}

TEST_F(CorruptedChairPlan, WrongRegraspCost) {
  plan_.regrasp_cost = static_cast<double>(plan_.regrasps) + 0.5;
  const auto report = expect_rejected("count");
  EXPECT_EQ(kinds(report), std::vector<std::string>{"count"}) << describe(report);
}

TEST_F(CorruptedChairPlan, LowerBoundAboveThePlansCost) {
  plan_.regrasp_cost = static_cast<double>(plan_.regrasps);
  plan_.lower_bound = static_cast<double>(plan_.regrasps) + 1.0;
  const auto report = expect_rejected("count");
  EXPECT_EQ(kinds(report), std::vector<std::string>{"count"}) << describe(report);
}

TEST_F(CorruptedChairPlan, RegraspCostAndALowerBoundBelowItAreValid) {
  plan_.regrasp_cost = static_cast<double>(plan_.regrasps);
  plan_.lower_bound = 0.0;
  EXPECT_TRUE(validate_plan(chair().problem, plan_).valid());
}

TEST_F(CorruptedChairPlan, WrongGraspPose) {
  auto& held = input("pick_back", "back");
  held.X_PG.translation().x() += 0.01;
  const auto report = expect_rejected("grasp");
  EXPECT_TRUE(has(report, "grasp", "pick_back", "back")) << describe(report);
}

const scene::Grasp& grasp_of(const plan::PlannedInput& held) {
  const auto& part = chair().problem.part(*chair().problem.find_part(held.part));
  return part.grasps.at(held.grasp_index.index());
}

TEST_F(CorruptedChairPlan, GripperWideOpenAroundThePart) {
  auto& held = input("pick_seat", "seat");
  const double widest = chair().problem.team.model->gripper().max_opening;
  ASSERT_GT(widest - grasp_of(held).width, 1e-3);
  held.q.gripper_opening = widest;
  const auto report = expect_rejected("grasp");
  EXPECT_TRUE(has(report, "grasp", "pick_seat", "seat")) << describe(report);
  EXPECT_NE(describe(report).find("the gripper opening is 23 mm, the grasp closes at"),
            std::string::npos)
      << describe(report);
}

TEST_F(CorruptedChairPlan, GripperClosedThroughThePart) {
  auto& held = input("attach_back", "back");
  ASSERT_GT(grasp_of(held).width, 1e-3);
  held.q.gripper_opening = 0.0;
  const auto report = expect_rejected("grasp");
  EXPECT_TRUE(has(report, "grasp", "attach_back", "back")) << describe(report);
}

TEST_F(CorruptedChairPlan, GripperOpeningWithinTheToleranceIsValid) {
  auto& held = input("pick_seat", "seat");
  held.q.gripper_opening = grasp_of(held).width + 0.5 * ValidationOptions{}.opening_tolerance;
  const auto report = validate_plan(chair().problem, plan_);
  EXPECT_TRUE(report.valid()) << describe(report);
}

TEST_F(CorruptedChairPlan, APairTheProblemDoesNotHave) {
  plan_.pairs.push_back({"pick_seat", "pick_back", "seat", false, ""});
  const auto report = expect_rejected("transfer");
  EXPECT_EQ(kinds(report), std::vector<std::string>{"transfer"}) << describe(report);
  EXPECT_NE(
      describe(report).find("the pair 'pick_seat' -> 'pick_back', which the problem does not have"),
      std::string::npos)
      << describe(report);
}

TEST_F(CorruptedChairPlan, APairThatMovesAnotherAssembly) {
  ASSERT_FALSE(plan_.pairs.empty());
  plan_.pairs.front().assembly = "not_" + plan_.pairs.front().assembly;
  const auto report = expect_rejected("transfer");
  EXPECT_EQ(kinds(report), std::vector<std::string>{"transfer"}) << describe(report);
}

// The plan reader refuses a pair listed twice (exit 2); a document made in code is still checked.
TEST_F(CorruptedChairPlan, APairListedTwice) {
  auto copy = plan_.pairs.front();
  copy.transfer = !copy.transfer;
  copy.via_input = copy.transfer ? copy.assembly : "";
  plan_.pairs.push_back(copy);
  const auto report = validate_plan(chair().problem, plan_);
  EXPECT_TRUE(has(report, "transfer")) << describe(report);
  EXPECT_NE(describe(report).find("twice"), std::string::npos) << describe(report);
  const std::string plan_file = folder_.file("twice.json");
  plan::write_file_atomically(plan_file, plan::to_json(plan_));
  const auto run = run_tenon({"validate", kChair, plan_file});
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("appears twice"), std::string::npos) << run.err;
}

TEST_F(CorruptedChairPlan, WrongStructureWhenAnOperationIsMissing) {
  plan_.operations.pop_back();
  const auto report = expect_rejected("structure");
  EXPECT_TRUE(has(report, "structure")) << describe(report);
}

TEST_F(CorruptedChairPlan, ChangedProblemFileIsCaughtByItsHash) {
  const std::string changed = folder_.file("chair.yaml");
  std::filesystem::copy_file(kChair, changed);
  std::ofstream(changed, std::ios::app) << "# edited after planning\n";
  const auto report = expect_rejected("problem_hash", changed);
  EXPECT_EQ(kinds(report), std::vector<std::string>{"problem_hash"}) << describe(report);
}

}  // namespace
}  // namespace tenon::validate
