#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "tenon/scene/problem.h"

// Field-by-field equality of two problems, numbers bit for bit: everything a planner, a validator
// or a writer reads. Where entities were written (SourceLocation) and the source file are not
// compared.
namespace tenon::testing {

inline void expect_same_pose(const Pose& expected, const Pose& actual, const std::string& what) {
  EXPECT_TRUE(expected.matrix() == actual.matrix()) << what << ":\n"
                                                    << expected.matrix() << "\nvs\n"
                                                    << actual.matrix();
}

inline void expect_same_shape(const geometry::Shape& expected, const geometry::Shape& actual,
                              const std::string& what) {
  ASSERT_EQ(expected.index(), actual.index()) << what;
  if (const auto* box = std::get_if<geometry::Box>(&expected)) {
    EXPECT_TRUE(box->size == std::get<geometry::Box>(actual).size) << what;
  } else if (const auto* cylinder = std::get_if<geometry::Cylinder>(&expected)) {
    EXPECT_EQ(cylinder->radius, std::get<geometry::Cylinder>(actual).radius) << what;
    EXPECT_EQ(cylinder->length, std::get<geometry::Cylinder>(actual).length) << what;
  } else if (const auto* sphere = std::get_if<geometry::Sphere>(&expected)) {
    EXPECT_EQ(sphere->radius, std::get<geometry::Sphere>(actual).radius) << what;
  } else {
    using MeshPtr = std::shared_ptr<const geometry::TriangleMesh>;
    const geometry::TriangleMesh& a = *std::get<MeshPtr>(expected);
    const geometry::TriangleMesh& b = *std::get<MeshPtr>(actual);
    EXPECT_TRUE(a.vertices == b.vertices) << what;
    EXPECT_TRUE(a.triangles == b.triangles) << what;
  }
}

inline void expect_same_primitives(const std::vector<geometry::Primitive>& expected,
                                   const std::vector<geometry::Primitive>& actual,
                                   const std::string& owner) {
  ASSERT_EQ(expected.size(), actual.size()) << owner;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const std::string what = "shape " + std::to_string(i + 1) + " of " + owner;
    EXPECT_EQ(expected[i].name, actual[i].name) << what;
    expect_same_shape(expected[i].shape, actual[i].shape, what);
    expect_same_pose(expected[i].X_FS, actual[i].X_FS, "pose of " + what);
  }
}

inline void expect_same_team(const scene::Problem& expected, const scene::Problem& actual) {
  EXPECT_EQ(expected.team.model_name, actual.team.model_name);
  EXPECT_EQ(expected.team.count, actual.team.count);
  EXPECT_TRUE(expected.team.options == actual.team.options);
  ASSERT_NE(actual.team.model, nullptr);
  EXPECT_EQ(expected.team.model->gripper().max_opening, actual.team.model->gripper().max_opening);
  const auto a = expected.team.model->joint_limits();
  const auto b = actual.team.model->joint_limits();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t j = 0; j < a.size(); ++j) {
    EXPECT_EQ(a[j].lower, b[j].lower) << a[j].name;
    EXPECT_EQ(a[j].upper, b[j].upper) << a[j].name;
  }
}

inline void expect_same_parts(const scene::Problem& expected, const scene::Problem& actual) {
  ASSERT_EQ(expected.parts.size(), actual.parts.size());
  for (std::size_t p = 0; p < expected.parts.size(); ++p) {
    const scene::Part& a = expected.parts[p];
    const scene::Part& b = actual.parts[p];
    const std::string what = "part '" + a.name + "'";
    EXPECT_EQ(a.name, b.name);
    expect_same_primitives(a.shape.primitives, b.shape.primitives, what);
    EXPECT_TRUE(a.mesh_files == b.mesh_files) << what;
    ASSERT_EQ(a.grasps.size(), b.grasps.size()) << what;
    for (std::size_t g = 0; g < a.grasps.size(); ++g) {
      const std::string grasp = "grasp " + std::to_string(g) + " of " + what;
      expect_same_pose(a.grasps[g].X_PG, b.grasps[g].X_PG, grasp);
      EXPECT_EQ(a.grasps[g].width, b.grasps[g].width) << grasp;
      EXPECT_EQ(a.grasps[g].primitive, b.grasps[g].primitive) << grasp;
      EXPECT_EQ(a.grasps[g].explicit_grasp, b.grasps[g].explicit_grasp) << grasp;
    }
  }
}

