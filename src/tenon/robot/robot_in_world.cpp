#include "tenon/robot/robot_in_world.h"

namespace tenon::robot {
namespace {

bool only_lifts(const Pose& X) {
  return X.linear() == Mat3::Identity() && X.translation().x() == 0.0 && X.translation().y() == 0.0;
}

}  // namespace

RobotInWorld::RobotInWorld(const RobotModel& model, const Pose& X_WR)
    : model_(&model), X_WR_(X_WR), lift_only_(only_lifts(X_WR)), lift_(X_WR.translation().z()) {
  // A lift's inverse is written exactly; a general inverse may round.
  X_RW_ = lift_only_ ? make_pose(Vec3(0, 0, -lift_)) : X_WR.inverse(Eigen::Isometry);
}

RobotInWorld RobotInWorld::on_floor(const RobotModel& model, double floor_height) {
  return RobotInWorld(model, make_pose(Vec3(0, 0, floor_height)));
}

void RobotInWorld::to_world(Pose& X) const {
  if (!lift_only_) {
    X = X_WR_ * X;
  } else if (lift_ != 0.0) {
    X.translation().z() += lift_;
  }
}

void RobotInWorld::body_poses(const RobotConfiguration& q, std::vector<Pose>& X_WB) const {
  model_->body_poses(q, X_WB);
  for (auto& X : X_WB) to_world(X);
}

void RobotInWorld::world_bodies(const RobotConfiguration& q, WorldBodies& bodies) const {
  body_poses(q, bodies.X_WB);
  const auto model_bodies = model_->bodies();
  bodies.body_aabbs.resize(model_bodies.size());
  bodies.robot_aabb = geometry::Aabb{};
  for (std::size_t b = 0; b < model_bodies.size(); ++b) {
    bodies.body_aabbs[b] = model_bodies[b].geometry.local_aabb().transformed(bodies.X_WB[b]);
    bodies.robot_aabb.extend(bodies.body_aabbs[b]);
  }
}

Pose RobotInWorld::gripper_pose(const RobotConfiguration& q) const {
  Pose X_WG = model_->gripper_pose(q);
  to_world(X_WG);
  return X_WG;
}

}  // namespace tenon::robot
