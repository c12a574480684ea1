// A robot model placed in the world: on a floor every pose is the model's lifted by the floor
// height, bit for bit; on a general mount pose it is X_WR composed with the model's; and the
// root frame R is the one the model's IK takes its gripper pose in.

#include <gtest/gtest.h>

#include <vector>

#include "tenon/core/random.h"
#include "tenon/robot/robot_in_world.h"
#include "tenon/robot/youbot.h"

namespace tenon::robot {
namespace {

RobotConfiguration random_configuration(const RobotModel& model, Rng& rng) {
  RobotConfiguration q;
  q.base = {rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-kPi, kPi)};
  const auto limits = model.joint_limits();
  q.arm.size = model.num_arm_joints();
  for (int i = 0; i < q.arm.size; ++i) {
    q.arm[i] = rng.uniform(limits[static_cast<std::size_t>(i)].lower,
                           limits[static_cast<std::size_t>(i)].upper);
  }
  q.gripper_opening = rng.uniform(0, model.gripper().max_opening);
  return q;
}

void expect_lifted(const Pose& X_RT, const Pose& X_WT, double height) {
  EXPECT_EQ(X_WT.linear(), X_RT.linear());
  EXPECT_EQ(X_WT.translation().x(), X_RT.translation().x());
  EXPECT_EQ(X_WT.translation().y(), X_RT.translation().y());
  EXPECT_EQ(X_WT.translation().z(), X_RT.translation().z() + height);
}

TEST(RobotInWorld, OnAFloorEveryPoseIsTheModelsLiftedByTheFloorHeight) {
  const auto model = make_youbot();
  for (const double height : {0.0, 0.35, -0.2}) {
    const auto world = RobotInWorld::on_floor(*model, height);
    Rng rng(7);
    std::vector<Pose> X_RB, X_WB;
    for (int trial = 0; trial < 50; ++trial) {
      const auto q = random_configuration(*model, rng);
      model->body_poses(q, X_RB);
      world.body_poses(q, X_WB);
      ASSERT_EQ(X_WB.size(), X_RB.size());
      for (std::size_t b = 0; b < X_WB.size(); ++b) expect_lifted(X_RB[b], X_WB[b], height);
      expect_lifted(model->gripper_pose(q), world.gripper_pose(q), height);
    }
  }
}

TEST(RobotInWorld, OnAMountPoseEveryPoseIsComposedWithIt) {
  const auto model = make_youbot();
  const Pose X_WR = make_pose_xyz_rpy(1.0, -2.0, 0.75, 0.1, -0.2, 0.9);
  const RobotInWorld world(*model, X_WR);
  EXPECT_LT(translation_distance(world.X_RW() * X_WR, Pose::Identity()), 1e-15);
  EXPECT_LT(rotation_distance(world.X_RW() * X_WR, Pose::Identity()), 1e-15);
  Rng rng(8);
  std::vector<Pose> X_RB, X_WB;
  for (int trial = 0; trial < 50; ++trial) {
    const auto q = random_configuration(*model, rng);
    model->body_poses(q, X_RB);
    world.body_poses(q, X_WB);
    for (std::size_t b = 0; b < X_WB.size(); ++b) {
      EXPECT_LT(translation_distance(X_WB[b], X_WR * X_RB[b]), 1e-12);
      EXPECT_LT(rotation_distance(X_WB[b], X_WR * X_RB[b]), 1e-12);
    }
    const Pose X_WG = world.gripper_pose(q);
    EXPECT_LT(translation_distance(X_WG, X_WR * model->gripper_pose(q)), 1e-12);
  }
}

TEST(RobotInWorld, WorldBodiesBoundEveryBodyAndTheRobot) {
  const auto model = make_youbot();
  const auto world = RobotInWorld::on_floor(*model, 0.4);
  Rng rng(9);
  WorldBodies posed;
  std::vector<Pose> X_WB;
  for (int trial = 0; trial < 20; ++trial) {
    const auto q = random_configuration(*model, rng);
    world.world_bodies(q, posed);
    world.body_poses(q, X_WB);
    const auto bodies = model->bodies();
    ASSERT_EQ(posed.X_WB.size(), bodies.size());
    ASSERT_EQ(posed.body_aabbs.size(), bodies.size());
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      EXPECT_EQ(posed.X_WB[b].matrix(), X_WB[b].matrix());
      const auto expected = bodies[b].geometry.local_aabb().transformed(X_WB[b]);
      EXPECT_EQ(posed.body_aabbs[b].min, expected.min);
      EXPECT_EQ(posed.body_aabbs[b].max, expected.max);
      EXPECT_TRUE((posed.robot_aabb.min.array() <= expected.min.array()).all());
      EXPECT_TRUE((posed.robot_aabb.max.array() >= expected.max.array()).all());
    }
    // The chassis (body 0) reaches down to the floor, which is now 0.4 m up.
    ASSERT_EQ(bodies[0].name, "chassis");
    EXPECT_NEAR(posed.body_aabbs[0].min.z(), 0.4, 1e-9);
  }
}

TEST(RobotInWorld, TheModelReachesAWorldGripperPoseGivenInTheRootFrame) {
  const auto model = make_youbot();
  const auto world = RobotInWorld::on_floor(*model, 0.5);
  Rng rng(10);
  for (int trial = 0; trial < 50; ++trial) {
    const auto q = random_configuration(*model, rng);
    const Pose X_WG = world.gripper_pose(q);
    const auto solutions = model->inverse_kinematics(world.X_RW() * X_WG, q.base);
    ASSERT_FALSE(solutions.empty()) << "trial " << trial;
    for (const auto& solution : solutions) {
      const Pose reached = world.gripper_pose({q.base, solution.arm, q.gripper_opening});
      EXPECT_LT(translation_distance(reached, X_WG), 1e-9) << "trial " << trial;
      EXPECT_LT(rotation_distance(reached, X_WG), 1e-9) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace tenon::robot
