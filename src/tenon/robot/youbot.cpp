#include "tenon/robot/youbot.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "tenon/core/error.h"
#include "tenon/robot/reachability_map.h"

namespace tenon::robot {
namespace {

constexpr int kNumJoints = 5;
constexpr double kTwoPi = 2.0 * kPi;

// Height of base_link above the floor: caster joints 0.034 below base_link, wheel radius 0.05.
constexpr double kBaseHeight = 0.084;

// URDF joint origins (youbot_description). The rpy offsets are the angles at which the net
// ("candle-zero") angles vanish: theta1 = kJ1 - q1, theta2 = q2 - kJ2, theta3 = q3 + kJ3,
// theta4 = q4 - kJ4, theta5 = kJ5 - q5 (joints 1 and 5 turn about -z).
constexpr double kJ1 = 2.967060;
constexpr double kJ2 = 1.134464;
constexpr double kJ3 = 2.548181;
constexpr double kJ4 = 1.788962;
constexpr double kJ5 = 2.923426;

// The planar arm, all in base_link. kJ1Axis is the point of the joint-1 axis at the height of
// arm_link_1: arm mount (0.143, 0, 0.046) plus joint-1 origin (0.024, 0, 0.096).
const Vec3 kJ1Axis(0.167, 0.0, 0.142);
constexpr double kShoulderRadial = 0.033;  // joint-1 axis to joint-2 axis, along the arm plane
constexpr double kShoulderUp = 0.019;      // arm_link_1 to joint-2 axis, up
constexpr double kUpperArm = 0.155;        // joint 2 to joint 3
constexpr double kForearm = 0.135;         // joint 3 to joint 4
constexpr double kWrist = 0.130;           // joint 4 to arm_link_5 along the approach
constexpr double kWristOffset = -0.002;    // joint 4 to arm_link_5 across the approach (in plane)

// The grasp frame G in arm_link_5: the centre between the finger pads.
const Vec3 kTcp(0.004, 0.0, 0.0564);

// Tolerances of the closed-form IK.
constexpr double kPlaneTolerance = 1e-6;     // m: wrist point off the arm plane
constexpr double kApproachTolerance = 1e-9;  // approach component along the plane normal
constexpr double kLimitTolerance = 1e-9;     // rad: joint values this far outside are clamped
constexpr double kDirectionEpsilon = 1e-12;  // below this a horizontal direction is undefined
constexpr double kDuplicateTolerance = 1e-9;

// A box whose frame is the link frame, displaced to its centre.
geometry::Primitive box(const Vec3& center, const Vec3& size, double padding, std::string name) {
  return {geometry::Box{size + Vec3::Constant(padding)}, make_pose(center), std::move(name)};
}

// Every value q + 2 pi k inside [lower, upper] (within kLimitTolerance, then clamped).
int shifts_into(double q, const JointLimit& limit, std::array<double, 3>& out) {
  const double k_min = std::ceil((limit.lower - kLimitTolerance - q) / kTwoPi);
  const double k_max = std::floor((limit.upper + kLimitTolerance - q) / kTwoPi);
  int count = 0;
  for (double k = k_min; k <= k_max && count < 3; k += 1.0) {
    out[static_cast<std::size_t>(count++)] = std::clamp(q + kTwoPi * k, limit.lower, limit.upper);
  }
  return count;
}

bool fits(double q, const JointLimit& limit) {
  std::array<double, 3> unused{};
  return shifts_into(q, limit, unused) > 0;
}

// Net angles of joints 2..4 for one elbow choice of the planar 2R problem.
struct PlanarSolution {
  double theta2 = 0, theta3 = 0, theta4 = 0;
  bool elbow_down = false;
};

// An approach pitch phi (0 up, pi/2 horizontal outward, pi down; negative leans back over the
// joint-1 axis) with its sine and cosine, worked out once: the placement sampler asks about one
// pitch at hundreds of reaches.
struct Pitch {
  explicit Pitch(double angle) : phi(angle), s(std::sin(angle)), c(std::cos(angle)) {}
  double phi, s, c;
};

// Wrist-point coordinates in the arm plane relative to the joint-2 axis, for the arm_link_5 origin
// at horizontal distance `reach` from the joint-1 axis and `height` above kJ1Axis.
void wrist_in_plane(double reach, double height, const Pitch& pitch, double& rho, double& zeta) {
  const double s = pitch.s, c = pitch.c;
  // p5 = W + kWrist a + kWristOffset x4, a = (s, c), x4 = (c, -s) in (radial, up).
  rho = reach - kWrist * s - kWristOffset * c - kShoulderRadial;
  zeta = height - kWrist * c + kWristOffset * s - kShoulderUp;
}

// Up to two solutions (elbow up: theta3 >= 0, then elbow down). Returns the count.
int solve_planar(double rho, double zeta, const Pitch& pitch, std::array<PlanarSolution, 2>& out) {
  const double d2 = rho * rho + zeta * zeta;
  double cos3 = (d2 - kUpperArm * kUpperArm - kForearm * kForearm) / (2 * kUpperArm * kForearm);
  if (cos3 > 1.0 + 1e-12 || cos3 < -1.0 - 1e-12) return 0;
  cos3 = std::clamp(cos3, -1.0, 1.0);
  const double bend = std::acos(cos3);
  const double to_wrist = std::atan2(rho, zeta);  // from vertical, positive outward
  // The elbow-down solution mirrors the elbow-up one: sine and arctangent are odd, cosine even, so
  // its shoulder offset is exactly the negated one and needs no second evaluation.
  const double shoulder_offset =
      std::atan2(kForearm * std::sin(bend), kUpperArm + kForearm * std::cos(bend));
  for (int i = 0; i < 2; ++i) {
    const double theta3 = i == 0 ? bend : -bend;
    const double theta2 = to_wrist - (i == 0 ? shoulder_offset : -shoulder_offset);
    out[static_cast<std::size_t>(i)] = {theta2, theta3, pitch.phi - theta2 - theta3, i == 1};
  }
  return 2;
}

// What a line's reach scan (PlacementSampler::feasible_intervals) depends on, to the bit: the
// wrist point's height, each family's pitch, sign and roll fit, the scanned span and the distance
// step. Not the line's azimuth nor the grasp's position: grasps along a bar at one height, and
// every azimuth of a vertical approach, share one scan (the coarse chair's domains scan 2232 lines
// with 103 different keys).
struct ReachScanKey {
  std::array<std::uint64_t, 9> bits{};
  bool operator==(const ReachScanKey&) const = default;
};

struct ReachScanKeyHash {
  std::size_t operator()(const ReachScanKey& key) const {
    return static_cast<std::size_t>(
        fnv1a({reinterpret_cast<const char*>(key.bits.data()), sizeof key.bits}));
  }
};

using ReachIntervals = std::vector<std::pair<double, double>>;

class YouBot final : public RobotModel {
 public:
  explicit YouBot(const YouBotOptions& options);

