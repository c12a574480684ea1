#include <gtest/gtest.h>

#include <string>

#include "tenon/core/error.h"
#include "tenon/geometry/collision.h"
#include "tenon/geometry/mesh.h"

namespace tenon::geometry {
namespace {

const std::string kData = std::string(TENON_SOURCE_DIR) + "/tests/data/";

TEST(LoadMesh, StlCubeInMillimetresScalesToMetres) {
  const auto mesh = load_mesh(kData + "block_15mm.stl", 0.001);
  ASSERT_NE(mesh, nullptr);
  EXPECT_EQ(mesh->triangles.size(), 12u);
  EXPECT_EQ(mesh->source, kData + "block_15mm.stl");
  const Aabb box = local_aabb(Shape(mesh));
  EXPECT_TRUE(box.min.isApprox(Vec3::Constant(-0.0075), 1e-12));
  EXPECT_TRUE(box.max.isApprox(Vec3::Constant(0.0075), 1e-12));
  for (const Eigen::Vector3i& triangle : mesh->triangles) {
    for (int corner = 0; corner < 3; ++corner) {
      EXPECT_GE(triangle[corner], 0);
      EXPECT_LT(triangle[corner], static_cast<int>(mesh->vertices.size()));
    }
  }
}

TEST(LoadMesh, LoadedMeshCollidesLikeTheSolidItDescribes) {
  const CollisionShape cube(Shape(load_mesh(kData + "block_15mm.stl", 0.001)));
  const CollisionShape probe(Box{Vec3::Constant(0.004)});
  EXPECT_TRUE(intersects(cube, Pose::Identity(), probe, make_pose(Vec3(0.008, 0, 0))));
  EXPECT_FALSE(intersects(cube, Pose::Identity(), probe, make_pose(Vec3(0.0105, 0, 0))));
}

TEST(LoadMesh, ObjQuadFacesAreTriangulated) {
  const auto mesh = load_mesh(kData + "pyramid.obj");
  EXPECT_EQ(mesh->triangles.size(), 6u);  // 4 sides + the quad base split in two
  const Aabb box = local_aabb(Shape(mesh));
  EXPECT_NEAR(box.max.z(), 0.01, 1e-7);  // assimp stores single precision
  EXPECT_NEAR(box.min.x(), -0.01, 1e-7);
}

TEST(LoadMesh, MissingFileNamesTheFile) {
  try {
    (void)load_mesh(kData + "no_such_mesh.stl");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("no_such_mesh.stl"), std::string::npos) << message;
    EXPECT_NE(message.find("no such file"), std::string::npos) << message;
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
  }
}

TEST(LoadMesh, FileWithoutTrianglesIsRefused) {
  try {
    (void)load_mesh(kData + "not_a_mesh.stl");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("not_a_mesh.stl"), std::string::npos) << message;
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
  }
}

TEST(LoadMesh, NonPositiveScaleIsRefused) {
  EXPECT_THROW((void)load_mesh(kData + "block_15mm.stl", 0.0), Error);
  EXPECT_THROW((void)load_mesh(kData + "block_15mm.stl", -1.0), Error);
}

}  // namespace
}  // namespace tenon::geometry
