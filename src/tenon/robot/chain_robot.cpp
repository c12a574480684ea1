#include "tenon/robot/chain_robot.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "tenon/core/error.h"
#include "tenon/core/random.h"
#include "tenon/core/text.h"

namespace tenon::robot {
namespace {

constexpr double kAnalyticAgreement = 1e-9;  // m and rad between the chain and an analytic model
constexpr int kAnalyticChecks = 200;

// Links joined by fixed joints form one rigid group; group_of[l] is the group of link l and
// group_parent[g] the group a group hangs from through one moving joint (-1 for the base group).
struct RigidGroups {
  std::vector<int> group_of;
  std::vector<int> group_parent;
};

RigidGroups rigid_groups(const KinematicChain& chain) {
  RigidGroups groups;
  groups.group_of.assign(chain.links.size(), 0);
  groups.group_parent.push_back(-1);
  for (std::size_t l = 1; l < chain.links.size(); ++l) {
    const ChainJoint& joint = chain.joints[static_cast<std::size_t>(chain.links[l].parent_joint)];
    const int parent_group = groups.group_of[static_cast<std::size_t>(joint.parent_link)];
    if (joint.type == JointType::kFixed) {
      groups.group_of[l] = parent_group;
    } else {
      groups.group_of[l] = static_cast<int>(groups.group_parent.size());
      groups.group_parent.push_back(parent_group);
    }
  }
  return groups;
}

bool is_fixed_below(const KinematicChain& chain, int link, int ancestor) {
  while (link != ancestor && link != 0) {
    const ChainJoint& joint = chain.joints[static_cast<std::size_t>(
        chain.links[static_cast<std::size_t>(link)].parent_joint)];
    if (joint.type != JointType::kFixed) return false;
    link = joint.parent_link;
  }
  return link == ancestor;
}

class ChainRobot final : public RobotModel {
 public:
  ChainRobot(KinematicChain chain, const ChainRobotOptions& options);

  std::string_view name() const override { return options_.name; }
  std::span<const JointLimit> joint_limits() const override { return limits_; }
  double base_height() const override {
    return options_.mount_height + chain_.X_RootBase.translation().z();
  }
  std::span<const PlanarPose> fixed_mounts() const override { return options_.mounts; }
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
  // The base link in R for a base pose.
  Pose base_link_pose(const PlanarPose& base) const;
  void add_bodies();
  void add_gripper();
  void compute_pairs();
  void name_pairs();
  void check_analytic() const;
  RobotConfiguration random_configuration(Rng& rng) const;
  // What the reachability map's cache key hashes besides the map options: the description file's
  // text, the chain as read (links, joints, limits), X_TG and the base link in the floor frame.
  std::string map_description() const;
  // G in the floor frame under the base, and in the base link.
  static Pose X_FG_of(const Pose& X_WG, const PlanarPose& base);
  Pose X_BG_of(const Pose& X_WG, const PlanarPose& base) const;
  std::vector<PlanarPose> map_placements(const Pose& X_WG,
                                         const BasePlacementResolution& resolution) const;

  KinematicChain chain_;
  ChainRobotOptions options_;
  std::vector<JointLimit> limits_;
  GripperGeometry gripper_;
  std::vector<RobotBody> bodies_;
  std::vector<int> body_link_;  // the link of each body; the fingers' is the tool link
  std::vector<std::pair<int, int>> pairs_;
  bool lift_only_ = false;     // X_RootBase is a pure lift along z
  CachedReachabilityMap map_;  // base: mobile without an analytic model