  std::string_view name() const override { return "youbot"; }
  std::span<const JointLimit> joint_limits() const override { return limits_; }
  double base_height() const override { return kBaseHeight; }
  const GripperGeometry& gripper() const override { return gripper_; }
  VelocityLimits velocity_limits() const override;
  std::span<const RobotBody> bodies() const override { return bodies_; }
  void body_poses(const RobotConfiguration& q, std::vector<Pose>& X_WB) const override;
  std::span<const std::pair<int, int>> self_collision_pairs() const override { return pairs_; }
  Pose gripper_pose(const RobotConfiguration& q) const override;
  std::vector<IkSolution> inverse_kinematics(const Pose& X_WG,
                                             const PlanarPose& base) const override;
  std::vector<PlanarPose> base_placements(const Pose& X_WG,
                                          const BasePlacementResolution& resolution) const override;
  double base_placement_work_bound(const BasePlacementResolution& resolution) const override;

 private:
  enum Body : int {
    kChassis,
    kTopCover,
    kRearPlate,
    kFrontLaser,
    kArmLink0,
    kArmLink1,
    kArmLink2,
    kArmLink3,
    kArmLink4,
    kArmLink5,
    kPalm,
    kFingerLeft,
    kFingerRight,
    kNumBodies
  };

  struct Joint {
    Pose origin;  // in the parent link
    Vec3 axis;
  };

  static Pose base_link_pose(const PlanarPose& base) {
    return make_pose(Vec3(base.x, base.y, kBaseHeight), rot_z(base.yaw));
  }

  // arm_link_1..5 in base_link, by the URDF chain.
  void arm_link_poses(const JointVector& arm, std::array<Pose, kNumJoints>& X_LA) const;

  // Closed-form IK in base_link for the arm_link_5 origin p5 and palm rotation R. Calls
  // emit(JointVector, branch) for each solution inside the limits until emit returns true.
  template <typename Emit>
  void solve(const Vec3& p5, const Mat3& R, Emit&& emit) const;

  bool reachable(const Pose& X_WG, const PlanarPose& base) const;

  // base_placements() for one gripper pose.
  class PlacementSampler;

  std::vector<JointLimit> limits_;
  GripperGeometry gripper_;
  std::vector<RobotBody> bodies_;
  std::vector<std::pair<int, int>> pairs_;
  Pose X_LA0_;                            // arm_link_0 in base_link
  std::array<Joint, kNumJoints> joints_;  // arm_joint_1..5
  Pose X_A5G_;                            // G in arm_link_5

