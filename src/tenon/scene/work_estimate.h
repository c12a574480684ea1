#pragma once

#include <cstddef>
#include <vector>

#include "tenon/geometry/shape.h"
#include "tenon/robot/robot_model.h"
#include "tenon/scene/problem.h"

namespace tenon::scene {

// Upper estimates of the work a discretization asks for, computed from sizes and steps alone
// (nothing is sampled), in doubles so that no step is too fine to count.

// At most how many grasps generate_grasps() makes of the shape at this grasp step.
double grasp_count_bound(const geometry::CompositeShape& shape,
                         const robot::GripperGeometry& gripper, double grasp_step);

// The longest length grasp generation samples at the grasp step on the shape: a box's longest
// side, a cylinder's circumference or length, a mesh triangle's longest edge (m).
double longest_sampled_length(const geometry::CompositeShape& shape);

// The candidate base poses the domains would examine: for every operation input, the grasps of
// each of its parts times the base poses the robot model examines per grasp. `explicit_grasps`
// holds, per part, its number of explicit grasps (0: generated at the discretization's
// grasp_step). The problem's operations and assemblies must be in place; its grasps need not be.
double candidate_bound(const Problem& problem, const std::vector<std::size_t>& explicit_grasps,
                       const Discretization& discretization);

}  // namespace tenon::scene
