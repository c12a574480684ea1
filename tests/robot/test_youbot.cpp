#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/core/random.h"
#include "tenon/robot/youbot.h"

namespace tenon::robot {
namespace {

constexpr double kDeg = kPi / 180;
constexpr double kBaseHeight = 0.084;

// Net-angle offsets of the URDF (candle pose = all net angles zero).
constexpr double kJ1 = 2.967060, kJ2 = 1.134464, kJ3 = 2.548181, kJ4 = 1.788962, kJ5 = 2.923426;

JointVector joints(double q1, double q2, double q3, double q4, double q5) {
  JointVector q;
  q.size = 5;
  q[0] = q1;
  q[1] = q2;
  q[2] = q3;
  q[3] = q4;
  q[4] = q5;
  return q;
}

// URDF joint values from net angles (rad).
JointVector from_net(double t1, double t2, double t3, double t4, double t5) {
  return joints(kJ1 - t1, t2 + kJ2, t3 - kJ3, t4 + kJ4, kJ5 - t5);
}

int body_index(const RobotModel& robot, const std::string& name) {
  const auto bodies = robot.bodies();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].name == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no body named " << name;
  return -1;
}

// arm_link_5 in base_link, from body_poses with the base at the world origin.
Pose arm_link_5_in_base(const RobotModel& robot, const JointVector& arm) {
  std::vector<Pose> X_WB;
  robot.body_poses({PlanarPose{}, arm, 0.0}, X_WB);
  Pose X_WL = make_pose(Vec3(0, 0, kBaseHeight));
  return X_WL.inverse() * X_WB[static_cast<std::size_t>(body_index(robot, "arm_link_5"))];
}

// The closed-form forward kinematics of the planar arm, written independently of the URDF chain.
Pose closed_form_arm_link_5(const JointVector& q) {
  const double t1 = kJ1 - q[0], t2 = q[1] - kJ2, t3 = q[2] + kJ3, t4 = q[3] - kJ4, t5 = kJ5 - q[4];
  const Vec3 c(0.167, 0, 0.142), z = Vec3::UnitZ();
  const Vec3 u(std::cos(t1), std::sin(t1), 0), n(-std::sin(t1), std::cos(t1), 0);
  const double phi = t2 + t3 + t4;
  const Vec3 shoulder = c + 0.033 * u + 0.019 * z;
  const Vec3 elbow = shoulder + 0.155 * (std::sin(t2) * u + std::cos(t2) * z);
  const Vec3 wrist = elbow + 0.135 * (std::sin(t2 + t3) * u + std::cos(t2 + t3) * z);
  const Vec3 a = std::sin(phi) * u + std::cos(phi) * z;
  const Vec3 x4 = std::cos(phi) * u - std::sin(phi) * z;
  Mat3 R;
  R.col(0) = std::cos(t5) * x4 + std::sin(t5) * n;
  R.col(1) = -std::sin(t5) * x4 + std::cos(t5) * n;
  R.col(2) = a;
  return make_pose(wrist + 0.130 * a - 0.002 * x4, R);
}

JointVector random_joints(const RobotModel& robot, Rng& rng) {
  JointVector q;
  q.size = robot.num_arm_joints();
  const auto limits = robot.joint_limits();
  for (int i = 0; i < q.size; ++i) {
    q[i] = rng.uniform(limits[static_cast<std::size_t>(i)].lower,
                       limits[static_cast<std::size_t>(i)].upper);
  }
  return q;
}

PlanarPose random_base(Rng& rng) {
  return {rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-kPi, kPi)};
}

