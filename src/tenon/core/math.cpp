#include "tenon/core/math.h"

#include <cmath>
#include <sstream>
#include <string>

#include "tenon/core/error.h"

namespace tenon {

double wrap_angle(double angle) {
  double wrapped = std::remainder(angle, 2.0 * kPi);
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

Mat3 rot_x(double angle) {
  return Eigen::AngleAxisd(angle, Vec3::UnitX()).toRotationMatrix();
}
Mat3 rot_y(double angle) {
  return Eigen::AngleAxisd(angle, Vec3::UnitY()).toRotationMatrix();
}
Mat3 rot_z(double angle) {
  return Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
}

Mat3 rot_rpy(double roll, double pitch, double yaw) {
  return rot_z(yaw) * rot_y(pitch) * rot_x(roll);
}

Pose make_pose(const Vec3& translation, const Mat3& rotation) {
  Pose pose = Pose::Identity();
  pose.linear() = rotation;
  pose.translation() = translation;
  return pose;
}

Pose make_pose(const Vec3& translation, const Quat& rotation) {
  return make_pose(translation, rotation.normalized().toRotationMatrix());
}

Pose make_pose_xyz_rpy(double x, double y, double z, double roll, double pitch, double yaw) {
  return make_pose(Vec3(x, y, z), rot_rpy(roll, pitch, yaw));
}

double rotation_distance(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

double translation_distance(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}

int checked_sample_count(double count, double extent, double step, int cap, std::string_view what) {
  if (std::isfinite(count) && count >= 0.0 && count <= static_cast<double>(cap)) {
    return static_cast<int>(count);
  }
  std::ostringstream message;
  message.precision(6);
  message << what << ": " << extent << " at a step of " << step << " needs ";
  if (!std::isfinite(count)) {
    message << "a sample count that is not a finite number (" << count << ")";
  } else if (count < 0.0) {
    message << "a negative sample count (" << count << ")";
  } else {
    message << count << " samples, more than the " << cap << " allowed along one axis";
  }
  message << "; use a coarser step";
  throw Error(message.str(), ErrorKind::kInput);
}

}  // namespace tenon
