#include "tenon/scene/scene_check.h"

#include <cstdio>

#include "tenon/geometry/collision.h"

namespace tenon::scene {
namespace {

std::string part_text(const Problem& problem, PartId part) {
  return "part '" + problem.part(part).name + "'";
}

// Penetrations of one operation, in the order: obstacles, floor, other parts.
class OperationCheck {
 public:
  OperationCheck(const Problem& problem, OperationId operation, std::vector<ScenePenetration>& out)
      : problem_(problem),
        operation_(problem.operation(operation)),
        parts_(operation_parts(problem, operation)),
        out_(out) {}

  void run() const {
    const geometry::CollisionShape floor =
        geometry::CollisionShape::half_space_below(problem_.floor_height);
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      const PlacedPart& placed = parts_[i];
      const geometry::CollisionBody& body = problem_.part(placed.part).body;
      for (const Obstacle& obstacle : problem_.obstacles) {
        report(placed.part, "obstacle '" + obstacle.name + "'",
               geometry::penetration_depth(body, placed.X_WP, obstacle.body, obstacle.X_WB));
      }
      report(placed.part, "the floor",
             geometry::penetration_depth(body, placed.X_WP, floor, Pose::Identity()));
      for (std::size_t j = i + 1; j < parts_.size(); ++j) {
        const PlacedPart& other = parts_[j];
        report(placed.part, part_text(problem_, other.part),
               geometry::penetration_depth(body, placed.X_WP, problem_.part(other.part).body,
                                           other.X_WP));
      }
    }
  }

 private:
  void report(PartId part, const std::string& other, double depth) const {
    if (depth <= kPenetrationTolerance) return;
    out_.push_back({.operation = operation_.name,
                    .body_a = part_text(problem_, part),
                    .body_b = other,
                    .depth = depth,
                    .where = operation_.where});
  }

  const Problem& problem_;
  const Operation& operation_;
  const std::vector<PlacedPart> parts_;
  std::vector<ScenePenetration>& out_;
};

}  // namespace

std::string ScenePenetration::message() const {
  char depth_text[32];
  std::snprintf(depth_text, sizeof depth_text, "%.4g mm", depth * 1e3);
  return "operation '" + operation + "': " + body_a + " penetrates " + body_b + " by about " +
         depth_text + "; bodies may touch but not interpenetrate by more than " +
         std::to_string(static_cast<int>(kPenetrationTolerance * 1e3)) +
         " mm, so this scene cannot exist (check the poses of the operation, its inputs and the "
         "obstacles)";
}

std::vector<ScenePenetration> scene_penetrations(const Problem& problem) {
  std::vector<ScenePenetration> found;
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    OperationCheck(problem, OperationId(o), found).run();
  }
  return found;
}

void check_scene(const Problem& problem) {
  const std::vector<ScenePenetration> found = scene_penetrations(problem);
  if (!found.empty()) throw InputError(found.front().where, found.front().message());
}

}  // namespace tenon::scene