double joint_distance(const JointVector& a, const JointVector& b) {
  double d = 0;
  for (int i = 0; i < a.size; ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

std::string describe(const JointVector& q) {
  std::string text = "(";
  for (int i = 0; i < q.size; ++i) text += (i ? ", " : "") + std::to_string(q[i]);
  return text + ")";
}

void expect_pose_near(const Pose& actual, const Pose& expected, double tolerance,
                      const std::string& context) {
  EXPECT_LT(translation_distance(actual, expected), tolerance) << context;
  EXPECT_LT((actual.linear() - expected.linear()).cwiseAbs().maxCoeff(), tolerance) << context;
}

TEST(YouBotKinematics, MatchesTheFourReferenceVectors) {
  const auto robot = make_youbot();
  struct Case {
    JointVector q;
    Vec3 p5;
    Mat3 R;
  };
  Mat3 r2, r4;
  r2 << 0.8570, 0.3679, 0.3609, -0.3709, 0.9265, -0.0636, -0.3578, -0.0793, 0.9304;
  r4 << -0.7071, -0.7071, 0, -0.6124, 0.6124, 0.5, -0.3536, 0.3536, -0.8660;
  const Case cases[] = {
      {joints(2.967060, 1.134464, -2.548181, 1.788962, 2.923426), Vec3(0.1980, 0, 0.5810),
       Mat3::Identity()},
      {joints(0, 0, 0, 0, 0), Vec3(0.1903, -0.0041, 0.3678), r2},
      {joints(2.967060, 2.705260, -2.548181, 1.788962, 2.923426), Vec3(0.6200, 0, 0.1630),
       Mat3::Zero()},
      {joints(1.396263, 1.658063, -1.500983, 2.836160, 2.138028), Vec3(0.1670, 0.3122, 0.1837), r4},
  };
  for (int i = 0; i < 4; ++i) {
    const Case& c = cases[i];
    const Pose X_L5 = arm_link_5_in_base(*robot, c.q);
    EXPECT_LT((X_L5.translation() - c.p5).cwiseAbs().maxCoeff(), 1e-3) << "vector " << i + 1;
    if (i == 2) {
      // Only the approach is given for the stretched pose: straight ahead along base x.
      EXPECT_LT((X_L5.linear().col(2) - Vec3::UnitX()).norm(), 1e-3);
    } else {
      EXPECT_LT((X_L5.linear() - c.R).cwiseAbs().maxCoeff(), 1e-3) << "vector " << i + 1;
    }
  }
}

TEST(YouBotKinematics, UrdfChainAgreesWithClosedFormEverywhere) {
  const auto robot = make_youbot();
  Rng rng(2015);
  for (int i = 0; i < 1000; ++i) {
    const JointVector q = random_joints(*robot, rng);
    expect_pose_near(arm_link_5_in_base(*robot, q), closed_form_arm_link_5(q), 1e-12,
                     "seed 2015 sample " + std::to_string(i));
  }
}

TEST(YouBotKinematics, GraspFrameIsTheFingerPadCentreOnThePalmAxes) {
  const auto robot = make_youbot();
  Rng rng(11);
  for (int i = 0; i < 100; ++i) {
    const RobotConfiguration q{random_base(rng), random_joints(*robot, rng), 0.01};
    std::vector<Pose> X_WB;
    robot->body_poses(q, X_WB);
    const Pose X_W5 = X_WB[static_cast<std::size_t>(body_index(*robot, "arm_link_5"))];
    expect_pose_near(robot->gripper_pose(q), X_W5 * make_pose(Vec3(0.004, 0, 0.0564)), 1e-12,
                     "sample " + std::to_string(i));
  }
}

TEST(YouBotKinematics, BaseLinkSitsAtBaseHeightTurnedByTheYaw) {
  const auto robot = make_youbot();
  EXPECT_DOUBLE_EQ(robot->base_height(), 0.084);
  const RobotConfiguration q{{1.0, -2.0, kPi / 2}, from_net(0, 0, 0, 0, 0), 0.0};
  std::vector<Pose> X_WB;
  robot->body_poses(q, X_WB);
  const Pose X_WL = X_WB[static_cast<std::size_t>(body_index(*robot, "chassis"))];
  EXPECT_LT((X_WL.translation() - Vec3(1.0, -2.0, 0.084)).norm(), 1e-12);
  EXPECT_LT((X_WL.linear().col(0) - Vec3::UnitY()).norm(), 1e-12);
  // Candle: arm_link_5 straight above the joint-1 axis, 0.167 ahead of base_link.
  EXPECT_LT((robot->gripper_pose(q).translation() -
             Vec3(1.0, -2.0 + 0.198 + 0.004, 0.084 + 0.581 + 0.0564))
                .norm(),
            1e-3);
}

TEST(YouBotLimits, UrdfAndDriverRanges) {
  const auto urdf = make_youbot();
  const auto hardware = make_youbot({.hardware_joint_limits = true});
  ASSERT_EQ(urdf->num_arm_joints(), 5);
  ASSERT_EQ(hardware->num_arm_joints(), 5);
  const double urdf_lower[] = {0, 0, -5.183628, 0, 0};
  const double urdf_upper[] = {5.899213, 2.705260, 0, 3.577925, 5.846853};
  const double driver_lower[] = {0.010069, 0.010069, -5.026548, 0.022124, 0.110619};
  const double driver_upper[] = {5.840140, 2.617994, -0.015708, 3.429203, 5.641592};
  for (int i = 0; i < 5; ++i) {
    const JointLimit& u = urdf->joint_limits()[static_cast<std::size_t>(i)];
    const JointLimit& h = hardware->joint_limits()[static_cast<std::size_t>(i)];
    EXPECT_EQ(u.name, "arm_joint_" + std::to_string(i + 1));
    EXPECT_EQ(h.name, u.name);
    EXPECT_NEAR(u.lower, urdf_lower[i], 1e-9);
    EXPECT_NEAR(u.upper, urdf_upper[i], 1e-9);
    EXPECT_NEAR(h.lower, driver_lower[i], 1e-6);
    EXPECT_NEAR(h.upper, driver_upper[i], 1e-6);
    EXPECT_GT(h.lower, u.lower);
    EXPECT_LT(h.upper, u.upper);
  }
  EXPECT_TRUE(urdf->within_limits(joints(0, 0, 0, 0, 0)));
  EXPECT_FALSE(hardware->within_limits(joints(0, 0, 0, 0, 0)));
  EXPECT_FALSE(urdf->within_limits(joints(0, 0, 0.001, 0, 0)));
  JointVector too_short = joints(1, 1, -1, 1, 1);
  too_short.size = 4;
  EXPECT_FALSE(urdf->within_limits(too_short));
}

void check_round_trip(const RobotModel& robot, std::uint64_t seed, int count,
                      const std::function<JointVector(Rng&)>& sample) {
  Rng rng(seed);
  int failures = 0;
  for (int i = 0; i < count && failures < 10; ++i) {
    const JointVector q = sample(rng);
    const PlanarPose base = random_base(rng);
    const Pose X_WG = robot.gripper_pose({base, q, 0.0});
    const auto solutions = robot.inverse_kinematics(X_WG, base);
    const std::string context =
        "seed " + std::to_string(seed) + " sample " + std::to_string(i) + " q " + describe(q);
    bool found = false;
    for (const IkSolution& s : solutions) {
      EXPECT_TRUE(robot.within_limits(s.arm, 0.0)) << context << " answer " << describe(s.arm);
      EXPECT_GE(s.branch, 0);
      EXPECT_LE(s.branch, 3);
      const Pose X = robot.gripper_pose({base, s.arm, 0.0});
      if (translation_distance(X, X_WG) > 1e-8 ||
          (X.linear() - X_WG.linear()).cwiseAbs().maxCoeff() > 1e-8) {
        ADD_FAILURE() << context << ": answer " << describe(s.arm) << " misses the pose";
        ++failures;
      }
      if (joint_distance(s.arm, q) < 1e-8) found = true;
    }
    if (!found) {
      ADD_FAILURE() << context << ": generating configuration not among " << solutions.size()
                    << " answers";
      ++failures;
    }
  }
}

TEST(YouBotIk, RoundTripOfRandomConfigurations) {
  const auto robot = make_youbot();
  check_round_trip(*robot, 20150526, 5000, [&](Rng& rng) { return random_joints(*robot, rng); });
}

TEST(YouBotIk, RoundTripWithDriverLimits) {
  const auto robot = make_youbot({.hardware_joint_limits = true});
  check_round_trip(*robot, 77, 2000, [&](Rng& rng) { return random_joints(*robot, rng); });
}

TEST(YouBotIk, RoundTripOfVerticalApproaches) {
  const auto robot = make_youbot();
  // theta2 + theta3 + theta4 = pi (top-down) or 0 (straight up), everything else random.
  check_round_trip(*robot, 4242, 2000, [&](Rng& rng) {
    for (;;) {
      JointVector q = random_joints(*robot, rng);
      const double target = rng.uniform() < 0.8 ? kPi : 0.0;
      const double t2 = q[1] - kJ2, t3 = q[2] + kJ3;
      q[3] = wrap_angle(target - t2 - t3) + kJ4;
      if (robot->within_limits(q, 0.0)) return q;
    }
  });
}

TEST(YouBotIk, FindsBothElbowsAndTheFlippedBranch) {
  const auto robot = make_youbot();
  // Reaching forward and down, bent elbow: the other elbow is also inside the limits.
  const JointVector q = from_net(20 * kDeg, 30 * kDeg, 40 * kDeg, 30 * kDeg, 30 * kDeg);
  const PlanarPose base{0.5, 0.2, 0.3};
  const auto solutions = robot->inverse_kinematics(robot->gripper_pose({base, q, 0}), base);
  bool elbow_up = false, elbow_down = false;
  for (const auto& s : solutions) {
    elbow_up |= (s.branch & 2) == 0 && s.arm[2] + kJ3 > 0;
    elbow_down |= (s.branch & 2) != 0 && s.arm[2] + kJ3 < 0;
  }
  EXPECT_TRUE(elbow_up);
  EXPECT_TRUE(elbow_down);

  // The arm leaning back over itself with the approach pointing toward the joint-1 axis.
  const JointVector back = from_net(0, -30 * kDeg, -40 * kDeg, -20 * kDeg, 0);
  const auto back_solutions = robot->inverse_kinematics(robot->gripper_pose({base, back, 0}), base);
  bool flipped = false;
  for (const auto& s : back_solutions) flipped |= (s.branch & 1) != 0;
  EXPECT_TRUE(flipped);
}

TEST(YouBotIk, PoseOutsideTheArmPlaneHasNoSolution) {
  const auto robot = make_youbot();
  const JointVector q = from_net(20 * kDeg, 30 * kDeg, 40 * kDeg, 50 * kDeg, 10 * kDeg);
  const PlanarPose base{0, 0, 0};
  const Pose X_WG = robot->gripper_pose({base, q, 0});
  ASSERT_FALSE(robot->inverse_kinematics(X_WG, base).empty());
  // Shift sideways to the arm plane by 1 mm: the five-joint arm cannot follow.
  const Vec3 normal(-std::sin(20 * kDeg), std::cos(20 * kDeg), 0);
  Pose shifted = X_WG;
  shifted.translation() += 1e-3 * normal;
  EXPECT_TRUE(robot->inverse_kinematics(shifted, base).empty());
  // Tilt the approach out of the plane about the approach-perpendicular in-plane axis.
  Pose tilted = X_WG;
  tilted.linear() =
      Eigen::AngleAxisd(1e-4, X_WG.linear().col(0)).toRotationMatrix() * X_WG.linear();
  tilted.translation() = X_WG.translation();
  EXPECT_TRUE(robot->inverse_kinematics(tilted, base).empty());
  // Out of reach.
  Pose far = X_WG;
  far.translation() += 2.0 * Vec3(std::cos(20 * kDeg), std::sin(20 * kDeg), 0);
  EXPECT_TRUE(robot->inverse_kinematics(far, base).empty());
}

// Gripper poses produced by a random configuration from a random base.
struct Target {
  Pose X_WG;
  PlanarPose base;
  JointVector q;
};

Target random_target(const RobotModel& robot, Rng& rng, bool vertical) {
  JointVector q = random_joints(robot, rng);
  if (vertical) {
    for (;;) {
      q = random_joints(robot, rng);
      const double pitch = rng.uniform() < 0.8 ? kPi : 0.0;  // mostly top-down, some straight up
      q[3] = wrap_angle(pitch - (q[1] - kJ2) - (q[2] + kJ3)) + kJ4;
      if (robot.within_limits(q, 0.0)) break;
    }
  }
  const PlanarPose base = random_base(rng);
  return {robot.gripper_pose({base, q, 0.0}), base, q};
}

void check_placements(bool vertical, std::uint64_t seed, int count) {
  const auto robot = make_youbot();
  const BasePlacementResolution resolution{.distance_step = 0.03, .yaw_step = 15 * kDeg};
  Rng rng(seed);
  int covered = 0;
  std::size_t total = 0;
  for (int i = 0; i < count; ++i) {
    const Target target = random_target(*robot, rng, vertical);
    const auto placements = robot->base_placements(target.X_WG, resolution);
    total += placements.size();
    const std::string context = "seed " + std::to_string(seed) + " sample " + std::to_string(i);
    double nearest = 1e300;
    for (const PlanarPose& base : placements) {
      const auto solutions = robot->inverse_kinematics(target.X_WG, base);
      ASSERT_FALSE(solutions.empty())
          << context << " base " << base.x << " " << base.y << " " << base.yaw;
      for (const IkSolution& s : solutions) {
        const Pose X = robot->gripper_pose({base, s.arm, 0.0});
        ASSERT_LT(translation_distance(X, target.X_WG), 1e-8) << context;
        ASSERT_LT((X.linear() - target.X_WG.linear()).cwiseAbs().maxCoeff(), 1e-8) << context;
      }
      const double d = std::hypot(base.x - target.base.x, base.y - target.base.y) +
                       0.167 * std::abs(wrap_angle(base.yaw - target.base.yaw));
      nearest = std::min(nearest, d);
    }
    // The family is sampled densely enough to come near the base the pose was made from.
    const double bound = resolution.distance_step + 0.5 * resolution.yaw_step;
    if (nearest < bound) ++covered;
  }
  EXPECT_GE(covered, count * 98 / 100) << "out of " << count;
  EXPECT_GT(total, static_cast<std::size_t>(count)) << "placements in all";
}

// The work bound is an upper bound of the placements returned, vertical approaches included, and
// grows as the steps shrink.
TEST(YouBotBasePlacement, WorkBoundCoversThePlacementsReturned) {
  const auto robot = make_youbot();
  Rng rng(11);
  for (const BasePlacementResolution resolution :
       {BasePlacementResolution{.distance_step = 0.03, .yaw_step = 15 * kDeg},
        BasePlacementResolution{.distance_step = 0.01, .yaw_step = 5 * kDeg}}) {
    const double bound = robot->base_placement_work_bound(resolution);
    for (int i = 0; i < 40; ++i) {
      const Target target = random_target(*robot, rng, i % 2 == 0);
      EXPECT_LE(static_cast<double>(robot->base_placements(target.X_WG, resolution).size()), bound);
    }
  }
  EXPECT_GT(robot->base_placement_work_bound({.distance_step = 1e-9, .yaw_step = 1e-8}), 1e20);
}

TEST(YouBotBasePlacement, EveryPlacementReachesNonVerticalPoses) {
  check_placements(false, 9, 300);
}

TEST(YouBotBasePlacement, EveryPlacementReachesVerticalPoses) {
  check_placements(true, 10, 60);
}

TEST(YouBotBasePlacement, DeterministicAndInvariantToWorldShift) {
  const auto robot = make_youbot();
  Rng rng(5);
  const Target target = random_target(*robot, rng, false);
  const auto first = robot->base_placements(target.X_WG, {});
  const auto second = robot->base_placements(target.X_WG, {});
  ASSERT_EQ(first.size(), second.size());
  ASSERT_FALSE(first.empty());
  Pose moved = target.X_WG;
  moved.translation() += Vec3(1.5, -0.5, 0);
  const auto shifted = robot->base_placements(moved, {});
  ASSERT_EQ(shifted.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].x, second[i].x);
    EXPECT_EQ(first[i].yaw, second[i].yaw);
    EXPECT_NEAR(shifted[i].x, first[i].x + 1.5, 1e-9);
    EXPECT_NEAR(shifted[i].y, first[i].y - 0.5, 1e-9);
    EXPECT_NEAR(shifted[i].yaw, first[i].yaw, 1e-9);
  }
}

