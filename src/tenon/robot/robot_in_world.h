#pragma once

#include <vector>

#include "tenon/core/math.h"
#include "tenon/geometry/shape.h"
#include "tenon/robot/robot_model.h"

namespace tenon::robot {

// A robot's collision bodies posed in the world for one configuration, in the order of
// RobotModel::bodies() (whose geometry is in each body's own frame): the world pose X_WB and the
// world AABB of every body, and the AABB of the whole robot. Reuse one across configurations.
struct WorldBodies {
  std::vector<Pose> X_WB;
  std::vector<geometry::Aabb> body_aabbs;
  geometry::Aabb robot_aabb;
};

// A robot model placed in the world: the one place that turns the model's poses into world poses,
// for domain building, the validator and whatever shows or executes a plan.
//
// The model's kinematics is written in its root frame R: for the youBot the floor it drives on
// (z = 0 on the floor, base poses planar in R); for a fixed-base arm, its mount. X_WR puts R in
// the world, so a floor at height h is X_WR = Trans(0, 0, h).
//
// Immutable and safe to share between threads. The model must outlive it.
class RobotInWorld {
 public:
  RobotInWorld(const RobotModel& model, const Pose& X_WR);
  // A mobile robot on a floor at world height `floor_height` (m).
  static RobotInWorld on_floor(const RobotModel& model, double floor_height);

  [[nodiscard]] const RobotModel& model() const { return *model_; }
  [[nodiscard]] const Pose& X_WR() const { return X_WR_; }
  // R from the world: a gripper pose X_WG becomes X_RW * X_WG, the pose the model's
  // inverse_kinematics() and base_placements() take.
  [[nodiscard]] const Pose& X_RW() const { return X_RW_; }

  // World pose of every body, in the order of model().bodies().
  void body_poses(const RobotConfiguration& q, std::vector<Pose>& X_WB) const;
  // World poses and AABBs of every body, and the robot's AABB.
  void world_bodies(const RobotConfiguration& q, WorldBodies& bodies) const;
  // Forward kinematics of the grasp frame G (see GripperGeometry) in the world: X_WG.
  [[nodiscard]] Pose gripper_pose(const RobotConfiguration& q) const;

 private:
  // X_RT becomes X_WT.
  void to_world(Pose& X) const;

  const RobotModel* model_;
  Pose X_WR_;
  Pose X_RW_;
  // Set when X_WR only lifts R along world z (a floor): the lift is then added to z alone, so
  // every other coordinate stays bit for bit what the model computed.
  bool lift_only_ = false;
  double lift_ = 0.0;
};

}  // namespace tenon::robot
