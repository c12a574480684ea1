#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tenon/core/ids.h"
#include "tenon/core/math.h"
#include "tenon/geometry/collision.h"
#include "tenon/robot/robot_in_world.h"
#include "tenon/scene/problem.h"

namespace tenon::execution {

// An assembly somewhere in the world: lying where it was picked or released, or held by robots.
struct WorldItem {
  std::string assembly;
  std::vector<std::pair<PartId, Pose>> parts;  // each part's X_WP
  std::vector<int> holders;                    // robots gripping it
};

struct RobotState {
  robot::RobotConfiguration q;
  int held_item = -1;  // into WorldState::items
};

// What stands where between two motions.
struct WorldState {
  std::vector<RobotState> robots;
  std::vector<WorldItem> items;
};

// The gripper may touch the assembly it is about to grasp, or has just released, while its grasp
// frame is within this distance (m) of the grasp pose: the last of the approach and the first of
// the retreat are the fingers' business. Everything else of the robot is checked against it. The
// documented zone, which `tenon validate` allows, is 0.05 m; motions keep 1 cm inside it, so that
// the validator's own samples near the zone's edge fall where the planner checked too.
inline constexpr double kGraspZone = 0.04;

// Which states of one moving robot collide, with the rest of the world standing still: the floor,
// the obstacles, every item not carried, every other robot as it stands. The item the robot
// carries moves with its gripper and is checked against all of that and the robot's own base and
// arm. The domain builder and the validator have their own checks; this one serves motions.
class MotionChecker {
 public:
  // `exempt_item` (or -1) with X_WG_exempt: the item being grasped or just released (kGraspZone).
  MotionChecker(const scene::Problem& problem, const robot::RobotInWorld& world,
                const WorldState& state, int mover, int exempt_item, const Pose& X_WG_exempt);

  // While the gripper is within kGraspZone of X_WG_goal, what the robot carries may touch these
  // items: the inputs already at the operation it brings its input to, which the parts of one
  // operation are meant to touch.
  void allow_contact_near(std::vector<int> items, const Pose& X_WG_goal) {
    contact_items_ = std::move(items);
    X_WG_contact_ = X_WG_goal;
  }

  // While the gripper is within kGraspZone of X_WG_start, what the robot carries may touch the
  // obstacles and the floor: it lifts off what it lay on.
  void allow_lift_off(const Pose& X_WG_start) {
    lift_off_ = true;
    X_WG_lift_off_ = X_WG_start;
  }

  // Why the robot collides at q, or nothing.
  [[nodiscard]] std::optional<std::string> collision(const robot::RobotConfiguration& q) const;
  [[nodiscard]] bool free(const robot::RobotConfiguration& q) const { return !collision(q); }
  [[nodiscard]] const robot::RobotModel& model() const { return world_.model(); }

 private:
  struct StaticBody {
    const geometry::CollisionBody* body;
    Pose X_WB;
    geometry::Aabb aabb;
    std::string what;
    int item = -1;
    int robot = -1;
  };
  struct CarriedPart {
    const geometry::CollisionBody* body;
    Pose X_GP;
    std::string name;
  };
  void add_static(const geometry::CollisionBody& body, const Pose& X_WB, std::string what, int item,
                  int robot);
  std::optional<std::string> robot_collision(const robot::RobotConfiguration& q,
                                             const robot::WorldBodies& bodies) const;
  std::optional<std::string> carried_collision(const robot::RobotConfiguration& q,
                                               const robot::WorldBodies& bodies) const;

  const scene::Problem& problem_;
  const robot::RobotInWorld& world_;
  geometry::CollisionShape floor_;
  std::vector<StaticBody> static_;
  std::vector<CarriedPart> carried_;
  int exempt_item_ = -1;
  Pose X_WG_exempt_ = Pose::Identity();
  bool lift_off_ = false;
  Pose X_WG_lift_off_ = Pose::Identity();
  std::vector<int> contact_items_;
  Pose X_WG_contact_ = Pose::Identity();
};

}  // namespace tenon::execution
