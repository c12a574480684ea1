#pragma once

// Parts for the grasp-generation tests: a shape with the collision body made of it, and the
// gripper the grasps are made for.

#include <utility>
#include <vector>

#include "tenon/geometry/collision.h"
#include "tenon/robot/youbot.h"

namespace tenon::scene::testing {

inline const robot::GripperGeometry& youbot_gripper() {
  static const auto model = robot::make_youbot();
  return model->gripper();
}

struct TestPart {
  geometry::CompositeShape shape;
  geometry::CollisionBody body;
};

inline TestPart make_part(std::vector<geometry::Primitive> primitives) {
  TestPart part;
  part.shape.primitives = primitives;
  part.body = geometry::CollisionBody("part", std::move(primitives));
  return part;
}

}  // namespace tenon::scene::testing