 public:
  [[nodiscard]] const CachedReachabilityMap& reach_map() const { return map_; }
};

ChainRobot::ChainRobot(KinematicChain chain, const ChainRobotOptions& options)
    : chain_(std::move(chain)), options_(options), limits_(chain_.arm_limits()) {
  const Pose& X = chain_.X_RootBase;
  lift_only_ =
      X.linear() == Mat3::Identity() && X.translation().x() == 0 && X.translation().y() == 0;
  if (options_.base == BaseMode::kFixed && options_.mounts.empty()) {
    options_.mounts.push_back({});
  }
  if (options_.base == BaseMode::kMobile && !options_.mounts.empty()) {
    throw InputError({chain_.source, 0, 0}, "mounts are for base: fixed; a mobile base has none");
  }
  add_bodies();
  add_gripper();
  if (options_.self_collision_pairs.empty()) {
    compute_pairs();
  } else {
    name_pairs();
  }
  if (options_.analytic != nullptr) check_analytic();
  if (options_.base == BaseMode::kMobile && options_.analytic == nullptr) {
    if (chain_.arm_joints.empty()) {
      throw InputError({chain_.source, 0, 0},
                       "base: mobile needs an arm: the chain from the base link to the tool link "
                       "has no moving joint");
    }
    map_ = cached_reachability_map(chain_, options_.X_TG, base_link_pose({}), options_.reach_map,
                                   map_description(), options_.cache_dir);
    if (!map_.warning.empty()) std::cerr << "tenon: warning: " << map_.warning << "\n";
  }
}

std::string ChainRobot::map_description() const {
  std::ostringstream out;
  out << std::hexfloat;
  out << "kinematic chain from " << chain_.links.front().name << " to "
      << chain_.links[static_cast<std::size_t>(chain_.tool_link)].name << "\n";
  if (std::ifstream in(chain_.source, std::ios::binary); in) {
    out << "description text:\n" << in.rdbuf() << "\n";
  }
  const auto matrix = [&out](const Pose& X) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) out << X.matrix()(r, c) << ' ';
    }
    out << "\n";
  };
  for (const ChainJoint& joint : chain_.joints) {
    out << "joint " << joint.name << ' ' << static_cast<int>(joint.type) << ' ' << joint.parent_link
        << ' ' << joint.child_link << ' ' << joint.axis.transpose() << ' ' << joint.lower << ' '
        << joint.upper << ' ';
    matrix(joint.X_PJ);
  }
  out << "arm";
  for (int j : chain_.arm_joints) out << ' ' << j;
  out << "\nX_TG ";
  matrix(options_.X_TG);
  out << "X_FB ";
  matrix(base_link_pose({}));
  return out.str();
}

Pose ChainRobot::X_FG_of(const Pose& X_WG, const PlanarPose& base) {
  return make_pose(Vec3(base.x, base.y, 0), rot_z(base.yaw)).inverse(Eigen::Isometry) * X_WG;
}

Pose ChainRobot::X_BG_of(const Pose& X_WG, const PlanarPose& base) const {
  return base_link_pose(base).inverse(Eigen::Isometry) * X_WG;
}

Pose ChainRobot::base_link_pose(const PlanarPose& base) const {
  if (lift_only_) return make_pose(Vec3(base.x, base.y, base_height()), rot_z(base.yaw));
  return make_pose(Vec3(base.x, base.y, options_.mount_height), rot_z(base.yaw)) *
         chain_.X_RootBase;
}

void ChainRobot::add_bodies() {
  for (std::size_t l = 0; l < chain_.links.size(); ++l) {
    const ChainLink& link = chain_.links[l];
    if (link.collision.empty()) continue;
    const int index = static_cast<int>(l);
    BodyRole role = BodyRole::kArm;
    if (is_fixed_below(chain_, index, 0)) role = BodyRole::kBase;
    if (index != chain_.tool_link && is_fixed_below(chain_, index, chain_.tool_link)) {
      role = BodyRole::kPalm;
    }
    bodies_.push_back({link.name, role, geometry::CollisionBody(link.name, link.collision)});
    body_link_.push_back(index);
  }
}