void expect_same_placements(const std::vector<PlanarPose>& got,
                            const std::vector<PlanarPose>& expected, const std::string& context) {
  ASSERT_EQ(got.size(), expected.size()) << context;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].x, expected[i].x) << context << " placement " << i;
    EXPECT_EQ(got[i].y, expected[i].y) << context << " placement " << i;
    EXPECT_EQ(got[i].yaw, expected[i].yaw) << context << " placement " << i;
  }
}

// The model remembers each line's reach scan for later gripper poses with the same height and
// pitch: a shifted pose reads it, and a vertical approach turned about z reads the scans of the
// same height with other roll fits. Whatever it remembers, from one thread or two at once, each
// pose gets, to the bit, what a model that never saw another pose computes.
TEST(YouBotBasePlacement, RememberedReachScansGiveWhatAFreshModelComputes) {
  const BasePlacementResolution resolution{.distance_step = 0.03, .yaw_step = 15 * kDeg};
  Rng rng(17);
  std::vector<Pose> poses;
  for (int i = 0; i < 24; ++i) {
    const Target target = random_target(*make_youbot(), rng, i % 2 == 0);
    poses.push_back(target.X_WG);
    Pose shifted = target.X_WG;
    shifted.translation() += Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), 0);
    poses.push_back(shifted);
    poses.push_back(make_pose(Vec3::Zero(), rot_z(rng.uniform(-kPi, kPi))) * target.X_WG);
  }
  // A horizontal approach with the fingers up and with them down (joint 5 reaches the second
  // from the flipped branch only): the wrist point is 8 mm lower or higher, so the second is
  // raised by that and by a few ulps either way, and one of them meets the first's wrist height to
  // the bit, with the same pitch and other roll fits.
  for (const double height : {0.15, 0.3}) {
    poses.push_back(make_pose(Vec3(0.4, -0.2, height), rot_y(kPi / 2)));
    double raised = height + 0.008;
    for (int ulp = 0; ulp < 4; ++ulp) raised = std::nextafter(raised, 0.0);
    for (int ulp = 0; ulp < 9; ++ulp, raised = std::nextafter(raised, 1.0)) {
      poses.push_back(make_pose(Vec3(0.4, -0.2, raised), rot_y(kPi / 2) * rot_z(kPi)));
    }
  }
  std::vector<std::vector<PlanarPose>> fresh;
  std::size_t reachable = 0;
  for (const Pose& X_WG : poses) {
    fresh.push_back(make_youbot()->base_placements(X_WG, resolution));
    if (!fresh.back().empty()) ++reachable;
  }
  ASSERT_GT(reachable, poses.size() / 2);

  const auto warm = make_youbot();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    expect_same_placements(warm->base_placements(poses[i], resolution), fresh[i],
                           "one thread, pose " + std::to_string(i));
  }
  // Two threads on a new model, in opposite orders, so that each reads scans the other made.
  const auto shared = make_youbot();
  std::vector<std::vector<PlanarPose>> forward(poses.size()), backward(poses.size());
  std::thread other([&] {
    for (std::size_t i = poses.size(); i-- > 0;) {
      backward[i] = shared->base_placements(poses[i], resolution);
    }
  });
  for (std::size_t i = 0; i < poses.size(); ++i) {
    forward[i] = shared->base_placements(poses[i], resolution);
  }
  other.join();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    expect_same_placements(forward[i], fresh[i], "two threads, pose " + std::to_string(i));
    expect_same_placements(backward[i], fresh[i],
                           "two threads, other order, pose " + std::to_string(i));
  }
}

