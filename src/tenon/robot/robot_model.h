#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tenon/core/math.h"
#include "tenon/geometry/collision.h"

namespace tenon::robot {

inline constexpr int kMaxArmJoints = 8;

// Arm joint values (rad, or m for prismatic joints) in the robot description's own convention.
struct JointVector {
  std::array<double, kMaxArmJoints> values{};
  int size = 0;

  double& operator[](int i) { return values[static_cast<std::size_t>(i)]; }
  double operator[](int i) const { return values[static_cast<std::size_t>(i)]; }
};

// Everything that places a mobile manipulator in the world.
struct RobotConfiguration {
  PlanarPose base;               // base_link on the floor (x, y in m; yaw in rad)
  JointVector arm;               // arm joint values
  double gripper_opening = 0.0;  // distance between the finger inner faces (m)
};

struct JointLimit {
  std::string name;
  double lower = 0.0;
  double upper = 0.0;
};

// What a body is, so that checks can treat the gripper specially: the held part may touch only
// the fingers' inner faces.
enum class BodyRole { kBase, kArm, kPalm, kFinger };

// One rigid collision body of the robot, its geometry in its own link frame.
struct RobotBody {
  std::string name;
  BodyRole role = BodyRole::kArm;
  geometry::CollisionBody geometry;
};

// The gripper in its grasp frame G, for grasp generation. G is the tool frame: origin at the centre
// between the finger pads, z the approach direction (from the palm toward the fingertips), y the
// closing axis (the fingers move along +-y), x = y cross z.
struct GripperGeometry {
  double max_opening = 0.0;  // widest distance between the finger inner faces (m)
  // Palm body (everything rigidly behind the fingers) in G.
  std::vector<geometry::Primitive> palm;
  // One finger in G for a given opening: the +y finger; the -y finger is its mirror image.
  // finger_size: box size; finger centre at (finger_center_x, +-(opening/2 + size.y/2),
  // finger_center_z).
  Vec3 finger_size = Vec3::Zero();
  double finger_center_x = 0.0;
  double finger_center_z = 0.0;

  // Both fingers as boxes in G for the given opening.
  [[nodiscard]] std::vector<geometry::Primitive> fingers(double opening) const;
};

// Resolution of the base-placement family sampled for a gripper pose.
struct BasePlacementResolution {
  double distance_step = 0.02;         // along the reach line (m)
  double yaw_step = 10.0 * kPi / 180;  // base heading (rad)
};

// Refuses (InputError) a resolution whose steps are not positive: base_placements() of every
// model calls it first.
void check_base_placement_resolution(const BasePlacementResolution& resolution);

// How fast the robot may move, for timing its motions: the base's speed along the floor (m/s) and
// turning rate (rad/s), and each arm joint's speed (rad/s, in joint_limits() order).
struct VelocityLimits {
  double base_speed = 0.0;
  double base_yaw_rate = 0.0;
  JointVector joint_speed;
};

struct IkSolution {
  JointVector arm;
  int branch = 0;  // robot-specific branch code, for messages and tests
};

// A robot model is immutable after construction and safe to share between threads. Per-query
// scratch lives in the caller.
class RobotModel {
 public:
  virtual ~RobotModel() = default;

  [[nodiscard]] virtual std::string_view name() const = 0;
  [[nodiscard]] virtual std::span<const JointLimit> joint_limits() const = 0;
  [[nodiscard]] int num_arm_joints() const { return static_cast<int>(joint_limits().size()); }
  [[nodiscard]] bool within_limits(const JointVector& arm, double tolerance = 1e-9) const;

  // Height of base_link above the floor (m).
  [[nodiscard]] virtual double base_height() const = 0;
  [[nodiscard]] virtual const GripperGeometry& gripper() const = 0;
  [[nodiscard]] virtual VelocityLimits velocity_limits() const = 0;

  // Collision bodies, in a fixed order; body_poses() fills X_WB in the same order.
  [[nodiscard]] virtual std::span<const RobotBody> bodies() const = 0;
  virtual void body_poses(const RobotConfiguration& q, std::vector<Pose>& X_WB) const = 0;
  // Pairs of body indices to test for self-collision (adjacent links are excluded).
  [[nodiscard]] virtual std::span<const std::pair<int, int>> self_collision_pairs() const = 0;

  // Forward kinematics of the grasp frame G (see GripperGeometry) in the world.
  [[nodiscard]] virtual Pose gripper_pose(const RobotConfiguration& q) const = 0;

  // Every arm solution inside the joint limits that puts G exactly at X_WG from the given base.
  [[nodiscard]] virtual std::vector<IkSolution> inverse_kinematics(
      const Pose& X_WG, const PlanarPose& base) const = 0;

  // Base poses sampled from the family of base poses from which X_WG is kinematically reachable
  // (every returned pose has at least one IK solution, up to numerical tolerance).
  [[nodiscard]] virtual std::vector<PlanarPose> base_placements(
      const Pose& X_WG, const BasePlacementResolution& resolution) const = 0;
  // At most how many base poses base_placements() examines for any one gripper pose at this
  // resolution (an upper estimate, as a double so that it cannot overflow): what a work cap
  // multiplies by the grasps.
  [[nodiscard]] virtual double base_placement_work_bound(
      const BasePlacementResolution& resolution) const = 0;

  // True if the configuration collides with itself.
  [[nodiscard]] bool self_collides(const RobotConfiguration& q) const;

  // The mounting poses of a team of fixed-base arms, one per arm, in the order of the problem
  // file; empty for a mobile robot. A fixed arm's base pose is always one of them, so the base pose
  // says which arm a configuration belongs to; mobile robots are interchangeable.
  [[nodiscard]] virtual std::span<const PlanarPose> fixed_mounts() const { return {}; }
  // The arm whose mount is `base` (within 1e-9), or -1 for a mobile robot or another pose.
  [[nodiscard]] int arm_of(const PlanarPose& base) const;
};

using RobotModelPtr = std::shared_ptr<const RobotModel>;

}  // namespace tenon::robot