  // Reach scans already made, for any thread: a scan is a pure function of its key, so what is
  // found here is what the scan would compute. Emptied when it holds kMaxReachScans.
  std::optional<ReachIntervals> remembered_reach_scan(const ReachScanKey& key) const {
    const std::lock_guard lock(reach_scans_mutex_);
    const auto found = reach_scans_.find(key);
    if (found == reach_scans_.end()) return std::nullopt;
    return found->second;
  }
  void remember_reach_scan(const ReachScanKey& key, const ReachIntervals& intervals) const {
    const std::lock_guard lock(reach_scans_mutex_);
    if (reach_scans_.size() >= kMaxReachScans) reach_scans_.clear();
    reach_scans_.emplace(key, intervals);
  }
  static constexpr std::size_t kMaxReachScans = 65536;
  mutable std::mutex reach_scans_mutex_;
  mutable std::unordered_map<ReachScanKey, ReachIntervals, ReachScanKeyHash> reach_scans_;
};

YouBot::YouBot(const YouBotOptions& options) {
  if (!(options.max_gripper_opening > 0) || !(options.collision_padding >= 0)) {
    std::ostringstream message;
    message << "youBot options: expected max_gripper_opening > 0 and collision_padding >= 0, got "
            << options.max_gripper_opening << " and " << options.collision_padding;
    throw InputError({}, message.str());
  }
  if (options.hardware_joint_limits) {
    // youbot_driver encoder ranges (ticks / 4000 per motor turn / gear ratio), measured from the
    // same mechanical stops as the URDF zero.
    const auto angle = [](double ticks, double gear) { return ticks / 4000.0 / gear * kTwoPi; };
    limits_ = {{"arm_joint_1", angle(1000, 156), angle(580000, 156)},
               {"arm_joint_2", angle(1000, 156), angle(260000, 156)},
               {"arm_joint_3", -angle(320000, 100), -angle(1000, 100)},
               {"arm_joint_4", angle(1000, 71), angle(155000, 71)},
               {"arm_joint_5", angle(5000, 71), angle(255000, 71)}};
  } else {
    limits_ = {{"arm_joint_1", 0.0, 5.899213},
               {"arm_joint_2", 0.0, 2.705260},
               {"arm_joint_3", -5.183628, 0.0},
               {"arm_joint_4", 0.0, 3.577925},
               {"arm_joint_5", 0.0, 5.846853}};
  }

  X_LA0_ = make_pose(Vec3(0.143, 0.0, 0.046));
  joints_ = {Joint{make_pose_xyz_rpy(0.024, 0, 0.096, 0, 0, kJ1), -Vec3::UnitZ()},
             Joint{make_pose_xyz_rpy(0.033, 0, 0.019, 0, -kJ2, 0), Vec3::UnitY()},
             Joint{make_pose_xyz_rpy(0, 0, 0.155, 0, kJ3, 0), Vec3::UnitY()},
             Joint{make_pose_xyz_rpy(0, 0, 0.135, 0, -kJ4, 0), Vec3::UnitY()},
             Joint{make_pose_xyz_rpy(-0.002, 0, 0.130, 0, 0, kJ5), -Vec3::UnitZ()}};
  X_A5G_ = make_pose(kTcp);

  const double pad = options.collision_padding;
  const Vec3 palm_center(0.0027, 0.0, 0.0050), palm_size(0.0507, 0.0932, 0.0549);
  const Vec3 link5_center(0.003, 0.0, -0.0427), link5_size(0.053, 0.096, 0.041);
  // Fingers grow only outward with the padding, so the inner faces stay where the opening says.
  const Vec3 finger_size = Vec3(0.014, 0.019, 0.045) + Vec3::Constant(pad);

  gripper_.max_opening = options.max_gripper_opening;
  gripper_.palm = {box(palm_center - kTcp, palm_size, pad, "palm"),
                   box(link5_center - kTcp, link5_size, pad, "arm_link_5")};
  gripper_.finger_size = finger_size;
  gripper_.finger_center_x = 0.0;
  gripper_.finger_center_z = 0.0;

  const auto add = [this](std::string body_name, BodyRole role,
                          std::vector<geometry::Primitive> primitives) {
    geometry::CollisionBody geometry(body_name, std::move(primitives));
    bodies_.push_back({std::move(body_name), role, std::move(geometry)});
  };
  // Fixed bodies, in base_link. The chassis box reaches down to the floor so it also covers the
  // wheels.
  add("chassis", BodyRole::kBase,
      {box(Vec3(0.0, 0.0, -0.0315), Vec3(0.572, 0.360, 0.105), pad, "chassis")});
  add("top_cover", BodyRole::kBase,
      {box(Vec3(0.0075, 0.0, 0.039), Vec3(0.289, 0.242, 0.028), pad, "top_cover")});
  add("rear_plate", BodyRole::kBase,
      {box(Vec3(-0.159, 0.0, 0.046), Vec3(0.2485, 0.3224, 0.0483), pad, "rear_plate")});
  add("front_laser", BodyRole::kBase,
      {box(Vec3(0.300, 0.0, -0.030), Vec3(0.050, 0.050, 0.070), pad, "front_laser")});
  // arm_link_0 is bolted to the base; its geometry is in its own frame.
  add("arm_link_0", BodyRole::kBase,
      {box(Vec3(0.0137, 0.0, 0.0065), Vec3(0.206, 0.187, 0.078), pad, "arm_link_0")});
  add("arm_link_1", BodyRole::kArm,
      {{geometry::Cylinder{0.085 + pad / 2, 0.106 + pad}, make_pose(Vec3(0, 0, 0.003)),
        "arm_link_1"}});
  add("arm_link_2", BodyRole::kArm,
      {box(Vec3(0.0008, -0.0409, 0.0740), Vec3(0.0745, 0.0823, 0.2200), pad, "arm_link_2")});
  add("arm_link_3", BodyRole::kArm,
      {box(Vec3(0.0, 0.0370, 0.0678), Vec3(0.0591, 0.0750, 0.1920), pad, "arm_link_3")});
  add("arm_link_4", BodyRole::kArm,
      {box(Vec3(0.0, 0.0, 0.0254), Vec3(0.0581, 0.0987, 0.1168), pad, "arm_link_4")});
  add("arm_link_5", BodyRole::kArm, {box(link5_center, link5_size, pad, "arm_link_5")});
  add("palm", BodyRole::kPalm, {box(palm_center, palm_size, pad, "palm")});
  // A finger body's frame is G shifted along the closing axis to the centre of its inner face.
  add("finger_left", BodyRole::kFinger,
      {{geometry::Box{finger_size}, make_pose(Vec3(0, finger_size.y() / 2, 0)), "finger_left"}});
  add("finger_right", BodyRole::kFinger,
      {{geometry::Box{finger_size}, make_pose(Vec3(0, -finger_size.y() / 2, 0)), "finger_right"}});

  // Self-collision pairs. Chain neighbours touch by construction and the fixed bodies never move
  // relative to each other, so those are skipped; the rest follows what can physically meet.
  const std::array<int, 4> base_bodies{kChassis, kTopCover, kRearPlate, kFrontLaser};
  const std::array<int, 4> gripper_side{kArmLink5, kPalm, kFingerLeft, kFingerRight};
  for (int b : base_bodies) pairs_.emplace_back(b, kArmLink2);
  for (int link : {kArmLink3, kArmLink4}) {
    for (int b : base_bodies) pairs_.emplace_back(b, link);
    pairs_.emplace_back(kArmLink0, link);
    pairs_.emplace_back(kArmLink1, link);
  }
  for (int link : gripper_side) {
    for (int b : base_bodies) pairs_.emplace_back(b, link);
    pairs_.emplace_back(kArmLink0, link);
    pairs_.emplace_back(kArmLink1, link);
    pairs_.emplace_back(kArmLink2, link);
  }
}

void YouBot::arm_link_poses(const JointVector& arm, std::array<Pose, kNumJoints>& X_LA) const {
  Pose X_parent = X_LA0_;
  for (int i = 0; i < kNumJoints; ++i) {
    const Joint& joint = joints_[static_cast<std::size_t>(i)];
    Pose motion = Pose::Identity();
    motion.linear() = Eigen::AngleAxisd(arm[i], joint.axis).toRotationMatrix();
    X_parent = X_parent * joint.origin * motion;
    X_LA[static_cast<std::size_t>(i)] = X_parent;
  }
}

void YouBot::body_poses(const RobotConfiguration& q, std::vector<Pose>& X_WB) const {
  X_WB.resize(kNumBodies);
  const Pose X_WL = base_link_pose(q.base);
  std::array<Pose, kNumJoints> X_LA;
  arm_link_poses(q.arm, X_LA);
  for (int b : {kChassis, kTopCover, kRearPlate, kFrontLaser}) X_WB[b] = X_WL;
  X_WB[kArmLink0] = X_WL * X_LA0_;
  for (int i = 0; i < kNumJoints; ++i) {
    X_WB[static_cast<std::size_t>(kArmLink1 + i)] = X_WL * X_LA[static_cast<std::size_t>(i)];
  }
  X_WB[kPalm] = X_WB[kArmLink5];
  const Pose X_WG = X_WB[kArmLink5] * X_A5G_;
  const Vec3 half_opening = X_WG.linear().col(1) * (q.gripper_opening / 2);
  X_WB[kFingerLeft] = X_WG;
  X_WB[kFingerLeft].translation() += half_opening;
  X_WB[kFingerRight] = X_WG;
  X_WB[kFingerRight].translation() -= half_opening;
}

// KUKA youBot datasheet: the omnidirectional base drives at up to 0.8 m/s and the arm joints turn
// at up to 90 deg/s. The datasheet gives no turning rate; 1 rad/s is our conservative choice, below
// what 0.8 m/s at the wheels allows about the base centre (about 2 rad/s).
VelocityLimits YouBot::velocity_limits() const {
  VelocityLimits limits;
  limits.base_speed = 0.8;
  limits.base_yaw_rate = 1.0;
  limits.joint_speed.size = static_cast<int>(limits_.size());
  for (int j = 0; j < limits.joint_speed.size; ++j) limits.joint_speed[j] = kPi / 2;
  return limits;
}

Pose YouBot::gripper_pose(const RobotConfiguration& q) const {
  std::array<Pose, kNumJoints> X_LA;
  arm_link_poses(q.arm, X_LA);
  return base_link_pose(q.base) * X_LA[kNumJoints - 1] * X_A5G_;
}

template <typename Emit>
void YouBot::solve(const Vec3& p5, const Mat3& R, Emit&& emit) const {
  const Vec3 approach = R.col(2);
  const Vec3 gripper_x = R.col(0);
  const Vec3 offset = p5 - kJ1Axis;  // from the joint-1 axis to the wrist point

  // Candidate arm-plane azimuths: along the horizontal approach, or toward the wrist point (a
  // vertical approach leaves the plane to the position), each also turned by pi.
  std::array<double, 6> candidates{};
  int num_candidates = 0;
  const auto add_candidate = [&](double theta1) {
    for (int i = 0; i < num_candidates; ++i) {
      if (std::abs(wrap_angle(candidates[static_cast<std::size_t>(i)] - theta1)) <
          kDuplicateTolerance) {
        return;
      }
    }
    candidates[static_cast<std::size_t>(num_candidates++)] = theta1;
  };
  const bool approach_horizontal = std::hypot(approach.x(), approach.y()) > kDirectionEpsilon;
  const bool offset_horizontal = std::hypot(offset.x(), offset.y()) > kDirectionEpsilon;
  if (approach_horizontal) {
    const double azimuth = std::atan2(approach.y(), approach.x());
    add_candidate(azimuth);
    add_candidate(wrap_angle(azimuth + kPi));
  }
  if (offset_horizontal) {
    const double azimuth = std::atan2(offset.y(), offset.x());
    add_candidate(azimuth);
    add_candidate(wrap_angle(azimuth + kPi));
  }
  if (!approach_horizontal && !offset_horizontal) {
    // Vertical approach with the wrist point on the joint-1 axis: any azimuth works; take two.
    add_candidate(0.0);
    add_candidate(kPi);
  }

  std::array<double, 3> q1s{}, q2s{}, q3s{}, q4s{}, q5s{};
  std::array<PlanarSolution, 2> planar{};
  for (int c = 0; c < num_candidates; ++c) {
    const double theta1 = candidates[static_cast<std::size_t>(c)];
    const Vec3 u(std::cos(theta1), std::sin(theta1), 0.0);
    const Vec3 n(-u.y(), u.x(), 0.0);
    if (std::abs(n.dot(approach)) > kApproachTolerance) continue;
    if (std::abs(n.dot(offset)) > kPlaneTolerance) continue;
    const int n1 = shifts_into(kJ1 - theta1, limits_[0], q1s);
    if (n1 == 0) continue;

    const double along = approach.dot(u);
    const Pitch pitch(std::atan2(along, approach.z()));
    const Vec3 x4 = pitch.c * u - pitch.s * Vec3::UnitZ();
    const double theta5 = std::atan2(n.dot(gripper_x), x4.dot(gripper_x));
    const int n5 = shifts_into(kJ5 - theta5, limits_[4], q5s);
    if (n5 == 0) continue;

    const bool flipped =
        along < -kDirectionEpsilon || (std::abs(along) <= kDirectionEpsilon && offset.dot(u) < 0);
    double rho = 0, zeta = 0;
    wrist_in_plane(offset.dot(u), offset.z(), pitch, rho, zeta);
    const int num_planar = solve_planar(rho, zeta, pitch, planar);
    for (int e = 0; e < num_planar; ++e) {
      const PlanarSolution& s = planar[static_cast<std::size_t>(e)];
      const int n2 = shifts_into(s.theta2 + kJ2, limits_[1], q2s);
      const int n3 = shifts_into(s.theta3 - kJ3, limits_[2], q3s);
      const int n4 = shifts_into(s.theta4 + kJ4, limits_[3], q4s);
      if (n2 == 0 || n3 == 0 || n4 == 0) continue;
      const int branch = (flipped ? 1 : 0) | (s.elbow_down ? 2 : 0);
      JointVector q;
      q.size = kNumJoints;
      for (int i1 = 0; i1 < n1; ++i1) {
        for (int i2 = 0; i2 < n2; ++i2) {
          for (int i3 = 0; i3 < n3; ++i3) {
            for (int i4 = 0; i4 < n4; ++i4) {
              for (int i5 = 0; i5 < n5; ++i5) {
                q[0] = q1s[static_cast<std::size_t>(i1)];
                q[1] = q2s[static_cast<std::size_t>(i2)];
                q[2] = q3s[static_cast<std::size_t>(i3)];
                q[3] = q4s[static_cast<std::size_t>(i4)];
                q[4] = q5s[static_cast<std::size_t>(i5)];
                if (emit(q, branch)) return;
              }
            }
          }
        }
      }
    }
  }
}

std::vector<IkSolution> YouBot::inverse_kinematics(const Pose& X_WG, const PlanarPose& base) const {
  const Pose X_LG = base_link_pose(base).inverse(Eigen::Isometry) * X_WG;
  const Mat3 R = X_LG.linear();
  const Vec3 p5 = X_LG.translation() - R * kTcp;
  std::vector<IkSolution> solutions;
  solve(p5, R, [&](const JointVector& q, int branch) {
    for (const IkSolution& known : solutions) {
      double difference = 0;
      for (int i = 0; i < kNumJoints; ++i) {
        difference = std::max(difference, std::abs(known.arm[i] - q[i]));
      }
      if (difference < kDuplicateTolerance) return false;
    }
    solutions.push_back({q, branch});
    return false;
  });
  return solutions;
}

bool YouBot::reachable(const Pose& X_WG, const PlanarPose& base) const {
  const Pose X_LG = base_link_pose(base).inverse(Eigen::Isometry) * X_WG;
  const Mat3 R = X_LG.linear();
  const Vec3 p5 = X_LG.translation() - R * kTcp;
  bool found = false;
  solve(p5, R, [&](const JointVector&, int) { return found = true; });
  return found;
}

// One way of reaching the wrist point along a horizontal line through it: the arm plane at world
// azimuth `azimuth`, approach pitch `phi` in that plane, and the joint-1 axis at
// c = p5 - sigma * (cos line, sin line), where the reach in the plane is sign * sigma.
struct ReachFamily {
  double azimuth = 0;
  Pitch pitch{0.0};
  double sign = 1;
  bool roll_fits = false;
  double yaw_low = 0;    // lowest base yaw of the window that keeps joint 1 inside its limits
  double yaw_width = 0;  // width of that window
};

// Keeps joint 1 off its limits by this much (rad), and the reach off the ends of its intervals (m).
constexpr double kPlacementMargin = 1e-7;

// Samples the base placements of one gripper pose: for each horizontal line through the wrist
// point, the reach along it (both branches), then the base yaw.
class YouBot::PlacementSampler {
 public:
  PlacementSampler(const YouBot& robot, const Pose& X_WG, const BasePlacementResolution& resolution)
      : robot_(robot),
        X_WG_(X_WG),
        resolution_(resolution),
        R_(X_WG.linear()),
        p5_(X_WG.translation() - R_ * kTcp),
        height_(p5_.z() - kBaseHeight - kJ1Axis.z()),
        // Joint 1 holds theta1 = azimuth - yaw inside [kJ1 - upper, kJ1 - lower].
        yaw_width_(robot.limits_[0].upper - robot.limits_[0].lower - 2 * kPlacementMargin),
        num_yaws_(checked_sample_count(std::floor(yaw_width_ / resolution.yaw_step) + 1, yaw_width_,
                                       resolution.yaw_step, kMaxSamplesPerAxis,
                                       "base yaw_step (rad), yaws in the joint-1 window")) {}