TEST(YouBotBasePlacement, UnreachableHeightGivesNothing) {
  const auto robot = make_youbot();
  const Pose high = make_pose(Vec3(0, 0, 1.5), rot_y(kPi / 2));
  EXPECT_TRUE(robot->base_placements(high, {}).empty());
  EXPECT_THROW((void)robot->base_placements(high, {.distance_step = 0}), InputError);
}

// The refusal a too fine resolution gets: an input error naming the step and the count it needs.
void expect_refused(const RobotModel& robot, const Pose& X_WG,
                    const BasePlacementResolution& resolution,
                    const std::vector<std::string>& fragments) {
  try {
    (void)robot.base_placements(X_WG, resolution);
    ADD_FAILURE() << "expected the resolution to be refused";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    const std::string message = e.what();
    for (const std::string& fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos) << fragment << " in: " << message;
    }
  }
}

TEST(YouBotBasePlacement, YawStepTooFineForAnIntIsRefusedNotOutOfReach) {
  // 1e-12 rad asks for 5.9e12 yaws: converted to int it wrapped and gave no placement at all.
  const auto robot = make_youbot();
  Rng rng(5);
  const Target target = random_target(*robot, rng, false);
  ASSERT_FALSE(robot->base_placements(target.X_WG, {}).empty());
  expect_refused(*robot, target.X_WG, {.distance_step = 0.02, .yaw_step = 1e-12},
                 {"yaw_step", "joint-1 window", "5.89921e+12 samples", "10000000 allowed"});
}

