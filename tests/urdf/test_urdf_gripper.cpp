// The gripper from a URDF's finger links: the UR5e copy with 2F-85-class fingers gives the very
// gripper cell-arms writes by hand, plans and validates; fingers that do not fit the parallel-jaw
// model are refused naming the URDF element.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "planners/budget.h"
#include "planners/small_problems.h"
#include "tenon/core/error.h"
#include "tenon/core/random.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/planners/plan_export.h"
#include "tenon/planners/registry.h"
#include "tenon/robot/registry.h"
#include "tenon/validate/validate.h"
#include "urdf/urdf_fixtures.h"

namespace tenon::robot {
namespace {

using testing::kRobots;

const std::string kFingered = kRobots + "ur5e/ur5e_fingers.urdf";

std::string fingered_text() {
  std::ifstream in(kFingered);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

UrdfReadOptions finger_options() {
  return {.base_link = "base_link",
          .tool_link = "tool0",
          .finger_joints = {"left_finger_joint", "right_finger_joint"},
          .X_TG = make_pose(Vec3(0, 0, 0.095))};
}

TEST(UrdfGripper, TheFingersGiveTheGripperWrittenByHand) {
  const UrdfRobot robot = read_urdf_robot(kFingered, finger_options());
  ASSERT_TRUE(robot.gripper.has_value());
  const ParametricGripper by_hand = testing::ur5e_options().gripper;  // cell-arms' figures
  EXPECT_NEAR(robot.gripper->max_opening, by_hand.max_opening, 1e-12);
  EXPECT_LE((robot.gripper->finger_size - by_hand.finger_size).norm(), 1e-12)
      << robot.gripper->finger_size.transpose();
  EXPECT_NEAR(robot.gripper->finger_center_x, by_hand.finger_center_x, 1e-12);
  EXPECT_NEAR(robot.gripper->finger_center_z, by_hand.finger_center_z, 1e-12);
  // The finger links leave the chain's geometry: the model's finger bodies stand for them.
  for (const char* link : {"left_finger_link", "right_finger_link"}) {
    const int index = robot.chain.find_link(link);
    ASSERT_GE(index, 0) << link;
    EXPECT_TRUE(robot.chain.links[static_cast<std::size_t>(index)].collision.empty()) << link;
  }
  // Without finger_joints the same file is a chain whose finger links are collision links.
  const KinematicChain plain = read_urdf(kFingered, finger_options());
  EXPECT_FALSE(
      plain.links[static_cast<std::size_t>(plain.find_link("left_finger_link"))].collision.empty());
}

// The model made from the fingered URDF and the one made from ur5e.urdf with the hand-written
// gripper agree: the same gripper, the same bodies at the same poses.
TEST(UrdfGripper, TheModelEqualsTheParametricOne) {
  const RobotModelPtr fingered = default_robot_registry().make(
      "urdf",
      {{.name = "urdf", .value = kFingered},
       {.name = "grasp_z", .value = 0.095},
       {.name = "finger_joints", .value = std::string("left_finger_joint right_finger_joint")}});
  const RobotModelPtr by_hand =
      default_robot_registry().make("urdf", {{.name = "urdf", .value = kRobots + "ur5e/ur5e.urdf"},
                                             {.name = "grasp_z", .value = 0.095},
                                             {.name = "max_gripper_opening", .value = 0.085},
                                             {.name = "finger_width", .value = 0.02},
                                             {.name = "finger_thickness", .value = 0.01},
                                             {.name = "finger_length", .value = 0.05}});
  const GripperGeometry& a = fingered->gripper();
  const GripperGeometry& b = by_hand->gripper();
  EXPECT_NEAR(a.max_opening, b.max_opening, 1e-12);
  EXPECT_LE((a.finger_size - b.finger_size).norm(), 1e-12);
  EXPECT_NEAR(a.finger_center_x, b.finger_center_x, 1e-12);
  EXPECT_NEAR(a.finger_center_z, b.finger_center_z, 1e-12);
  ASSERT_EQ(a.palm.size(), b.palm.size());
  for (std::size_t i = 0; i < a.palm.size(); ++i) {
    EXPECT_TRUE(a.palm[i].X_FS.isApprox(b.palm[i].X_FS, 1e-12));
    EXPECT_EQ(geometry::describe(a.palm[i].shape), geometry::describe(b.palm[i].shape));
  }
  ASSERT_EQ(fingered->bodies().size(), by_hand->bodies().size());
  for (std::size_t i = 0; i < fingered->bodies().size(); ++i) {
    EXPECT_EQ(fingered->bodies()[i].name, by_hand->bodies()[i].name);
    EXPECT_EQ(fingered->bodies()[i].role, by_hand->bodies()[i].role);
  }
  EXPECT_EQ(fingered->self_collision_pairs().size(), by_hand->self_collision_pairs().size());
  Rng rng(5);
  std::vector<Pose> X_a, X_b;
  for (int s = 0; s < 50; ++s) {
    RobotConfiguration q;
    q.arm.size = fingered->num_arm_joints();
    for (int j = 0; j < q.arm.size; ++j) q.arm[j] = rng.uniform(-3, 3);
    q.gripper_opening = rng.uniform(0, 0.085);
    fingered->body_poses(q, X_a);
    by_hand->body_poses(q, X_b);
    ASSERT_EQ(X_a.size(), X_b.size());
    for (std::size_t i = 0; i < X_a.size(); ++i) EXPECT_TRUE(X_a[i].isApprox(X_b[i], 1e-12));
  }
}

TEST(UrdfGripper, APlanWithTheUrdfGripperValidates) {
  const auto& p =
      tenon::testing::loaded(std::string(TENON_SOURCE_DIR) + "/tests/data/small_arms.yaml");
  EXPECT_NEAR(p.problem.team.model->gripper().max_opening, 0.085, 1e-12);
  planners::GraspCsp csp(p.problem, p.domains);
  const planners::PlannerResult result =
      tenon::testing::solve_within(*planners::make_planner(planners::kExactPlanner), csp,
                                   {.threads = 2}, {.budget = {.solver_calls = 10'000'000}});
  ASSERT_TRUE(result.best.has_value());
  EXPECT_TRUE(result.optimal);
  EXPECT_EQ(result.regrasps, 0);
  const auto document =
      planners::make_plan_document(csp, result, std::string(planners::kExactPlanner), 1, {});
  const auto report = validate::validate_plan(p.problem, document);
  EXPECT_TRUE(report.valid());
  EXPECT_EQ(report.transfers_checked, 2);
  for (const auto& operation : document.operations) {
    for (const auto& input : operation.inputs) {
      EXPECT_GT(input.q.gripper_opening, 0.0);
      EXPECT_LE(input.q.gripper_opening, 0.085);
    }
  }
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The error for fingers read from `xml` (with finger_joints `names`): its message.
std::string refusal(const std::string& xml,
                    std::vector<std::string> names = {"left_finger_joint", "right_finger_joint"}) {
  UrdfReadOptions options = finger_options();
  options.finger_joints = std::move(names);
  try {
    parse_urdf_robot(xml, "fingers.urdf", kRobots + "ur5e", options);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the fingers were accepted";
  return "";
}

// The line of the file naming `element`, as the reader gives it.
std::string line_of(const std::string& xml, const std::string& element) {
  const std::size_t at = xml.find("\"" + element + "\"");
  return "fingers.urdf:" + std::to_string(1 + std::count(xml.begin(), xml.begin() + at, '\n')) +
         ":";
}

TEST(UrdfGripper, AFingerThatDoesNotFitIsRefusedNamingTheElement) {
  const std::string xml = fingered_text();
  const std::string right_joint = R"(<joint name="right_finger_joint" type="prismatic">)";
  {
    const std::string bad =
        replaced(xml, right_joint, R"(<joint name="right_finger_joint" type="revolute">)");
    const std::string message = refusal(bad);
    EXPECT_NE(message.find(line_of(bad, "right_finger_joint")), std::string::npos) << message;
    EXPECT_NE(message.find("finger joint 'right_finger_joint': is not prismatic"),
              std::string::npos)
        << message;
  }
  {
    const std::string bad = replaced(xml, R"(<axis xyz="0 -1 0"/>)", R"(<axis xyz="0 1 0"/>)");
    const std::string message = refusal(bad);
    EXPECT_NE(message.find(line_of(bad, "right_finger_joint")), std::string::npos) << message;
    EXPECT_NE(message.find("are not opposite"), std::string::npos) << message;
  }
  {
    const std::string bad = replaced(xml, R"(<axis xyz="0 -1 0"/>)", R"(<axis xyz="0 0 -1"/>)");
    EXPECT_NE(refusal(bad).find("are not opposite"), std::string::npos);
  }
  {
    const std::string bad = replaced(xml, R"(    <collision name="right_finger">
      <origin xyz="0 -0.005 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
)",
                                     "");
    const std::string message = refusal(bad);
    EXPECT_NE(message.find(line_of(bad, "right_finger_link")), std::string::npos) << message;
    EXPECT_NE(message.find("finger link 'right_finger_link' of joint 'right_finger_joint' has no "
                           "collision geometry"),
              std::string::npos)
        << message;
  }
  {
    const std::string bad = replaced(xml, R"(<origin xyz="0 -0.005 0"/>
      <geometry><box size="0.02 0.01 0.05"/>)",
                                     R"(<origin xyz="0 -0.005 0"/>
      <geometry><box size="0.02 0.01 0.04"/>)");
    EXPECT_NE(refusal(bad).find("are not mirror images"), std::string::npos);
  }
  {
    const std::string bad =
        replaced(xml, R"(<limit lower="0" upper="0.0425" effort="100" velocity="0.15"/>)",
                 R"(<limit lower="0" upper="0.05" effort="100" velocity="0.15"/>)");
    EXPECT_NE(refusal(bad).find("not symmetric about it"), std::string::npos);
  }
  {
    const std::string bad =
        replaced(xml, R"(<limit lower="0" upper="0.0425" effort="100" velocity="0.15"/>)",
                 R"(<limit lower="0.01" upper="0.0425" effort="100" velocity="0.15"/>)");
    EXPECT_NE(refusal(bad).find("closes to touching"), std::string::npos);
  }
  EXPECT_NE(refusal(xml, {"left_finger_joint", "thumb_joint"})
                .find("finger_joints names joint 'thumb_joint', which is not below base_link; its "
                      "prismatic joints are left_finger_joint, right_finger_joint"),
            std::string::npos);
  EXPECT_NE(refusal(xml, {"left_finger_joint", "left_finger_joint"}).find("twice"),
            std::string::npos);
  EXPECT_NE(refusal(xml, {"shoulder_pan_joint", "right_finger_joint"}).find("is not prismatic"),
            std::string::npos);
}

TEST(UrdfGripper, FingerJointsAndTheParametricGripperAreNotBothGiven) {
  try {
    (void)default_robot_registry().make(
        "urdf", {{.name = "urdf", .value = kFingered},
                 {.name = "finger_joints", .value = std::string("left_finger_joint")}});
    ADD_FAILURE() << "one finger joint was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("name the two prismatic finger joints"), std::string::npos)
        << e.what();
  }
  const std::string data = std::string(TENON_SOURCE_DIR) + "/tests/data/";
  std::ifstream in(data + "small_arms.yaml");
  std::ostringstream file;
  file << in.rdbuf();
  const std::string both =
      replaced(file.str(), "  ik_restarts: 16\n", "  ik_restarts: 16\n  finger_length: 0.04\n");
  try {
    (void)io::load_problem_from_string(both, data + "both.yaml");
    ADD_FAILURE() << "finger_joints and finger_length were both accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("both.yaml:21:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("finger_length is given, but finger_joints takes the "
                                         "gripper from the URDF"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tenon::robot
