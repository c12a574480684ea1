#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tenon/robot/chain_robot.h"
#include "tenon/robot/kinematic_chain.h"

namespace tenon::robot {

// How a URDF's collision meshes are collided: as read (a non-convex mesh keeps its triangles),
// or each replaced by its convex hull (geometry::convex_hull), a convex polytope: faster, and
// larger where the mesh is not convex.
enum class MeshCollision { kExact, kConvexHull };

// What to take from a URDF: the arm runs from base_link to tool_link. With finger_joints (two
// joint names), the gripper too: see read_urdf_robot.
struct UrdfReadOptions {
  std::string base_link;
  std::string tool_link;
  MeshCollision mesh_collision = MeshCollision::kExact;
  std::vector<std::string> finger_joints{};
  Pose X_TG = Pose::Identity();  // the grasp frame G in the tool link, for the fingers
};

// A chain and, when finger_joints were named, the parallel gripper its finger links describe.
struct UrdfRobot {
  KinematicChain chain;
  std::optional<ParametricGripper> gripper;
};

// Reads a URDF file (urdfdom) into a kinematic chain: the links below base_link with their
// collision elements (box, cylinder, sphere, mesh) and the joints with their limits. Visual and
// inertial elements are ignored. Meshes are read with
// geometry::load_mesh, relative to the URDF's folder (or `file://`); `package://` is refused, as
// tenon knows no ROS packages. A mesh scale must be uniform.
//
// The arm: revolute, continuous and prismatic joints on the path from base_link to tool_link, at
// most kMaxArmJoints. base_link must hang from the URDF root through fixed joints only. Floating
// and planar joints below base_link are refused.
//
// Every error is an InputError naming the file and the element. urdfdom reports no line numbers;
// the line given is the first line of the file that names the element (name="..."), when found.
KinematicChain read_urdf(const std::string& path, const UrdfReadOptions& options);

// The same for URDF text; `source` names it in messages and meshes are read relative to
// `mesh_folder`.
KinematicChain parse_urdf(const std::string& xml, const std::string& source,
                          const std::string& mesh_folder, const UrdfReadOptions& options);

// read_urdf, and the gripper from the URDF's fingers when options.finger_joints names them: two
// prismatic joints hanging from the tool link through fixed joints, each moving one finger link
// (with the links fixed below it). In G (X_TG, at the joints' rest values) the finger links'
// collision geometry is bounded by boxes; the two boxes must mirror each other across G's x-z
// plane, and the joint axes must be opposite and along G's y. The gripper's finger box is that
// bounding box, its max_opening the distance between the inner faces with both joints at their
// outward limits; the fingers must open symmetrically about G and close to touching (both within
// 1e-6 m). The finger links then leave the chain's collision geometry: the model's finger bodies
// stand for them. A finger that does not fit is an InputError naming the URDF element.
UrdfRobot read_urdf_robot(const std::string& path, const UrdfReadOptions& options);
UrdfRobot parse_urdf_robot(const std::string& xml, const std::string& source,
                           const std::string& mesh_folder, const UrdfReadOptions& options);

}  // namespace tenon::robot