inline void expect_same_obstacles(const scene::Problem& expected, const scene::Problem& actual) {
  ASSERT_EQ(expected.obstacles.size(), actual.obstacles.size());
  for (std::size_t o = 0; o < expected.obstacles.size(); ++o) {
    const scene::Obstacle& a = expected.obstacles[o];
    const scene::Obstacle& b = actual.obstacles[o];
    const std::string what = "obstacle '" + a.name + "'";
    EXPECT_EQ(a.name, b.name);
    expect_same_primitives(a.body.primitives(), b.body.primitives(), what);
    EXPECT_TRUE(a.mesh_files == b.mesh_files) << what;
    expect_same_pose(a.X_WB, b.X_WB, "pose of " + what);
  }
}

inline void expect_same_assemblies(const scene::Problem& expected, const scene::Problem& actual) {
  ASSERT_EQ(expected.assemblies.size(), actual.assemblies.size());
  for (std::size_t i = 0; i < expected.assemblies.size(); ++i) {
    const scene::Assembly& a = expected.assemblies[i];
    const scene::Assembly& b = actual.assemblies[i];
    const std::string what = "assembly '" + a.name + "'";
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.simple_part, b.simple_part) << what;
    EXPECT_EQ(a.producer, b.producer) << what;
    EXPECT_EQ(a.consumer, b.consumer) << what;
    ASSERT_EQ(a.parts.size(), b.parts.size()) << what;
    for (std::size_t k = 0; k < a.parts.size(); ++k) {
      EXPECT_EQ(a.parts[k].part, b.parts[k].part) << what;
      expect_same_pose(a.parts[k].X_AP, b.parts[k].X_AP, "part pose in " + what);
    }
  }
}

inline void expect_same_operations(const scene::Problem& expected, const scene::Problem& actual) {
  ASSERT_EQ(expected.operations.size(), actual.operations.size());
  for (std::size_t o = 0; o < expected.operations.size(); ++o) {
    const scene::Operation& a = expected.operations[o];
    const scene::Operation& b = actual.operations[o];
    const std::string what = "operation '" + a.name + "'";
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.output, b.output) << what;
    expect_same_pose(a.X_WO, b.X_WO, "pose of " + what);
    ASSERT_EQ(a.inputs.size(), b.inputs.size()) << what;
    for (std::size_t k = 0; k < a.inputs.size(); ++k) {
      EXPECT_EQ(a.inputs[k].assembly, b.inputs[k].assembly) << what;
      expect_same_pose(a.inputs[k].X_OI, b.inputs[k].X_OI, "input pose of " + what);
    }
  }
  ASSERT_EQ(expected.sequential_pairs.size(), actual.sequential_pairs.size());
  for (std::size_t i = 0; i < expected.sequential_pairs.size(); ++i) {
    EXPECT_EQ(expected.sequential_pairs[i].producer, actual.sequential_pairs[i].producer);
    EXPECT_EQ(expected.sequential_pairs[i].consumer, actual.sequential_pairs[i].consumer);
    EXPECT_EQ(expected.sequential_pairs[i].consumer_input,
              actual.sequential_pairs[i].consumer_input);
    EXPECT_EQ(expected.sequential_pairs[i].regrasp_cost, actual.sequential_pairs[i].regrasp_cost);
  }
}

inline void expect_same_problem(const scene::Problem& expected, const scene::Problem& actual) {
  EXPECT_EQ(expected.name, actual.name);
  EXPECT_EQ(expected.floor_height, actual.floor_height);
  EXPECT_EQ(expected.grasp_friction, actual.grasp_friction);
  EXPECT_EQ(expected.discretization.base_distance_step, actual.discretization.base_distance_step);
  EXPECT_EQ(expected.discretization.base_yaw_step, actual.discretization.base_yaw_step);
  EXPECT_EQ(expected.discretization.grasp_step, actual.discretization.grasp_step);
  EXPECT_EQ(expected.discretization.max_candidates, actual.discretization.max_candidates);
  expect_same_team(expected, actual);
  expect_same_parts(expected, actual);
  expect_same_obstacles(expected, actual);
  expect_same_assemblies(expected, actual);
  expect_same_operations(expected, actual);
}

}  // namespace tenon::testing