void ChainRobot::add_gripper() {
  const ParametricGripper& g = options_.gripper;
  gripper_.max_opening = g.max_opening;
  gripper_.finger_size = g.finger_size;
  gripper_.finger_center_x = g.finger_center_x;
  gripper_.finger_center_z = g.finger_center_z;
  // The palm: the tool link and what is fixed below it, in G.
  std::vector<Pose> X_BL;
  JointVector rest;
  rest.size = static_cast<int>(limits_.size());
  chain_.link_poses(rest, X_BL);
  const Pose X_GB = (X_BL[static_cast<std::size_t>(chain_.tool_link)] * options_.X_TG).inverse();
  // What is fixed below the tool link first, then the tool link (the youBot's order).
  std::vector<std::size_t> palm_links;
  for (std::size_t l = 0; l < chain_.links.size(); ++l) {
    const int link = static_cast<int>(l);
    if (link != chain_.tool_link && is_fixed_below(chain_, link, chain_.tool_link)) {
      palm_links.push_back(l);
    }
  }
  palm_links.push_back(static_cast<std::size_t>(chain_.tool_link));
  for (std::size_t l : palm_links) {
    for (const geometry::Primitive& p : chain_.links[l].collision) {
      gripper_.palm.push_back({p.shape, X_GB * X_BL[l] * p.X_FS, p.name});
    }
  }
  for (int side : {1, -1}) {
    const std::string body_name = side > 0 ? "finger_left" : "finger_right";
    const Vec3 center(g.finger_center_x, side * g.finger_size.y() / 2, g.finger_center_z);
    geometry::CollisionBody body(body_name,
                                 {{geometry::Box{g.finger_size}, make_pose(center), body_name}});
    bodies_.push_back({body_name, BodyRole::kFinger, std::move(body)});
    body_link_.push_back(chain_.tool_link);
  }
}

RobotConfiguration ChainRobot::random_configuration(Rng& rng) const {
  RobotConfiguration q;
  q.arm.size = static_cast<int>(limits_.size());
  for (int i = 0; i < q.arm.size; ++i) {
    q.arm[i] = rng.uniform(limits_[static_cast<std::size_t>(i)].lower,
                           limits_[static_cast<std::size_t>(i)].upper);
  }
  q.gripper_opening = gripper_.max_opening;
  return q;
}

void ChainRobot::compute_pairs() {
  const RigidGroups groups = rigid_groups(chain_);
  std::vector<std::pair<int, int>> candidates;
  for (int a = 0; a < static_cast<int>(bodies_.size()); ++a) {
    for (int b = a + 1; b < static_cast<int>(bodies_.size()); ++b) {
      const int ga =
          groups.group_of[static_cast<std::size_t>(body_link_[static_cast<std::size_t>(a)])];
      const int gb =
          groups.group_of[static_cast<std::size_t>(body_link_[static_cast<std::size_t>(b)])];
      const bool adjacent = ga == gb || groups.group_parent[static_cast<std::size_t>(ga)] == gb ||
                            groups.group_parent[static_cast<std::size_t>(gb)] == ga;
      if (!adjacent) candidates.emplace_back(a, b);
    }
  }
  std::vector<int> hits(candidates.size(), 0);
  Rng rng(options_.seed);
  std::vector<Pose> X_WB;
  for (int s = 0; s < options_.self_collision_samples; ++s) {
    body_poses(random_configuration(rng), X_WB);
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const auto [a, b] = candidates[c];
      const auto i = static_cast<std::size_t>(a), j = static_cast<std::size_t>(b);
      if (geometry::intersects(bodies_[i].geometry, X_WB[i], bodies_[j].geometry, X_WB[j])) {
        ++hits[c];
      }
    }
  }
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    if (hits[c] < options_.self_collision_samples) pairs_.push_back(candidates[c]);
  }
}

void ChainRobot::name_pairs() {
  const auto find = [this](const std::string& name) {
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
      if (bodies_[b].name == name) return static_cast<int>(b);
    }
    std::vector<std::string> names;
    for (const RobotBody& body : bodies_) names.push_back(body.name);
    throw InputError({chain_.source, 0, 0}, "self-collision pair names body " + in_quotes(name) +
                                                ", which the robot does not have; its bodies are " +
                                                join(names));
  };
  for (const auto& [first, second] : options_.self_collision_pairs) {
    pairs_.emplace_back(find(first), find(second));
  }
}

