#pragma once

#include <string>

#include "tenon/robot/kinematic_chain.h"

namespace tenon::robot {

// What to take from a URDF: the arm runs from base_link to tool_link.
struct UrdfReadOptions {
  std::string base_link;
  std::string tool_link;
};

// Reads a URDF file (urdfdom) into a kinematic chain: the links below base_link with their
// collision elements (box, cylinder, sphere, mesh) and the joints with their limits. Visual and
// inertial elements are ignored. A sphere becomes a closed polyhedron circumscribing it (the
// collision layer has no sphere), so it is slightly larger, never smaller. Meshes are read with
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

}  // namespace tenon::robot
