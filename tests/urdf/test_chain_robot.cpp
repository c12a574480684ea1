#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tenon/core/error.h"
#include "tenon/core/random.h"
#include "urdf/urdf_fixtures.h"

namespace tenon::robot {
namespace {

RobotConfiguration random_configuration(const RobotModel& model, Rng& rng) {
  RobotConfiguration q;
  q.base = {rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-kPi, kPi)};
  q.arm.size = model.num_arm_joints();
  for (int i = 0; i < q.arm.size; ++i) {
    const JointLimit& limit = model.joint_limits()[static_cast<std::size_t>(i)];
    q.arm[i] = rng.uniform(limit.lower, limit.upper);
  }
  q.gripper_opening = rng.uniform(0, model.gripper().max_opening);
  return q;
}

const RobotBody* body_named(const RobotModel& model, const std::string& name) {
  for (const RobotBody& body : model.bodies()) {
    if (body.name == name) return &body;
  }
  return nullptr;
}

double pose_difference(const Pose& a, const Pose& b) {
  return std::max(translation_distance(a, b), rotation_distance(a, b));
}

TEST(YouBotUrdf, LimitsEqualTheClosedForm) {
  const auto generic = make_chain_robot(testing::youbot_chain(), testing::youbot_chain_options());
  const auto closed = make_youbot();
  ASSERT_EQ(generic->num_arm_joints(), 5);
  for (int i = 0; i < 5; ++i) {
    const auto& a = generic->joint_limits()[static_cast<std::size_t>(i)];
    const auto& b = closed->joint_limits()[static_cast<std::size_t>(i)];
    EXPECT_EQ(a.name, b.name);
    EXPECT_DOUBLE_EQ(a.lower, b.lower);
    EXPECT_DOUBLE_EQ(a.upper, b.upper);
  }
  EXPECT_DOUBLE_EQ(generic->base_height(), closed->base_height());
}

// Generic FK over the URDF equals the closed-form model on random configurations: the grasp frame
// and every collision body's pose.
TEST(YouBotUrdf, ForwardKinematicsEqualsClosedForm) {
  const auto generic = make_chain_robot(testing::youbot_chain(), testing::youbot_chain_options());
  const auto closed = make_youbot();
  Rng rng(15);
  std::vector<Pose> X_generic, X_closed;
  double worst = 0;
  for (int s = 0; s < 5000; ++s) {
    const RobotConfiguration q = random_configuration(*closed, rng);
    worst = std::max(worst, pose_difference(generic->gripper_pose(q), closed->gripper_pose(q)));
    generic->body_poses(q, X_generic);
    closed->body_poses(q, X_closed);
    ASSERT_EQ(X_generic.size(), X_closed.size());
    for (std::size_t b = 0; b < X_closed.size(); ++b) {
      const std::string& name = closed->bodies()[b].name;
      const auto it = std::find_if(generic->bodies().begin(), generic->bodies().end(),
                                   [&](const RobotBody& body) { return body.name == name; });
      ASSERT_NE(it, generic->bodies().end()) << name;
      const auto g = static_cast<std::size_t>(it - generic->bodies().begin());
      worst = std::max(worst, pose_difference(X_generic[g], X_closed[b]));
    }
  }
  EXPECT_LE(worst, 1e-9);
  std::printf("youBot URDF vs closed form, 5000 configurations: worst pose difference %.3g\n",
              worst);
}

TEST(YouBotUrdf, CollisionBodiesMatchTheClosedForm) {
  const auto generic = make_chain_robot(testing::youbot_chain(), testing::youbot_chain_options());
  const auto closed = make_youbot();
  ASSERT_EQ(generic->bodies().size(), closed->bodies().size());
  for (const RobotBody& expected : closed->bodies()) {
    const RobotBody* body = body_named(*generic, expected.name);
    ASSERT_NE(body, nullptr) << expected.name;
    EXPECT_EQ(body->role, expected.role) << expected.name;
    const auto& mine = body->geometry.primitives();
    const auto& theirs = expected.geometry.primitives();
    ASSERT_EQ(mine.size(), theirs.size()) << expected.name;
    for (std::size_t p = 0; p < mine.size(); ++p) {
      EXPECT_EQ(geometry::describe(mine[p].shape), geometry::describe(theirs[p].shape))
          << expected.name;
      EXPECT_LE(pose_difference(mine[p].X_FS, theirs[p].X_FS), 1e-12) << expected.name;
    }
  }
  // The gripper for grasp generation: the same palm boxes in G.
  const GripperGeometry& a = generic->gripper();
  const GripperGeometry& b = closed->gripper();
  EXPECT_DOUBLE_EQ(a.max_opening, b.max_opening);
  EXPECT_EQ(a.finger_size, b.finger_size);
  ASSERT_EQ(a.palm.size(), b.palm.size());
  for (std::size_t p = 0; p < a.palm.size(); ++p) {
    EXPECT_EQ(geometry::describe(a.palm[p].shape), geometry::describe(b.palm[p].shape));
    EXPECT_LE(pose_difference(a.palm[p].X_FS, b.palm[p].X_FS), 1e-9);
  }
}

// The computed pairs skip bodies that never move relative to each other and chain neighbours.
TEST(ChainRobot, SelfCollisionPairsSkipRigidAndAdjacentBodies) {
  const auto generic = make_chain_robot(testing::youbot_chain(), testing::youbot_chain_options());
  const auto index = [&](const std::string& name) {
    return static_cast<int>(body_named(*generic, name) - generic->bodies().data());
  };
  const auto has = [&](const std::string& a, const std::string& b) {
    const int i = index(a), j = index(b);
    for (const auto& [first, second] : generic->self_collision_pairs()) {
      if ((first == i && second == j) || (first == j && second == i)) return true;
    }
    return false;
  };
  EXPECT_FALSE(has("chassis", "top_cover"));      // one rigid group
  EXPECT_FALSE(has("arm_link_0", "arm_link_1"));  // one joint apart
  EXPECT_FALSE(has("arm_link_5", "palm"));        // fixed together
  EXPECT_FALSE(has("palm", "finger_left"));       // the gripper
  EXPECT_TRUE(has("chassis", "arm_link_3"));
  EXPECT_TRUE(has("arm_link_2", "palm"));
  EXPECT_TRUE(has("arm_link_1", "finger_right"));
}

TEST(ChainRobot, ExplicitPairsOverride) {
  ChainRobotOptions options = testing::youbot_chain_options();
  options.self_collision_pairs = {{"chassis", "palm"}, {"arm_link_2", "arm_link_4"}};
  const auto generic = make_chain_robot(testing::youbot_chain(), options);
  ASSERT_EQ(generic->self_collision_pairs().size(), 2u);
  EXPECT_EQ(
      generic->bodies()[static_cast<std::size_t>(generic->self_collision_pairs()[0].second)].name,
      "palm");
  options.self_collision_pairs = {{"chassis", "hand"}};
  EXPECT_THROW(make_chain_robot(testing::youbot_chain(), options), InputError);
}

// The analytic delegate agrees with the chain, else the model is refused.
TEST(ChainRobot, AnalyticYouBotIkIsChecked) {
  ChainRobotOptions options = testing::youbot_chain_options();
  options.base = BaseMode::kMobile;
  options.analytic = make_youbot();
  const auto generic = make_chain_robot(testing::youbot_chain(), options);
  Rng rng(3);
  const RobotConfiguration q = random_configuration(*generic, rng);
  const Pose X_WG = generic->gripper_pose(q);
  EXPECT_FALSE(generic->inverse_kinematics(X_WG, q.base).empty());
  EXPECT_THROW(make_chain_robot(testing::ur5e_chain(), options), InputError);
  // Without the closed form, a mobile base takes its placements from a reachability map.
  options.analytic = nullptr;
  options.reach_map.samples = 20'000;
  const auto mapped = make_chain_robot(testing::youbot_chain(), options);
  ASSERT_NE(chain_robot_map(*mapped).map, nullptr);
  EXPECT_FALSE(chain_robot_map(*mapped).map->bearing_free());  // joint 1 turns 338 degrees only
}

// FK(IK(X)) = X within 1e-6 for every solution, all within limits, on reachable poses (FK of
// random configurations); the configuration drawn is among the solutions for most poses.
void expect_round_trips(const KinematicChain& chain, const ChainRobotOptions& options, int poses,
                        double min_solved, double min_recall) {
  const auto model = make_chain_robot(chain, options);
  Rng rng(7);
  int solved = 0, recalled = 0, total_solutions = 0;
  for (int s = 0; s < poses; ++s) {
    RobotConfiguration q = random_configuration(*model, rng);
    q.base = {};
    const Pose X_WG = model->gripper_pose(q);
    const std::vector<IkSolution> solutions = model->inverse_kinematics(X_WG, q.base);
    solved += solutions.empty() ? 0 : 1;
    total_solutions += static_cast<int>(solutions.size());
    bool found_q = false;
    for (const IkSolution& solution : solutions) {
      ASSERT_TRUE(model->within_limits(solution.arm));
      RobotConfiguration back = q;
      back.arm = solution.arm;
      ASSERT_LE(translation_distance(model->gripper_pose(back), X_WG), 1e-6);
      ASSERT_LE(rotation_distance(model->gripper_pose(back), X_WG), 1e-6);
      double difference = 0;
      for (int i = 0; i < q.arm.size; ++i) {
        // Up to whole turns: the IK returns one representative per turn (see chain_robot.h).
        difference =
            std::max(difference, std::abs(std::remainder(solution.arm[i] - q.arm[i], 2 * kPi)));
      }
      found_q = found_q || difference < 1e-4;
    }
    recalled += found_q ? 1 : 0;
  }
  std::printf("%s: %d poses, %d solved, %d with the drawn configuration, %.2f solutions each\n",
              options.name.c_str(), poses, solved, recalled,
              static_cast<double>(total_solutions) / poses);
  EXPECT_GE(solved, static_cast<int>(min_solved * poses));
  EXPECT_GE(recalled, static_cast<int>(min_recall * poses));
}

TEST(ChainIk, Ur5eRoundTrips) {
  expect_round_trips(testing::ur5e_chain(), testing::ur5e_options(), 200, 0.99, 0.8);
}

// The same on thousands of poses (label slow).
TEST(ChainIkSlow, Ur5eRoundTrips) {
  expect_round_trips(testing::ur5e_chain(), testing::ur5e_options(), 3000, 0.99, 0.8);
}

TEST(ChainIkSlow, YouBotFiveJointRoundTrips) {
  expect_round_trips(testing::youbot_chain(), testing::youbot_chain_options(), 3000, 0.85, 0.7);
}

// Why the chair keeps the youBot's closed-form IK: from the same restarts the numerical IK on the
// 5-joint chain finds only part of the closed form's solutions, so the domains would shrink.
TEST(ChainIk, YouBotNumericalFindsFewerSolutionsThanClosedForm) {
  const auto generic = make_chain_robot(testing::youbot_chain(), testing::youbot_chain_options());
  const auto closed = make_youbot();
  Rng rng(11);
  std::size_t numerical = 0, analytic = 0;
  for (int s = 0; s < 200; ++s) {
    RobotConfiguration q = random_configuration(*closed, rng);
    q.base = {};
    const Pose X_WG = closed->gripper_pose(q);
    numerical += generic->inverse_kinematics(X_WG, {}).size();
    analytic += closed->inverse_kinematics(X_WG, {}).size();
  }
  std::printf("youBot, 200 poses: numerical IK %zu solutions, closed form %zu\n", numerical,
              analytic);
  EXPECT_LT(numerical, analytic);
  EXPECT_GT(numerical, analytic / 3);
}

TEST(ChainIk, YouBotFiveJointRoundTrips) {
  expect_round_trips(testing::youbot_chain(), testing::youbot_chain_options(), 200, 0.85, 0.7);
}

TEST(ChainIk, DeterministicForASeed) {
  const KinematicChain chain = testing::ur5e_chain();
  const ChainRobotOptions options = testing::ur5e_options();
  const Pose X_BG = make_pose(Vec3(0.4, 0.2, 0.3), rot_rpy(kPi, 0.2, 0.5));
  const auto first = chain_inverse_kinematics(chain, options.X_TG, X_BG, 5, 24);
  const auto second = chain_inverse_kinematics(chain, options.X_TG, X_BG, 5, 24);
  ASSERT_FALSE(first.empty());
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t s = 0; s < first.size(); ++s) {
    for (int i = 0; i < 6; ++i) EXPECT_EQ(first[s].arm[i], second[s].arm[i]);
  }
  // Distinct: no two solutions closer than the distinctness threshold.
  for (std::size_t a = 0; a < first.size(); ++a) {
    for (std::size_t b = a + 1; b < first.size(); ++b) {
      double difference = 0;
      for (int i = 0; i < 6; ++i) {
        difference = std::max(difference, std::abs(first[a].arm[i] - first[b].arm[i]));
      }
      EXPECT_GT(difference, 1e-5);
    }
  }
}

