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

// The error load_mesh throws for `file`, or an empty string (and a failure) when it loads.
std::string refusal(const std::string& file, double scale = 1.0) {
  try {
    (void)load_mesh(kData + file, scale);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput) << e.what();
    const std::string message = e.what();
    EXPECT_NE(message.find(file), std::string::npos) << message;
    return message;
  }
  ADD_FAILURE() << file << " was loaded";
  return {};
}

TEST(LoadMesh, StlFacesShareTheirEdgesSoTheCubeIsASolid) {
  // STL stores every corner once per facet; welded by position, the 12 facets close up.
  const auto mesh = load_mesh(kData + "block_15mm.stl", 0.001);
  EXPECT_EQ(mesh->vertices.size(), 8u);
  const CollisionShape cube{Shape(mesh)};
  const CollisionShape probe(Box{Vec3::Constant(0.004)});
  EXPECT_TRUE(intersects(cube, Pose::Identity(), probe, make_pose(Vec3(0.001, 0, -0.002))));
}

TEST(LoadMesh, OpenMeshIsRefusedNamingTheFileAndTheDefect) {
  const std::string message = refusal("open_box.obj");
  EXPECT_NE(message.find("not closed: 4 edges belong to one triangle only"), std::string::npos)
      << message;
}

TEST(LoadMesh, NonFiniteVertexIsRefused) {
  const std::string message = refusal("nan_vertex.obj");
  EXPECT_NE(message.find("1 vertex is not finite"), std::string::npos) << message;
  // A finite file scaled past the range of a double is refused the same way.
  const std::string scaled = refusal("block_15mm.stl", 1e308);
  EXPECT_NE(scaled.find("8 vertices are not finite"), std::string::npos) << scaled;
}

TEST(LoadMesh, NonPositiveScaleIsRefused) {
  EXPECT_THROW((void)load_mesh(kData + "block_15mm.stl", 0.0), Error);
  EXPECT_THROW((void)load_mesh(kData + "block_15mm.stl", -1.0), Error);
}

}  // namespace
}  // namespace tenon::geometry