TEST(YouBotBasePlacement, AzimuthsOfAVerticalApproachAreCountedSafely) {
  // A step just fine enough for the joint-1 window but not for the full turn of azimuths.
  const auto robot = make_youbot();
  const double window = robot->joint_limits()[0].upper - robot->joint_limits()[0].lower;
  const double yaw_step = 2 * kPi / (1.02 * kMaxSamplesPerAxis);
  ASSERT_LT(window / yaw_step + 1, kMaxSamplesPerAxis);
  Rng rng(10);
  const Target target = random_target(*robot, rng, true);
  expect_refused(*robot, target.X_WG, {.distance_step = 0.02, .yaw_step = yaw_step},
                 {"yaw_step", "azimuths of a vertical approach", "1.02e+07 samples"});
}

TEST(YouBotBasePlacement, DistanceStepTooFineIsRefusedAtTheReachScan) {
  const auto robot = make_youbot();
  Rng rng(5);
  const Target target = random_target(*robot, rng, false);
  expect_refused(*robot, target.X_WG, {.distance_step = 1e-300, .yaw_step = 0.2},
                 {"distance_step", "reach scan", "at a step of 5e-301"});
}

TEST(YouBotCollision, NamedPosesAreFreeAndFoldingIntoTheBaseCollides) {
  const auto robot = make_youbot();
  const PlanarPose base{0.3, -0.2, 0.7};
  const double open = robot->gripper().max_opening;
  EXPECT_FALSE(robot->self_collides({base, from_net(0, 0, 0, 0, 0), open}));
  EXPECT_FALSE(robot->self_collides({base, joints(0.0101, 0.0101, -0.0157, 0.0221, 0.1106), 0}));
  EXPECT_FALSE(robot->self_collides({base, joints(0, 0, 0, 0, 0), 0}));
  EXPECT_FALSE(robot->self_collides({base, from_net(0, kPi / 2, 0, 0, 0), open}));
  EXPECT_FALSE(robot->self_collides({base, from_net(kPi / 2, kPi / 2, 0, 0, kPi / 2), open}));
  // Upper arm forward, forearm bent down and back, gripper pointing into the chassis top.
  EXPECT_TRUE(robot->self_collides({base, from_net(0, kPi / 2, 135 * kDeg, -45 * kDeg, 0), 0}));
  // A wrist bent by 90 degrees high above the base is clear.
  EXPECT_FALSE(robot->self_collides({base, from_net(0, 0, 0, 90 * kDeg, 0), open}));
}