TEST(ChainIk, UnreachablePoseHasNoSolution) {
  const auto model = make_chain_robot(testing::ur5e_chain(), testing::ur5e_options());
  EXPECT_TRUE(model->inverse_kinematics(make_pose(Vec3(2.0, 0, 0.3)), {}).empty());
  // The youBot's 5 joints cannot reach a pose off the arm plane.
  const auto youbot = make_chain_robot(testing::youbot_chain(), testing::youbot_chain_options());
  const Pose X_WG = make_pose(Vec3(0.45, 0.10, 0.20), rot_rpy(0, kPi / 2, 0));
  EXPECT_TRUE(youbot->inverse_kinematics(X_WG, {}).empty());
  EXPECT_TRUE(make_youbot()->inverse_kinematics(X_WG, {}).empty());
}

TEST(ChainRobot, FixedBaseOffersTheMountOnly) {
  const auto model = make_chain_robot(testing::ur5e_chain(), testing::ur5e_options());
  RobotConfiguration q;
  q.arm.size = 6;
  q.arm[1] = -1.0;
  q.arm[2] = 1.2;
  const Pose X_WG = model->gripper_pose(q);
  const auto placements = model->base_placements(X_WG, {});
  ASSERT_EQ(placements.size(), 1u);
  EXPECT_EQ(placements[0].x, 0.0);
  EXPECT_TRUE(model->base_placements(make_pose(Vec3(3, 0, 0)), {}).empty());
}

}  // namespace
}  // namespace tenon::robot
