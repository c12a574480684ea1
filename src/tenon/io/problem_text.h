#pragma once

#include "tenon/core/math.h"

// How the problem reader turns the angles and rotations it reads into radians and matrices. The
// writer checks the text it writes against these same functions, so that a written problem reads
// back bit for bit; change one side only together with the other.
namespace tenon::io::problem_text {

inline constexpr int kFormatVersion = 1;

// The model a problem names when `robots` has no `model`.
inline constexpr const char* kDefaultRobotModel = "youbot";

// Pose keys rpy, rpy_deg and quaternion [w, x, y, z].
inline Mat3 rotation_from_rpy(const Vec3& rpy) {
  return rot_rpy(rpy[0], rpy[1], rpy[2]);
}
inline Mat3 rotation_from_rpy_deg(const Vec3& rpy_deg) {
  return rotation_from_rpy(rpy_deg * (kPi / 180.0));
}
inline Mat3 rotation_from_quaternion(const Quat& q) {
  return q.normalized().toRotationMatrix();
}

// discretization.base_yaw_step_deg.
inline double radians_from_degrees(double degrees) {
  return degrees * kPi / 180.0;
}

}  // namespace tenon::io::problem_text
