#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/box_mesh.h"
#include "scene/test_parts.h"
#include "tenon/geometry/collision.h"
#include "tenon/robot/youbot.h"
#include "tenon/scene/grasps.h"
#include "tenon/scene/work_estimate.h"

namespace tenon::scene {
namespace {

using testing::make_part;
using testing::TestPart;
using testing::youbot_gripper;

using geometry::Box;
using geometry::CollisionBody;
using geometry::CompositeShape;
using geometry::Primitive;
using geometry::TriangleMesh;
using MeshPtr = std::shared_ptr<const TriangleMesh>;

using tenon::testing::box_mesh;

// A prism along z of the given length over the trapezoid with corners (+-bottom/2, 0) and
// (+-top/2, height): its two slanted sides lean toward each other.
MeshPtr trapezoid_prism(double bottom, double top, double height, double length) {
  auto mesh = std::make_shared<TriangleMesh>();
  const double h = 0.5 * length;
  const Vec3 corners[4] = {Vec3(-0.5 * bottom, 0, 0), Vec3(0.5 * bottom, 0, 0),
                           Vec3(0.5 * top, height, 0), Vec3(-0.5 * top, height, 0)};
  for (const double z : {-h, h}) {
    for (const Vec3& c : corners) mesh->vertices.emplace_back(c.x(), c.y(), z);
  }
  // Corners 0-3 at -z, 4-7 at +z, counter-clockwise seen from +z.
  mesh->triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}};
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    mesh->triangles.emplace_back(i, j, j + 4);
    mesh->triangles.emplace_back(i, j + 4, i + 4);
  }
  mesh->source = "trapezoid prism";
  return mesh;
}

// True if `grasps` holds one with the same closing and approach axes as `grasp`, its origin less
// than `distance` away, and the same width.
bool has_near(const std::vector<Grasp>& grasps, const Grasp& grasp, double distance) {
  for (const Grasp& other : grasps) {
    if (rotation_distance(other.X_PG, grasp.X_PG) < 1e-9 &&
        translation_distance(other.X_PG, grasp.X_PG) < distance &&
        std::abs(other.width - grasp.width) < 1e-9) {
      return true;
    }
  }
  return false;
}

void expect_same_within_step(const Vec3& size, const Pose& X_PS, double step) {
  SCOPED_TRACE("box " + std::to_string(size.x()) + " x " + std::to_string(size.y()) + " x " +
               std::to_string(size.z()) + ", step " + std::to_string(step));
  const TestPart box = make_part({{Box{size}, X_PS, "box"}});
  const TestPart mesh = make_part({{box_mesh(size), X_PS, "mesh"}});
  GraspGenerationOptions options;
  options.step = step;
  const auto from_box = generate_grasps(box.shape, box.body, youbot_gripper(), options);
  MeshGraspStats stats;
  const auto from_mesh = generate_grasps(mesh.shape, mesh.body, youbot_gripper(), options, &stats);
  ASSERT_FALSE(from_box.empty());
  EXPECT_EQ(stats.kept, from_mesh.size());
  for (const Grasp& grasp : from_box) EXPECT_TRUE(has_near(from_mesh, grasp, step));
  for (const Grasp& grasp : from_mesh) EXPECT_TRUE(has_near(from_box, grasp, step));
  // As many grasps as the box gets, within what the two grids along a face can differ by.
  EXPECT_NEAR(static_cast<double>(from_mesh.size()), static_cast<double>(from_box.size()),
              0.25 * static_cast<double>(from_box.size()) + 8);
}

TEST(MeshGrasps, BoxAsTwelveTrianglesGetsTheBoxGraspsWithinTheStep) {
  expect_same_within_step(Vec3(0.24, 0.018, 0.22), Pose::Identity(), 0.02);   // the chair back
  expect_same_within_step(Vec3(0.012, 0.018, 0.16), Pose::Identity(), 0.02);  // a leg
  expect_same_within_step(Vec3(0.24, 0.182, 0.012), Pose::Identity(), 0.01);  // the seat
  expect_same_within_step(Vec3(0.1, 0.015, 0.05),
                          make_pose(Vec3(0.1, -0.2, 0.05), rot_rpy(0.3, -0.2, 1.1)), 0.01);
}

TEST(MeshGrasps, GraspsAreOpenedClearAndClosedOnTheSurface) {
  const TestPart part = make_part({{box_mesh(Vec3(0.1, 0.015, 0.05)), Pose::Identity(), "m"}});
  const GraspGenerationOptions options;
  const auto& gripper = youbot_gripper();
  const auto grasps = generate_grasps(part.shape, part.body, gripper, options);
  ASSERT_FALSE(grasps.empty());
  for (const Grasp& grasp : grasps) {
    EXPECT_NEAR(grasp.width, 0.015, 1e-9);
    EXPECT_EQ(grasp.primitive, 0);
    EXPECT_FALSE(grasp.explicit_grasp);
    // What an explicit grasp at this pose measures: the same width, nothing in the way.
    const GraspMeasurement measured = measure_grasp(grasp.X_PG, part.body, gripper, options);
    EXPECT_EQ(measured.problem, "");
    EXPECT_NEAR(measured.width, grasp.width, 1e-5);
  }
}