void ChainRobot::check_analytic() const {
  Rng rng(options_.seed);
  for (int s = 0; s < kAnalyticChecks; ++s) {
    const RobotConfiguration q = random_configuration(rng);
    const Pose mine = gripper_pose(q), theirs = options_.analytic->gripper_pose(q);
    if (options_.analytic->num_arm_joints() != num_arm_joints() ||
        translation_distance(mine, theirs) > kAnalyticAgreement ||
        rotation_distance(mine, theirs) > kAnalyticAgreement) {
      throw InputError({chain_.source, 0, 0},
                       "the URDF's kinematics differs from the analytic model " +
                           in_quotes(std::string(options_.analytic->name())) +
                           " by more than 1e-9; drop analytic_ik or fix the URDF");
    }
  }
}

void ChainRobot::body_poses(const RobotConfiguration& q, std::vector<Pose>& X_WB) const {
  std::vector<Pose> X_BL;
  chain_.link_poses(q.arm, X_BL);
  const Pose X_WL = base_link_pose(q.base);
  X_WB.resize(bodies_.size());
  const std::size_t num_links = bodies_.size() - 2;
  for (std::size_t b = 0; b < num_links; ++b) {
    X_WB[b] = X_WL * X_BL[static_cast<std::size_t>(body_link_[b])];
  }
  const Pose X_WG = X_WL * X_BL[static_cast<std::size_t>(chain_.tool_link)] * options_.X_TG;
  const Vec3 half_opening = X_WG.linear().col(1) * (q.gripper_opening / 2);
  X_WB[num_links] = X_WG;
  X_WB[num_links].translation() += half_opening;
  X_WB[num_links + 1] = X_WG;
  X_WB[num_links + 1].translation() -= half_opening;
}

// The arm joints' speeds are the URDF's <limit velocity>; a fixed base does not move.
VelocityLimits ChainRobot::velocity_limits() const {
  VelocityLimits limits;
  if (options_.base == BaseMode::kMobile) {
    limits.base_speed = options_.base_speed;
    limits.base_yaw_rate = options_.base_yaw_rate;
  }
  limits.joint_speed.size = static_cast<int>(chain_.arm_joints.size());
  for (int j = 0; j < limits.joint_speed.size; ++j) {
    limits.joint_speed[j] = chain_.joints[static_cast<std::size_t>(chain_.arm_joints[j])].velocity;
  }
  return limits;
}

Pose ChainRobot::gripper_pose(const RobotConfiguration& q) const {
  std::vector<Pose> X_BL;
  chain_.link_poses(q.arm, X_BL);
  return base_link_pose(q.base) * X_BL[static_cast<std::size_t>(chain_.tool_link)] * options_.X_TG;
}

std::vector<IkSolution> ChainRobot::inverse_kinematics(const Pose& X_WG,
                                                       const PlanarPose& base) const {
  if (options_.analytic != nullptr) return options_.analytic->inverse_kinematics(X_WG, base);
  const Pose X_BG = X_BG_of(X_WG, base);
  if (map_.map != nullptr) {
    if (const std::optional<JointVector> seed = map_.map->seed(X_FG_of(X_WG, base))) {
      return chain_inverse_kinematics(chain_, options_.X_TG, X_BG, options_.seed,
                                      options_.ik_restarts, std::span(&*seed, 1));
    }
  }
  return chain_inverse_kinematics(chain_, options_.X_TG, X_BG, options_.seed, options_.ik_restarts);
}

