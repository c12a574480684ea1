#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "tenon/robot/kinematic_chain.h"
#include "tenon/robot/reachability_map.h"
#include "tenon/robot/robot_model.h"

namespace tenon::robot {

// How the robot's root frame R stands in the world.
//   kFixed: arms on mounts; the base pose of a configuration is one of `mounts` (x, y, yaw of the
//   URDF root on the floor, lifted by mount_height) and base_placements() offers every mount from
//   which the gripper pose is reachable. With no mounts given, the one mount is (0, 0, 0).
//   kMobile: R is the floor under a planar base (like the youBot); the base pose (x, y, yaw) moves
//   the URDF root on the floor. Base placements come from an analytic model (analytic_ik) when
//   given, else from the arm's inverse-reachability map (reachability_map.h).
enum class BaseMode { kFixed, kMobile };

// A parallel gripper given by numbers: the fingers are boxes of finger_size whose inner faces
// sit at +-opening/2 along G's y axis, centred at (finger_center_x, finger_center_z) in G's x-z.
struct ParametricGripper {
  double max_opening = 0.085;
  Vec3 finger_size = Vec3(0.02, 0.01, 0.04);
  double finger_center_x = 0.0;
  double finger_center_z = 0.0;
};

struct ChainRobotOptions {
  std::string name = "urdf";
  BaseMode base = BaseMode::kFixed;
  std::vector<PlanarPose> mounts;  // kFixed: one per arm
  double mount_height = 0.0;       // kFixed: the mounting surface above the floor (m)
  Pose X_TG = Pose::Identity();    // the grasp frame G in the tool link
  ParametricGripper gripper;
  // Self-collision pairs by body name; when given, they replace the computed ones.
  std::vector<std::pair<std::string, std::string>> self_collision_pairs;
  // Configurations sampled to find the body pairs that always collide (and so are skipped).
  int self_collision_samples = 100;
  std::uint64_t seed = 1;  // of the self-collision samples and the IK restarts
  int ik_restarts = 24;
  // base: mobile: the base's top speed (m/s) and turning rate (rad/s), for timing motions; 0 when
  // not given (tenon execute then refuses the robot).
  double base_speed = 0.0;
  double base_yaw_rate = 0.0;
  // When set, inverse_kinematics() and base_placements() are this model's (the youBot's closed
  // form); its forward kinematics must agree with the chain's (checked, else InputError).
  std::shared_ptr<const RobotModel> analytic;
  // base: mobile without an analytic model: the inverse-reachability map's sampling (its seed is
  // `seed`), and the folder its cache file is kept in (empty: not cached).
  ReachabilityMapOptions reach_map;
  std::string cache_dir;
};

// The generic robot model over a kinematic chain (for instance one read by read_urdf).
//
// Bodies: one per link with collision geometry, in link order, then finger_left and finger_right
// (as the youBot's: a finger body's frame is G moved by +-opening/2 along G's y axis). Roles: links
// fixed to the base link are kBase; links fixed below the tool link are kPalm; the others, the tool
// link included, kArm. The gripper's palm for grasp generation is the collision geometry of the
// tool link and the links fixed below it, in G.
//
// Self-collision pairs: every pair of bodies except those that never move relative to each other
// or are joined by one moving joint, and except those colliding at every one of
// self_collision_samples configurations drawn inside the limits (an SRDF's "adjacent" and
// "always" disabled pairs). An explicit list replaces them.
//
// Inverse kinematics: Levenberg-Marquardt on the 6-D pose error of G from ik_restarts starts
// (the middle of the limits, then uniform draws from Rng(seed), the same for every call), each
// solution kept when its position error is within 1e-6 m and its rotation error within 1e-6 rad,
// inside the limits, and unlike the ones already found (by more than 1e-5 in some joint). A
// chain of fewer than 6 joints reaches only the poses its kinematics allows; others yield no
// solution. The solutions are sorted by joint values; branch is the restart that found them.
//
// A mobile base without an analytic model: base_placements(X_WG, resolution) walks the base poses
// around G on a grid of the map's own coordinates (the pivot's distance from G at distance_step,
// the heading relative to the line and the base's bearing at yaw_step or the next smaller step
// that divides the turn), keeps those whose map cell is occupied, and verifies each by one
// Levenberg-Marquardt descent from the cell's configuration. inverse_kinematics() starts from that
// configuration too, before its restarts, so every returned base pose has an IK solution.
std::shared_ptr<const RobotModel> make_chain_robot(KinematicChain chain,
                                                   const ChainRobotOptions& options);

// The numerical IK alone, for tests and benchmarks: every distinct solution for the pose X_BG of
// G in the base link.
// extra_starts are descended from first (branch restarts + their index).
std::vector<IkSolution> chain_inverse_kinematics(const KinematicChain& chain, const Pose& X_TG,
                                                 const Pose& X_BG, std::uint64_t seed, int restarts,
                                                 std::span<const JointVector> extra_starts = {});

// One descent of the numerical IK from `initial` (clamped to the limits): true, with the joint
// values in `solution`, when it reaches X_BG within the IK's tolerances.
bool chain_ik_descent(const KinematicChain& chain, const Pose& X_TG, const Pose& X_BG,
                      const JointVector& initial, JointVector& solution);

// The map a mobile chain robot uses (nullptr for the others), and whether it was read from its
// cache file, for tests and benchmarks.
struct ChainRobotMapInfo {
  std::shared_ptr<const ReachabilityMap> map;
  MapOrigin origin = MapOrigin::kComputed;
  std::string file;
};
ChainRobotMapInfo chain_robot_map(const RobotModel& model);

}  // namespace tenon::robot
