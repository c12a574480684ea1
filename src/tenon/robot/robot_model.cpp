#include "tenon/robot/robot_model.h"

#include <cmath>
#include <sstream>

#include "tenon/core/error.h"

namespace tenon::robot {

void check_base_placement_resolution(const BasePlacementResolution& resolution) {
  if (!(resolution.distance_step > 0) || !(resolution.yaw_step > 0)) {
    std::ostringstream message;
    message << "base placement resolution: expected distance_step > 0 and yaw_step > 0, got "
            << resolution.distance_step << " and " << resolution.yaw_step;
    throw InputError({}, message.str());
  }
}

std::vector<geometry::Primitive> GripperGeometry::fingers(double opening) const {
  // The inner faces sit exactly at +-opening/2; the boxes grow outward from there.
  const double center_y = opening / 2 + finger_size.y() / 2;
  std::vector<geometry::Primitive> boxes;
  boxes.reserve(2);
  boxes.push_back({geometry::Box{finger_size},
                   make_pose(Vec3(finger_center_x, center_y, finger_center_z)), "finger_left"});
  boxes.push_back({geometry::Box{finger_size},
                   make_pose(Vec3(finger_center_x, -center_y, finger_center_z)), "finger_right"});
  return boxes;
}

bool RobotModel::within_limits(const JointVector& arm, double tolerance) const {
  const auto limits = joint_limits();
  if (arm.size != static_cast<int>(limits.size())) return false;
  for (int i = 0; i < arm.size; ++i) {
    const JointLimit& limit = limits[static_cast<std::size_t>(i)];
    if (!(arm[i] >= limit.lower - tolerance && arm[i] <= limit.upper + tolerance)) return false;
  }
  return true;
}

bool RobotModel::self_collides(const RobotConfiguration& q) const {
  std::vector<Pose> X_WB;
  body_poses(q, X_WB);
  const auto all_bodies = bodies();
  for (const auto& [first, second] : self_collision_pairs()) {
    const auto i = static_cast<std::size_t>(first);
    const auto j = static_cast<std::size_t>(second);
    if (geometry::intersects(all_bodies[i].geometry, X_WB[i], all_bodies[j].geometry, X_WB[j])) {
      return true;
    }
  }
  return false;
}

int RobotModel::arm_of(const PlanarPose& base) const {
  const auto mounts = fixed_mounts();
  for (std::size_t i = 0; i < mounts.size(); ++i) {
    // A tolerance, as a plan file's numbers may come back rounded.
    constexpr double kSame = 1e-9;
    if (std::abs(mounts[i].x - base.x) <= kSame && std::abs(mounts[i].y - base.y) <= kSame &&
        std::abs(wrap_angle(mounts[i].yaw - base.yaw)) <= kSame) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace tenon::robot