TEST(YouBotCollision, PaddingMakesAGrazingPoseCollide) {
  // Lower the gripper over the front of the base until the unpadded model just stays clear.
  const auto plain = make_youbot();
  const auto padded = make_youbot({.collision_padding = 0.02});
  const PlanarPose base{};
  int cleared_only_without_padding = 0;
  for (double t3 = 60 * kDeg; t3 <= 140 * kDeg; t3 += 2 * kDeg) {
    const RobotConfiguration q{base, from_net(0, 80 * kDeg, t3, 180 * kDeg - 80 * kDeg - t3, 0),
                               0.0};
    if (!plain->within_limits(q.arm)) continue;
    const bool plain_hit = plain->self_collides(q);
    const bool padded_hit = padded->self_collides(q);
    EXPECT_TRUE(!plain_hit || padded_hit) << "padding can only add contacts, t3 " << t3;
    if (!plain_hit && padded_hit) ++cleared_only_without_padding;
  }
  EXPECT_GT(cleared_only_without_padding, 0);
}

TEST(YouBotCollision, PairsSkipNeighboursAndFixedBodies) {
  const auto robot = make_youbot();
  const auto bodies = robot->bodies();
  const auto name = [&](int i) { return bodies[static_cast<std::size_t>(i)].name; };
  const auto is_fixed = [&](int i) {
    return bodies[static_cast<std::size_t>(i)].role == BodyRole::kBase;
  };
  const std::vector<std::pair<std::string, std::string>> neighbours{
      {"arm_link_0", "arm_link_1"}, {"arm_link_1", "arm_link_2"}, {"arm_link_2", "arm_link_3"},
      {"arm_link_3", "arm_link_4"}, {"arm_link_4", "arm_link_5"}, {"arm_link_5", "palm"},
      {"palm", "finger_left"},      {"palm", "finger_right"},     {"finger_left", "finger_right"}};
  ASSERT_FALSE(robot->self_collision_pairs().empty());
  for (const auto& [a, b] : robot->self_collision_pairs()) {
    ASSERT_NE(a, b);
    EXPECT_FALSE(is_fixed(a) && is_fixed(b)) << name(a) << " " << name(b);
    for (const auto& [x, y] : neighbours) {
      EXPECT_FALSE((name(a) == x && name(b) == y) || (name(a) == y && name(b) == x));
    }
  }
  // The checks the gripper depends on.
  bool palm_chassis = false, finger_link2 = false;
  for (const auto& [a, b] : robot->self_collision_pairs()) {
    palm_chassis |= name(a) == "chassis" && name(b) == "palm";
    finger_link2 |= name(a) == "arm_link_2" && name(b) == "finger_left";
  }
  EXPECT_TRUE(palm_chassis);
  EXPECT_TRUE(finger_link2);
}

