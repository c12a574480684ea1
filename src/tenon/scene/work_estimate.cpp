#include "tenon/scene/work_estimate.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "tenon/geometry/mesh_ray.h"

namespace tenon::scene {
namespace {

// Positions along a face of this length: one per step, and the one at the centre.
double positions(double length, double step) {
  return length / step + 1;
}

// Mirrors box_grasps() in grasps.cpp: per closing axis that fits, per approach axis, both
// approach signs and finger orientations, two depths, positions along the third axis.
double box_bound(const geometry::Box& box, double max_opening, double step) {
  double count = 0;
  for (int i = 0; i < 3; ++i) {
    if (box.size[i] > max_opening) continue;
    for (int j = 0; j < 3; ++j) {
      if (j != i) count += 2 * 2 * 2 * positions(box.size[3 - i - j], step);
    }
  }
  return count;
}

// Mirrors cylinder_grasps(): approach angles by arc (at least 8, rounded up to a multiple of 4).
double cylinder_bound(const geometry::Cylinder& cylinder, double max_opening, double step) {
  const double angles = std::max(8.0, 2 * kPi * cylinder.radius / step + 4);
  double count = 0;
  if (2 * cylinder.radius <= max_opening)
    count += angles * 2 * 2 * positions(cylinder.length, step);
  if (cylinder.length <= max_opening) count += angles * 2 * 2;
  return count;
}

// Mirrors sphere_grasps(): six approach axes, closing directions by arc around each, two depths.
double sphere_bound(const geometry::Sphere& sphere, double max_opening, double step) {
  if (2 * sphere.radius > max_opening) return 0;
  const double angles = std::max(8.0, 2 * kPi * sphere.radius / step + 4);
  return 6 * angles * 2;
}

// Mirrors mesh_grasps(): per surface sample, four approaches, both finger orientations, two
// depths (before duplicates are dropped, which is also the work of generating them).
double mesh_bound(const geometry::TriangleMesh& mesh, double step) {
  return geometry::surface_sample_count(mesh, step) * 4 * 2 * 2;
}

}  // namespace

double longest_sampled_length(const geometry::CompositeShape& shape) {
  double longest = 0;
  for (const geometry::Primitive& primitive : shape.primitives) {
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, geometry::Box>) {
            longest = std::max(longest, s.size.maxCoeff());
          } else if constexpr (std::is_same_v<T, geometry::Cylinder>) {
            longest = std::max({longest, 2 * kPi * s.radius, s.length});
          } else if constexpr (std::is_same_v<T, geometry::Sphere>) {
            longest = std::max(longest, 2 * kPi * s.radius);
          } else {
            longest = std::max(longest, geometry::longest_triangle_edge(*s));
          }
        },
        primitive.shape);
  }
  return longest;
}

double grasp_count_bound(const geometry::CompositeShape& shape,
                         const robot::GripperGeometry& gripper, double grasp_step) {
  double count = 0;
  for (const geometry::Primitive& primitive : shape.primitives) {
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, geometry::Box>) {
            count += box_bound(s, gripper.max_opening, grasp_step);
          } else if constexpr (std::is_same_v<T, geometry::Cylinder>) {
            count += cylinder_bound(s, gripper.max_opening, grasp_step);
          } else if constexpr (std::is_same_v<T, geometry::Sphere>) {
            count += sphere_bound(s, gripper.max_opening, grasp_step);
          } else {
            count += mesh_bound(*s, grasp_step);
          }
        },
        primitive.shape);
  }
  return count;
}

double candidate_bound(const Problem& problem, const std::vector<std::size_t>& explicit_grasps,
                       const Discretization& discretization) {
  const robot::RobotModel& model = *problem.team.model;
  const double per_grasp = model.base_placement_work_bound(
      {discretization.base_distance_step, discretization.base_yaw_step});
  std::vector<double> grasps(problem.parts.size());
  for (std::size_t p = 0; p < problem.parts.size(); ++p) {
    grasps[p] = explicit_grasps[p] > 0 ? static_cast<double>(explicit_grasps[p])
                                       : grasp_count_bound(problem.parts[p].shape, model.gripper(),
                                                           discretization.grasp_step);
  }
  double candidates = 0;
  for (const Operation& operation : problem.operations) {
    for (const OperationInput& input : operation.inputs) {
      for (const PartPlacement& placement : problem.assembly(input.assembly).parts) {
        candidates += grasps[placement.part.index()] * per_grasp;
      }
    }
  }
  return candidates;
}

}  // namespace tenon::scene