  std::vector<PlanarPose> sample();

 private:
  [[nodiscard]] ReachFamily make_family(double azimuth, double phi, double sign) const;
  [[nodiscard]] bool planar_fits(const ReachFamily& family, double sigma) const;
  [[nodiscard]] bool sigma_range(const ReachFamily& family, double& low, double& high) const;
  [[nodiscard]] static bool in_window(double yaw, const ReachFamily& family);

  using Families = std::array<ReachFamily, 2>;
  using Intervals = ReachIntervals;
  void sample_line(double line_azimuth, const Families& families, bool forward_only);
  [[nodiscard]] bool feasible(const Families& families, double sigma) const {
    return planar_fits(families[0], sigma) || planar_fits(families[1], sigma);
  }
  [[nodiscard]] double feasible_edge(const Families& families, double outside, double inside) const;
  [[nodiscard]] Intervals feasible_intervals(const Families& families, double low,
                                             double high) const;
  void sample_intervals(double line_azimuth, const Families& families, const Intervals& intervals);
  void sample_yaws(const Vec3& axis, const Families& families, const std::array<bool, 2>& usable);

  const YouBot& robot_;
  const Pose& X_WG_;
  const BasePlacementResolution& resolution_;
  const Mat3 R_;
  const Vec3 p5_;        // the wrist point (arm_link_5 origin)
  const double height_;  // of p5 above the joint-1 axis point kJ1Axis
  const double yaw_width_;
  const int num_yaws_;  // over one family's yaw window
  std::vector<PlanarPose> placements_;
};

std::vector<PlanarPose> YouBot::PlacementSampler::sample() {
  const Vec3 approach = R_.col(2);
  const double approach_xy = std::hypot(approach.x(), approach.y());
  const bool vertical = approach_xy < kApproachTolerance;
  if (!vertical) {
    const double azimuth = std::atan2(approach.y(), approach.x());
    const double phi = std::atan2(approach_xy, approach.z());
    sample_line(azimuth, {make_family(azimuth, phi, 1.0), make_family(azimuth + kPi, -phi, -1.0)},
                false);
  } else {
    // The arm plane may face any way: sample its azimuth, starting where the roll is zero.
    const double phi = approach.z() > 0 ? 0.0 : kPi;
    const double sign = std::cos(phi);
    const double start = std::atan2(sign * R_(1, 0), sign * R_(0, 0));
    const int num_azimuths =
        std::max(1, checked_sample_count(std::ceil(kTwoPi / resolution_.yaw_step - 1e-9), kTwoPi,
                                         resolution_.yaw_step, kMaxSamplesPerAxis,
                                         "base yaw_step (rad), azimuths of a vertical approach"));
    for (int k = 0; k < num_azimuths; ++k) {
      const double azimuth = wrap_angle(start + k * kTwoPi / num_azimuths);
      sample_line(azimuth, {make_family(azimuth, phi, 1.0), make_family(azimuth + kPi, phi, -1.0)},
                  true);
    }
  }
  return std::move(placements_);
}

ReachFamily YouBot::PlacementSampler::make_family(double azimuth, double phi, double sign) const {
  const auto& limits = robot_.limits_;
  ReachFamily family{azimuth, Pitch(phi), sign, false, 0, yaw_width_};
  const Vec3 u(std::cos(azimuth), std::sin(azimuth), 0.0);
  const Vec3 n(-u.y(), u.x(), 0.0);
  const Vec3 x4 = family.pitch.c * u - family.pitch.s * Vec3::UnitZ();
  const double theta5 = std::atan2(n.dot(R_.col(0)), x4.dot(R_.col(0)));
  family.roll_fits = fits(kJ5 - theta5, limits[4]);
  family.yaw_low = azimuth - (kJ1 - limits[0].lower) + kPlacementMargin;
  return family;
}

bool YouBot::PlacementSampler::planar_fits(const ReachFamily& family, double sigma) const {
  if (!family.roll_fits) return false;
  const auto& limits = robot_.limits_;
  double rho = 0, zeta = 0;
  wrist_in_plane(family.sign * sigma, height_, family.pitch, rho, zeta);
  std::array<PlanarSolution, 2> planar{};
  const int count = solve_planar(rho, zeta, family.pitch, planar);
  for (int e = 0; e < count; ++e) {
    const PlanarSolution& s = planar[static_cast<std::size_t>(e)];
    if (fits(s.theta2 + kJ2, limits[1]) && fits(s.theta3 - kJ3, limits[2]) &&
        fits(s.theta4 + kJ4, limits[3])) {
      return true;
    }
  }
  return false;
}

// Range of sigma over which a family can reach at all (|wrist - shoulder| <= l2 + l3).
bool YouBot::PlacementSampler::sigma_range(const ReachFamily& family, double& low,
                                           double& high) const {
  double rho0 = 0, zeta = 0;
  wrist_in_plane(0.0, height_, family.pitch, rho0, zeta);
  const double reach = kUpperArm + kForearm;
  if (std::abs(zeta) > reach) return false;
  const double half = std::sqrt(reach * reach - zeta * zeta);
  // rho = sign * sigma + rho0 must lie in [-half, half].
  const double a = family.sign * (-half - rho0), b = family.sign * (half - rho0);
  low = std::min(a, b);
  high = std::max(a, b);
  return true;
}

bool YouBot::PlacementSampler::in_window(double yaw, const ReachFamily& family) {
  double d = yaw - family.yaw_low;
  d -= kTwoPi * std::floor(d / kTwoPi);
  return d <= family.yaw_width;
}

// Adds the sampled placements of one horizontal line through the wrist point.
void YouBot::PlacementSampler::sample_line(double line_azimuth, const Families& families,
                                           bool forward_only) {
  double low = 1e300, high = -1e300;
  for (const ReachFamily& family : families) {
    double a = 0, b = 0;
    if (family.roll_fits && sigma_range(family, a, b)) {
      low = std::min(low, a);
      high = std::max(high, b);
    }
  }
  if (forward_only) low = std::max(low, 0.0);
  if (!(low < high)) return;
  const auto bits = [](double value) { return std::bit_cast<std::uint64_t>(value); };
  const ReachScanKey key{{bits(height_), bits(families[0].pitch.phi), bits(families[1].pitch.phi),
                          bits(families[0].sign), bits(families[1].sign),
                          (families[0].roll_fits ? 1u : 0u) | (families[1].roll_fits ? 2u : 0u),
                          bits(low), bits(high), bits(resolution_.distance_step)}};
  std::optional<Intervals> intervals = robot_.remembered_reach_scan(key);
  if (!intervals) {
    intervals = feasible_intervals(families, low, high);
    robot_.remember_reach_scan(key, *intervals);
  }
  sample_intervals(line_azimuth, families, *intervals);
}

double YouBot::PlacementSampler::feasible_edge(const Families& families, double outside,
                                               double inside) const {
  for (int i = 0; i < 40; ++i) {
    const double mid = (outside + inside) / 2;
    (feasible(families, mid) ? inside : outside) = mid;
  }
  return inside;
}

// Feasible intervals of sigma in [low, high]: a scan finer than the sampling step, edges found by
// bisection.
YouBot::PlacementSampler::Intervals YouBot::PlacementSampler::feasible_intervals(
    const Families& families, double low, double high) const {
  const double scan_step = std::min(resolution_.distance_step / 2, 0.005);
  const int num_scan = checked_sample_count(std::ceil((high - low) / scan_step) + 1, high - low,
                                            scan_step, kMaxSamplesPerAxis,
                                            "base distance_step (m), reach scan at half the step");
  const double step = (high - low) / (num_scan - 1);
  Intervals intervals;
  bool previous = false;
  double start = 0;
  for (int i = 0; i < num_scan; ++i) {
    const double sigma = i + 1 == num_scan ? high : low + i * step;
    const bool now = feasible(families, sigma);
    if (now && !previous) start = i == 0 ? sigma : feasible_edge(families, sigma - step, sigma);
    if (!now && previous)
      intervals.emplace_back(start, feasible_edge(families, sigma, sigma - step));
    previous = now;
  }
  if (previous) intervals.emplace_back(start, high);
  return intervals;
}

// The reach sampled at distance_step over each interval, centred in it.
void YouBot::PlacementSampler::sample_intervals(double line_azimuth, const Families& families,
                                                const Intervals& intervals) {
  const Vec3 line(std::cos(line_azimuth), std::sin(line_azimuth), 0.0);
  for (const auto& [first, last] : intervals) {
    const double length = last - first - 2 * kPlacementMargin;
    if (length < 0) continue;
    const int num_sigmas = checked_sample_count(
        std::floor(length / resolution_.distance_step) + 1, length, resolution_.distance_step,
        kMaxSamplesPerAxis, "base distance_step (m), reaches over a feasible interval");
    const double sigma_offset =
        first + kPlacementMargin + (length - (num_sigmas - 1) * resolution_.distance_step) / 2;
    for (int k = 0; k < num_sigmas; ++k) {
      const double sigma = sigma_offset + k * resolution_.distance_step;
      const Vec3 axis = p5_ - sigma * line;  // the joint-1 axis
      sample_yaws(axis, families,
                  {planar_fits(families[0], sigma), planar_fits(families[1], sigma)});
    }
  }
}

// The base yaw sampled at yaw_step over each usable family's window, centred in it; a yaw the
// front family already covers is not repeated for the flipped one.
void YouBot::PlacementSampler::sample_yaws(const Vec3& axis, const Families& families,
                                           const std::array<bool, 2>& usable) {
  const double yaw_offset = (yaw_width_ - (num_yaws_ - 1) * resolution_.yaw_step) / 2;
  for (int f = 0; f < 2; ++f) {
    if (!usable[static_cast<std::size_t>(f)]) continue;
    const ReachFamily& family = families[static_cast<std::size_t>(f)];
    for (int j = 0; j < num_yaws_; ++j) {
      const double yaw = family.yaw_low + yaw_offset + j * resolution_.yaw_step;
      if (f == 1 && usable[0] && in_window(yaw, families[0])) continue;
      const PlanarPose base{axis.x() - kJ1Axis.x() * std::cos(yaw),
                            axis.y() - kJ1Axis.x() * std::sin(yaw), wrap_angle(yaw)};
      if (robot_.reachable(X_WG_, base)) placements_.push_back(base);
    }
  }
}

std::vector<PlanarPose> YouBot::base_placements(const Pose& X_WG,
                                                const BasePlacementResolution& resolution) const {
  check_base_placement_resolution(resolution);
  return PlacementSampler(*this, X_WG, resolution).sample();
}

// The PlacementSampler's loops at their largest: a vertical approach samples a line per yaw step;
// per line, a scan of the reach span and, per reach sample (a few more for interval ends), the
// yaw window of both families.
double YouBot::base_placement_work_bound(const BasePlacementResolution& resolution) const {
  check_base_placement_resolution(resolution);
  const double span = 2 * (kUpperArm + kForearm);
  const double lines = std::ceil(kTwoPi / resolution.yaw_step);
  const double scan = span / std::min(resolution.distance_step / 2, 0.005) + 2;
  const double reaches = span / resolution.distance_step + 4;
  const double yaw_width = limits_[0].upper - limits_[0].lower;
  const double yaws = 2 * (yaw_width / resolution.yaw_step + 1);
  return lines * (scan + reaches * yaws);
}

}  // namespace

std::shared_ptr<const RobotModel> make_youbot(const YouBotOptions& options) {
  return std::make_shared<const YouBot>(options);
}

}  // namespace tenon::robot
