#pragma once

#include <Eigen/Geometry>

#include <numbers>
#include <string_view>

namespace tenon {

// Poses follow the monogram convention: X_AB is the pose of frame B in frame A, so
// X_AC = X_AB * X_BC and p_A = X_AB * p_B. Lengths in metres, angles in radians.
using Pose = Eigen::Isometry3d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

inline constexpr double kPi = std::numbers::pi;

// Wraps an angle into (-pi, pi].
double wrap_angle(double angle);

Mat3 rot_x(double angle);
Mat3 rot_y(double angle);
Mat3 rot_z(double angle);
// Roll-pitch-yaw as in URDF: R = Rz(yaw) * Ry(pitch) * Rx(roll).
Mat3 rot_rpy(double roll, double pitch, double yaw);

Pose make_pose(const Vec3& translation, const Mat3& rotation = Mat3::Identity());
Pose make_pose(const Vec3& translation, const Quat& rotation);
Pose make_pose_xyz_rpy(double x, double y, double z, double roll, double pitch, double yaw);

// A robot base pose on the floor: position (x, y) of base_link in the world, heading yaw about +z.
struct PlanarPose {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// Largest rotation angle and translation distance between two poses.
double rotation_distance(const Pose& a, const Pose& b);
double translation_distance(const Pose& a, const Pose& b);

// The most samples one axis of a discretization may have (positions along a face, base yaws, ...).
// Far above what any sensible step asks for, and far below where a count stops fitting an int.
inline constexpr int kMaxSamplesPerAxis = 10'000'000;

// A sample count computed in double by the caller's own rounding (for instance
// std::floor(extent / step) + 1), as an int. Converting a double that is not finite or out of
// int's range is undefined behaviour, and a count anywhere near it asks for more memory and time
// than exist, so a count that is not finite, negative or above `cap` throws Error with
// ErrorKind::kInput: "<what>: <extent> at a step of <step> needs <count> samples, more than
// the <cap> allowed ...".
// `what` names the field and what it samples, e.g. "grasp_step (m), along a box face"; the text
// is only read on refusal, so a literal costs nothing on the hot path.
int checked_sample_count(double count, double extent, double step, int cap, std::string_view what);

}  // namespace tenon