namespace {

struct MapGrid {
  int distances = 0;
  int angles = 0;
};

MapGrid map_grid(const ReachabilityMap& map, const BasePlacementResolution& resolution) {
  check_base_placement_resolution(resolution);
  const double reach = map.max_reach();
  return {checked_sample_count(std::ceil(reach / resolution.distance_step), reach,
                               resolution.distance_step, kMaxSamplesPerAxis,
                               "base distance_step (m), distances of the base from the gripper"),
          checked_sample_count(std::ceil(2 * kPi / resolution.yaw_step - 1e-9), 2 * kPi,
                               resolution.yaw_step, kMaxSamplesPerAxis,
                               "base yaw_step (rad), headings around the gripper")};
}

}  // namespace

// The grid: the pivot at distance r from G's vertical, on the line that makes the angle alpha
// with G's horizontal heading, and the base turned so that G's bearing from the pivot is beta.
std::vector<PlanarPose> ChainRobot::map_placements(
    const Pose& X_WG, const BasePlacementResolution& resolution) const {
  const ReachabilityMap& map = *map_.map;
  const MapGrid grid = map_grid(map, resolution);
  // Height and tilt do not change with the base pose: G's pose in the world gives them.
  const ReachabilityMap::Heading h = map.heading(X_WG);
  if (!map.has_prefix(h.prefix)) return {};
  const double angle_step = 2 * kPi / grid.angles;
  const Vec3& pivot_F = map.pivot();
  std::vector<PlanarPose> placements;
  JointVector solution;
  for (int k = 0; k < grid.distances; ++k) {
    const double r = (k + 0.5) * resolution.distance_step;
    for (int j = 0; j < grid.angles; ++j) {
      const double line = h.heading - (j + 0.5) * angle_step;  // from the pivot toward G
      const double pivot_x = h.p_F.x() - r * std::cos(line),
                   pivot_y = h.p_F.y() - r * std::sin(line);
      for (int l = 0; l < grid.angles; ++l) {
        const double yaw = line - (l + 0.5) * angle_step;
        const double c = std::cos(yaw), s = std::sin(yaw);
        const PlanarPose base{pivot_x - (c * pivot_F.x() - s * pivot_F.y()),
                              pivot_y - (s * pivot_F.x() + c * pivot_F.y()), wrap_angle(yaw)};
        const std::optional<JointVector> seed = map.seed(X_FG_of(X_WG, base));
        if (!seed) continue;
        if (chain_ik_descent(chain_, options_.X_TG, X_BG_of(X_WG, base), *seed, solution)) {
          placements.push_back(base);
        }
      }
    }
  }
  return placements;
}

std::vector<PlanarPose> ChainRobot::base_placements(
    const Pose& X_WG, const BasePlacementResolution& resolution) const {
  if (options_.analytic != nullptr) return options_.analytic->base_placements(X_WG, resolution);
  if (map_.map != nullptr) return map_placements(X_WG, resolution);
  std::vector<PlanarPose> reachable;
  for (const PlanarPose& mount : options_.mounts) {
    if (!inverse_kinematics(X_WG, mount).empty()) reachable.push_back(mount);
  }
  return reachable;
}

double ChainRobot::base_placement_work_bound(const BasePlacementResolution& resolution) const {
  if (options_.analytic != nullptr) return options_.analytic->base_placement_work_bound(resolution);
  if (map_.map != nullptr) {
    const MapGrid grid = map_grid(*map_.map, resolution);
    return static_cast<double>(grid.distances) * grid.angles * grid.angles;
  }
  return static_cast<double>(options_.mounts.size());
}

}  // namespace

ChainRobotMapInfo chain_robot_map(const RobotModel& model) {
  const auto* robot = dynamic_cast<const ChainRobot*>(&model);
  if (robot == nullptr) return {};
  return {robot->reach_map().map, robot->reach_map().origin, robot->reach_map().file};
}

std::shared_ptr<const RobotModel> make_chain_robot(KinematicChain chain,
                                                   const ChainRobotOptions& options) {
  return std::make_shared<const ChainRobot>(std::move(chain), options);
}

}  // namespace tenon::robot
