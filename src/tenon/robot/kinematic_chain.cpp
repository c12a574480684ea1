#include "tenon/robot/kinematic_chain.h"

#include <algorithm>

namespace tenon::robot {

int KinematicChain::find_link(const std::string& name) const {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<JointLimit> KinematicChain::arm_limits() const {
  std::vector<JointLimit> limits;
  for (int j : arm_joints) {
    const ChainJoint& joint = joints[static_cast<std::size_t>(j)];
    limits.push_back({joint.name, joint.lower, joint.upper});
  }
  return limits;
}

int KinematicChain::arm_index(int j) const {
  const auto it = std::find(arm_joints.begin(), arm_joints.end(), j);
  return it == arm_joints.end() ? -1 : static_cast<int>(it - arm_joints.begin());
}

double KinematicChain::joint_value(int j, const JointVector& arm) const {
  const ChainJoint& joint = joints[static_cast<std::size_t>(j)];
  if (joint.type == JointType::kFixed) return 0.0;
  const int i = arm_index(j);
  if (i >= 0) return arm[i];
  return std::clamp(0.0, joint.lower, joint.upper);
}

Pose KinematicChain::joint_motion(int j, double value) const {
  const ChainJoint& joint = joints[static_cast<std::size_t>(j)];
  Pose motion = Pose::Identity();
  if (joint.type == JointType::kRevolute) {
    motion.linear() = Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
  } else if (joint.type == JointType::kPrismatic) {
    motion.translation() = joint.axis * value;
  }
  return motion;
}

void KinematicChain::link_poses(const JointVector& arm, std::vector<Pose>& X_BL) const {
  X_BL.resize(links.size());
  X_BL[0] = Pose::Identity();
  for (std::size_t l = 1; l < links.size(); ++l) {
    const int j = links[l].parent_joint;
    const ChainJoint& joint = joints[static_cast<std::size_t>(j)];
    const Pose& X_BP = X_BL[static_cast<std::size_t>(joint.parent_link)];
    // A fixed joint's motion is the identity; skipping it keeps the product exact.
    X_BL[l] = joint.type == JointType::kFixed
                  ? X_BP * joint.X_PJ
                  : X_BP * joint.X_PJ * joint_motion(j, joint_value(j, arm));
  }
}

}  // namespace tenon::robot
