#pragma once

#include <string>
#include <vector>

#include "tenon/core/math.h"
#include "tenon/geometry/shape.h"
#include "tenon/robot/robot_model.h"

namespace tenon::robot {

enum class JointType { kFixed, kRevolute, kPrismatic };

// One rigid link of a kinematic tree, its collision geometry in its own frame.
struct ChainLink {
  std::string name;
  int parent_joint = -1;  // index into KinematicChain::joints; -1 for the root
  std::vector<geometry::Primitive> collision;
};

// A joint as URDF describes it: the child frame is X_PJ * motion(value) in the parent frame, the
// motion a rotation about (revolute) or a translation along (prismatic) the unit axis.
struct ChainJoint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Pose X_PJ = Pose::Identity();
  Vec3 axis = Vec3::UnitZ();
  double lower = 0.0;  // rad or m; a URDF continuous joint gets [-2 pi, 2 pi]
  double upper = 0.0;
  double velocity = 0.0;  // the URDF limit's velocity (rad/s or m/s); 0 when it gives none
};

// A robot's kinematic tree below its base link, with the arm: the movable joints from the base
// link to the tool link, in chain order. Links are in tree order (a parent before its children),
// links[0] is the base link. Movable joints off the arm (fingers, wheels) are held at `rest`: the
// value nearest zero inside their limits.
struct KinematicChain {
  std::string source;  // the file it was read from, for messages
  std::vector<ChainLink> links;
  std::vector<ChainJoint> joints;
  int tool_link = 0;
  std::vector<int> arm_joints;  // indices into joints
  // The base link in the description's root link (the URDF root), through fixed joints.
  Pose X_RootBase = Pose::Identity();

  [[nodiscard]] int find_link(const std::string& name) const;  // -1 if absent
  [[nodiscard]] std::vector<JointLimit> arm_limits() const;
  // Pose of every link in the base link, X_BL, for arm joint values `arm` (links[0] gets the
  // identity).
  void link_poses(const JointVector& arm, std::vector<Pose>& X_BL) const;
  // The value of joint j in a configuration: the arm's value, or its rest value.
  [[nodiscard]] double joint_value(int j, const JointVector& arm) const;
  // Motion of joint j at `value`.
  [[nodiscard]] Pose joint_motion(int j, double value) const;
  // Index of joint j in the arm, or -1.
  [[nodiscard]] int arm_index(int j) const;
};

}  // namespace tenon::robot
