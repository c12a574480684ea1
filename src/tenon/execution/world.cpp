#include "tenon/execution/world.h"

#include <algorithm>

namespace tenon::execution {

using geometry::intersects;
using robot::BodyRole;

MotionChecker::MotionChecker(const scene::Problem& problem, const robot::RobotInWorld& world,
                             const WorldState& state, int mover, int exempt_item,
                             const Pose& X_WG_exempt)
    : problem_(problem),
      world_(world),
      floor_(geometry::CollisionShape::half_space_below(problem.floor_height)),
      exempt_item_(exempt_item),
      X_WG_exempt_(X_WG_exempt) {
  for (const auto& obstacle : problem.obstacles) {
    add_static(obstacle.body, obstacle.X_WB, "obstacle '" + obstacle.name + "'", -1, -1);
  }
  const auto& mover_state = state.robots.at(static_cast<std::size_t>(mover));
  const Pose X_WG = world.gripper_pose(mover_state.q);
  for (std::size_t i = 0; i < state.items.size(); ++i) {
    const WorldItem& item = state.items[i];
    const bool carried = static_cast<int>(i) == mover_state.held_item;
    for (const auto& [part, X_WP] : item.parts) {
      const scene::Part& p = problem.part(part);
      if (carried) {
        carried_.push_back({&p.body, X_WG.inverse() * X_WP, p.name});
      } else {
        add_static(p.body, X_WP, "part '" + p.name + "' of '" + item.assembly + "'",
                   static_cast<int>(i), -1);
      }
    }
  }
  robot::WorldBodies bodies;
  const auto model_bodies = world.model().bodies();
  for (std::size_t r = 0; r < state.robots.size(); ++r) {
    if (static_cast<int>(r) == mover) continue;
    world.world_bodies(state.robots[r].q, bodies);
    for (std::size_t b = 0; b < model_bodies.size(); ++b) {
      add_static(model_bodies[b].geometry, bodies.X_WB[b],
                 "robot " + std::to_string(r) + "'s " + model_bodies[b].name, -1,
                 static_cast<int>(r));
    }
  }
}

void MotionChecker::add_static(const geometry::CollisionBody& body, const Pose& X_WB,
                               std::string what, int item, int robot) {
  static_.push_back(
      {&body, X_WB, body.local_aabb().transformed(X_WB), std::move(what), item, robot});
}

std::optional<std::string> MotionChecker::collision(const robot::RobotConfiguration& q) const {
  if (!world_.model().within_limits(q.arm)) return "a joint is outside its limits";
  if (world_.model().self_collides(q)) return "the robot collides with itself";
  robot::WorldBodies bodies;
  world_.world_bodies(q, bodies);
  if (auto hit = robot_collision(q, bodies)) return hit;
  return carried_collision(q, bodies);
}

std::optional<std::string> MotionChecker::robot_collision(const robot::RobotConfiguration& q,
                                                          const robot::WorldBodies& bodies) const {
  const auto model_bodies = world_.model().bodies();
  const bool in_zone =
      exempt_item_ >= 0 && translation_distance(world_.gripper_pose(q), X_WG_exempt_) <= kGraspZone;
  for (std::size_t b = 0; b < model_bodies.size(); ++b) {
    const auto role = model_bodies[b].role;
    if (role != BodyRole::kBase &&
        intersects(model_bodies[b].geometry, bodies.X_WB[b], floor_, Pose::Identity())) {
      return model_bodies[b].name + " reaches into the floor";
    }
    const bool gripper = role == BodyRole::kPalm || role == BodyRole::kFinger;
    for (const StaticBody& other : static_) {
      if (!bodies.body_aabbs[b].overlaps(other.aabb)) continue;
      if (gripper && in_zone && other.item == exempt_item_) continue;
      if (intersects(model_bodies[b].geometry, bodies.X_WB[b], *other.body, other.X_WB)) {
        return model_bodies[b].name + " collides with " + other.what;
      }
    }
  }
  return std::nullopt;
}

std::optional<std::string> MotionChecker::carried_collision(
    const robot::RobotConfiguration& q, const robot::WorldBodies& bodies) const {
  if (carried_.empty()) return std::nullopt;
  const Pose X_WG = world_.gripper_pose(q);
  const auto model_bodies = world_.model().bodies();
  const bool inserting = translation_distance(X_WG, X_WG_contact_) <= kGraspZone;
  const auto may_touch = [&](int item) {
    return inserting && item >= 0 &&
           std::find(contact_items_.begin(), contact_items_.end(), item) != contact_items_.end();
  };
  const bool lifting = lift_off_ && translation_distance(X_WG, X_WG_lift_off_) <= kGraspZone;
  for (const CarriedPart& part : carried_) {
    const Pose X_WP = X_WG * part.X_GP;
    const geometry::Aabb box = part.body->local_aabb().transformed(X_WP);
    if (!lifting && intersects(*part.body, X_WP, floor_, Pose::Identity())) {
      return "the carried part '" + part.name + "' reaches into the floor";
    }
    for (const StaticBody& other : static_) {
      if (may_touch(other.item) || (lifting && other.item < 0 && other.robot < 0)) continue;
      if (box.overlaps(other.aabb) && intersects(*part.body, X_WP, *other.body, other.X_WB)) {
        return "the carried part '" + part.name + "' collides with " + other.what;
      }
    }
    for (std::size_t b = 0; b < model_bodies.size(); ++b) {
      const auto role = model_bodies[b].role;
      if (role == BodyRole::kPalm || role == BodyRole::kFinger) continue;
      if (box.overlaps(bodies.body_aabbs[b]) &&
          intersects(*part.body, X_WP, model_bodies[b].geometry, bodies.X_WB[b])) {
        return "the carried part '" + part.name + "' collides with the robot's " +
               model_bodies[b].name;
      }
    }
  }
  return std::nullopt;
}

}  // namespace tenon::execution