TEST(YouBotGripper, GeometryInGraspFrameMatchesTheBodies) {
  const auto robot = make_youbot({.max_gripper_opening = 0.02});
  const GripperGeometry& gripper = robot->gripper();
  EXPECT_DOUBLE_EQ(gripper.max_opening, 0.02);
  Rng rng(3);
  for (int i = 0; i < 20; ++i) {
    const double opening = rng.uniform(0, 0.02);
    const RobotConfiguration q{random_base(rng), random_joints(*robot, rng), opening};
    std::vector<Pose> X_WB;
    robot->body_poses(q, X_WB);
    const Pose X_WG = robot->gripper_pose(q);
    const auto fingers = gripper.fingers(opening);
    ASSERT_EQ(fingers.size(), 2u);
    const char* names[] = {"finger_left", "finger_right"};
    for (int f = 0; f < 2; ++f) {
      const int b = body_index(*robot, names[f]);
      const RobotBody& body = robot->bodies()[static_cast<std::size_t>(b)];
      ASSERT_EQ(body.role, BodyRole::kFinger);
      const auto& primitive = body.geometry.primitives().at(0);
      expect_pose_near(X_WB[static_cast<std::size_t>(b)] * primitive.X_FS,
                       X_WG * fingers[static_cast<std::size_t>(f)].X_FS, 1e-12, names[f]);
      // The inner face is at +-opening/2 along the closing axis of G.
      const Vec3 center_in_G = fingers[static_cast<std::size_t>(f)].X_FS.translation();
      const Vec3 size = std::get<geometry::Box>(fingers[static_cast<std::size_t>(f)].shape).size;
      EXPECT_NEAR(std::abs(center_in_G.y()) - size.y() / 2, opening / 2, 1e-12);
    }
    const int palm = body_index(*robot, "palm");
    expect_pose_near(
        X_WB[static_cast<std::size_t>(palm)] *
            robot->bodies()[static_cast<std::size_t>(palm)].geometry.primitives().at(0).X_FS,
        X_WG * gripper.palm.at(0).X_FS, 1e-12, "palm");
  }
  // Finger pads span the approach around G's origin.
  EXPECT_NEAR(gripper.finger_size.z(), 0.045, 1e-12);
  EXPECT_NEAR(gripper.finger_center_z, 0.0, 1e-12);
}

}  // namespace
}  // namespace tenon::robot