TEST(MeshGrasps, FrictionDecidesWhetherLeaningFacesCanBeGrasped) {
  // Sides leaning 0.1 rad each toward the other: their normals are 0.2 rad from opposed.
  const double lean = 0.1, height = 0.05;
  const double bottom = 0.018, top = bottom - 2 * height * std::tan(lean);
  // Lying with its trapezoid in the x-y plane; the fingers close across x.
  const TestPart part =
      make_part({{trapezoid_prism(bottom, top, height, 0.12), Pose::Identity(), "wedge"}});
  for (const double friction : {std::tan(0.2) * 0.98, std::tan(0.2) * 1.02}) {
    GraspGenerationOptions options;
    options.friction = friction;
    MeshGraspStats stats;
    const auto grasps = generate_grasps(part.shape, part.body, youbot_gripper(), options, &stats);
    bool across_the_sides = false;
    for (const Grasp& grasp : grasps) {
      across_the_sides |= std::abs(grasp.X_PG.linear().col(1).y()) < 0.5 &&
                          std::abs(grasp.X_PG.linear().col(1).z()) < 0.5;
    }
    EXPECT_EQ(across_the_sides, friction > std::tan(0.2)) << friction;
    EXPECT_GT(stats.not_opposed, 0u);
  }
}

TEST(MeshGrasps, NoTwoGraspsAreTheSamePoseWithinTheStep) {
  const double step = 0.01;
  const TestPart part = make_part({{box_mesh(Vec3(0.2, 0.015, 0.12)), Pose::Identity(), "m"}});
  GraspGenerationOptions options;
  options.step = step;
  MeshGraspStats stats;
  const auto grasps = generate_grasps(part.shape, part.body, youbot_gripper(), options, &stats);
  EXPECT_GT(stats.duplicates, 0u);
  for (std::size_t a = 0; a < grasps.size(); ++a) {
    for (std::size_t b = a + 1; b < grasps.size(); ++b) {
      const bool same_rotation = rotation_distance(grasps[a].X_PG, grasps[b].X_PG) < 1e-9;
      EXPECT_FALSE(same_rotation &&
                   translation_distance(grasps[a].X_PG, grasps[b].X_PG) < step - 1e-9)
          << a << " " << b;
    }
  }
}

TEST(MeshGrasps, SameInputGivesTheSameGraspsInTheSameOrder) {
  const TestPart part =
      make_part({{trapezoid_prism(0.02, 0.016, 0.03, 0.1), Pose::Identity(), "m"}});
  const auto first = generate_grasps(part.shape, part.body, youbot_gripper(), {});
  const auto second = generate_grasps(part.shape, part.body, youbot_gripper(), {});
  ASSERT_EQ(first.size(), second.size());
  ASSERT_FALSE(first.empty());
  for (std::size_t g = 0; g < first.size(); ++g) {
    EXPECT_TRUE(first[g].X_PG.isApprox(second[g].X_PG, 0.0)) << g;
  }
}

TEST(MeshGrasps, APartMixingAMeshAndABoxIsGraspedOnBoth) {
  // A bar (mesh) standing on a plate (box): the plate blocks the bar's lower grasps.
  const TestPart part =
      make_part({{box_mesh(Vec3(0.012, 0.018, 0.2)), make_pose(Vec3(0, 0, 0.106)), "bar"},
                 {Box{Vec3(0.1, 0.1, 0.012)}, Pose::Identity(), "plate"}});
  MeshGraspStats stats;
  const auto grasps = generate_grasps(part.shape, part.body, youbot_gripper(), {}, &stats);
  int on_bar = 0, on_plate = 0;
  for (const Grasp& grasp : grasps) (grasp.primitive == 0 ? on_bar : on_plate) += 1;
  EXPECT_GT(on_bar, 0);
  EXPECT_GT(on_plate, 0);
  EXPECT_GT(stats.fingers_collide + stats.palm_collides, 0u);
}

TEST(MeshGrasps, TheWorkEstimateCoversThem) {
  const TestPart part = make_part({{box_mesh(Vec3(0.2, 0.015, 0.12)), Pose::Identity(), "m"}});
  for (const double step : {0.05, 0.02, 0.007}) {
    GraspGenerationOptions options;
    options.step = step;
    const auto grasps = generate_grasps(part.shape, part.body, youbot_gripper(), options);
    EXPECT_LE(static_cast<double>(grasps.size()),
              grasp_count_bound(part.shape, youbot_gripper(), step));
  }
}

TEST(MeshGrasps, BadOptionsAreRefused) {
  const TestPart part = make_part({{box_mesh(Vec3(0.2, 0.015, 0.12)), Pose::Identity(), "m"}});
  for (const double friction : {0.0, -1.0, std::nan("")}) {
    GraspGenerationOptions options;
    options.friction = friction;
    EXPECT_THROW(generate_grasps(part.shape, part.body, youbot_gripper(), options), Error);
  }
}

}  // namespace
}  // namespace tenon::scene
