#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "tenon/core/error.h"
#include "tenon/core/random.h"
#include "tenon/geometry/collision.h"
#include "tenon/geometry/solid_mesh.h"

namespace tenon::geometry {
namespace {

// A cube of side `size` centred on the origin, triangles counter-clockwise seen from outside;
// `flip_inward` turns every triangle around (the surface of a cavity).
TriangleMesh cube(double size, bool flip_inward = false, int first_vertex = 0) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    const double h = 0.5 * size;
    mesh.vertices.emplace_back((i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? h : -h);
  }
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) {
    if (flip_inward) {
      mesh.triangles.emplace_back(first_vertex + f[0], first_vertex + f[2], first_vertex + f[1]);
    } else {
      mesh.triangles.emplace_back(first_vertex + f[0], first_vertex + f[1], first_vertex + f[2]);
    }
  }
  mesh.source = "cube";
  return mesh;
}

std::shared_ptr<const TriangleMesh> shared(TriangleMesh mesh) {
  return std::make_shared<const TriangleMesh>(std::move(mesh));
}

// The octahedron |x| + |y| + |z| <= r: a ray along +x from any point of the x axis runs through
// two of its vertices, where four triangles meet.
TriangleMesh octahedron(double r) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(r, 0, 0),  Vec3(-r, 0, 0), Vec3(0, r, 0),
                   Vec3(0, -r, 0), Vec3(0, 0, r),  Vec3(0, 0, -r)};
  for (const int x : {0, 1}) {
    for (const int y : {2, 3}) {
      for (const int z : {4, 5}) {
        // Counter-clockwise seen from outside when the octant's sign parity is even.
        const bool even = ((x == 1) + (y == 3) + (z == 5)) % 2 == 0;
        mesh.triangles.emplace_back(x, even ? y : z, even ? z : y);
      }
    }
  }
  mesh.source = "octahedron";
  return mesh;
}

// A cube wall of thickness (outer - inner) / 2 around a cubic cavity.
TriangleMesh hollow_cube(double outer, double inner) {
  TriangleMesh mesh = cube(outer);
  const TriangleMesh cavity = cube(inner, true, 8);
  mesh.vertices.insert(mesh.vertices.end(), cavity.vertices.begin(), cavity.vertices.end());
  mesh.triangles.insert(mesh.triangles.end(), cavity.triangles.begin(), cavity.triangles.end());
  return mesh;
}

TEST(SolidMesh, ClosedConsistentMeshesAreAccepted) {
  EXPECT_EQ(solid_mesh_problem(cube(1.0)), "");
  EXPECT_EQ(solid_mesh_problem(octahedron(1.0)), "");
  EXPECT_EQ(solid_mesh_problem(hollow_cube(1.0, 0.5)), "");
}

TEST(SolidMesh, OpenMeshIsRefusedNamingTheEdges) {
  TriangleMesh open = cube(1.0);
  open.triangles.pop_back();  // one triangle of the +x face missing: three edges left open
  const std::string problem = solid_mesh_problem(open);
  EXPECT_NE(problem.find("not closed"), std::string::npos) << problem;
  EXPECT_NE(problem.find("3 edges belong to one triangle only"), std::string::npos) << problem;
  EXPECT_NE(problem.find("(0.5, "), std::string::npos) << problem;
}

TEST(SolidMesh, FlippedTriangleIsRefusedAsInconsistentlyOriented) {
  TriangleMesh flipped = cube(1.0);
  std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
  const std::string problem = solid_mesh_problem(flipped);
  EXPECT_NE(problem.find("not consistently oriented"), std::string::npos) << problem;
  EXPECT_NE(problem.find("3 edges"), std::string::npos) << problem;
}

TEST(SolidMesh, EdgeOfThreeTrianglesIsRefused) {
  TriangleMesh fin = cube(1.0);
  fin.vertices.emplace_back(0.0, 0.0, 2.0);
  fin.triangles.emplace_back(4, 5, 8);  // a fin on the top edge from vertex 4 to 5
  const std::string problem = solid_mesh_problem(fin);
  // The fin's own two other edges are open; that is what is reported first.
  EXPECT_NE(problem.find("not closed"), std::string::npos) << problem;
  fin.triangles.emplace_back(5, 4, 8);  // closing the fin leaves the edge 4-5 with four triangles
  const std::string crowded = solid_mesh_problem(fin);
  EXPECT_NE(crowded.find("1 edge is shared by more than two triangles"), std::string::npos)
      << crowded;
}

TEST(SolidMesh, NonFiniteVertexIsRefused) {
  for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    TriangleMesh mesh = cube(1.0);
    mesh.vertices[5].y() = bad;
    const std::string problem = solid_mesh_problem(mesh);
    EXPECT_NE(problem.find("1 vertex is not finite"), std::string::npos) << problem;
  }
}

TEST(SolidMesh, BadCornersAreRefused) {
  TriangleMesh out_of_range = cube(1.0);
  out_of_range.triangles[0][2] = 8;
  EXPECT_NE(solid_mesh_problem(out_of_range).find("refers to vertex 8"), std::string::npos);
  TriangleMesh repeated = cube(1.0);
  repeated.triangles[0][2] = repeated.triangles[0][0];
  EXPECT_NE(solid_mesh_problem(repeated).find("repeats a corner"), std::string::npos);
  EXPECT_EQ(solid_mesh_problem(TriangleMesh{}), "it holds no triangles");
}

TEST(MeshInterior, RaysThroughVerticesAndEdgesCountOnce) {
  const MeshInterior octa(shared(octahedron(1.0)));
  EXPECT_TRUE(octa.contains(Vec3::Zero()));  // the ray leaves through the vertex (1, 0, 0)
  EXPECT_TRUE(octa.contains(Vec3(-0.9, 0, 0)));
  EXPECT_FALSE(octa.contains(Vec3(-1.0 - 1e-9, 0, 0)));  // both vertices ahead: even
  EXPECT_TRUE(octa.contains(Vec3(0, 0.5, 0)));           // through the edge from (1,0,0) to (0,1,0)
  EXPECT_FALSE(octa.contains(Vec3(0, 1.0 + 1e-9, 0)));
  // The cube's centre sees the diagonal of the +x face's two triangles.
  const MeshInterior box(shared(cube(1.0)));
  EXPECT_TRUE(box.contains(Vec3::Zero()));
  EXPECT_FALSE(box.contains(Vec3(-0.6, 0, 0)));
}

TEST(MeshInterior, AgreesWithTheSolidOnALatticeThroughItsEdges) {
  // Points on a lattice of 1/16: rays through the cube's face diagonals and edges and through the
  // octahedron's edges and vertices, the cases a naive parity count gets wrong.
  const MeshInterior box(shared(cube(1.0)));
  const MeshInterior octa(shared(octahedron(1.0)));
  int inside = 0, checked = 0;
  for (int i = -20; i <= 20; ++i) {
    for (int j = -20; j <= 20; ++j) {
      for (int k = -20; k <= 20; ++k) {
        const Vec3 p(i / 16.0, j / 16.0, k / 16.0);
        const double box_margin = 0.5 - p.cwiseAbs().maxCoeff();
        if (std::abs(box_margin) > 1e-12) {
          ASSERT_EQ(box.contains(p), box_margin > 0) << p.transpose();
          ++checked;
        }
        const double octa_margin = 1.0 - p.cwiseAbs().sum();
        if (std::abs(octa_margin) > 1e-12) {
          ASSERT_EQ(octa.contains(p), octa_margin > 0) << p.transpose();
          inside += octa_margin > 0;
        }
      }
    }
  }
  EXPECT_GT(checked, 60000);
  EXPECT_GT(inside, 1000);
}

TEST(MeshInterior, CavityIsOutside) {
  const MeshInterior wall(shared(hollow_cube(1.0, 0.6)));
  EXPECT_FALSE(wall.contains(Vec3::Zero()));
  EXPECT_TRUE(wall.contains(Vec3(0.4, 0, 0)));
  EXPECT_TRUE(wall.contains(Vec3(-0.4, 0.1, -0.2)));
  EXPECT_FALSE(wall.contains(Vec3(0.6, 0, 0)));
  EXPECT_EQ(wall.piece_points().size(), 2u);
}

TEST(MeshCollision, BoxWhollyInsideAClosedMeshCollides) {
  const CollisionShape mesh(Shape(shared(cube(1.0))));
  const CollisionShape probe(Box{Vec3(0.1, 0.1, 0.1)});
  EXPECT_TRUE(intersects(mesh, Pose::Identity(), probe, Pose::Identity()));
  EXPECT_TRUE(
      intersects(probe, make_pose(Vec3(0.2, -0.3, 0.1), rot_z(0.4)), mesh, Pose::Identity()));
  EXPECT_FALSE(intersects(mesh, Pose::Identity(), probe, make_pose(Vec3(0.7, 0, 0))));
}

TEST(MeshCollision, RobotBodyInsideAMeshObstacleCollides) {
  // A robot link (box and cylinder) parked inside a closed mesh box, away from its walls.
  const CollisionBody obstacle("crate", {{shared(cube(0.8)), make_pose(Vec3(1.0, 0, 0.4)), ""}});
  const CollisionBody link("arm_link", {{Box{Vec3(0.1, 0.05, 0.2)}, Pose::Identity(), "box"},
                                        {Cylinder{0.03, 0.1}, make_pose(Vec3(0, 0, 0.15)), "cyl"}});
  EXPECT_TRUE(intersects(obstacle, Pose::Identity(), link, make_pose(Vec3(1.0, 0.1, 0.35))));
  EXPECT_FALSE(intersects(obstacle, Pose::Identity(), link, make_pose(Vec3(0.0, 0.1, 0.35))));
}

TEST(MeshCollision, CylinderAndMeshInsideEachOtherCollide) {
  const CollisionShape mesh(Shape(shared(cube(1.0))));
  const CollisionShape small_mesh(Shape(shared(octahedron(0.1))));
  const CollisionShape rod(Cylinder{0.05, 0.3});
  const CollisionShape big_box(Box{Vec3(2, 2, 2)});
  EXPECT_TRUE(intersects(mesh, Pose::Identity(), rod, make_pose(Vec3(0.1, 0.1, 0))));
  EXPECT_TRUE(intersects(mesh, Pose::Identity(), small_mesh, make_pose(Vec3(0.2, 0, 0.2))));
  EXPECT_TRUE(intersects(small_mesh, make_pose(Vec3(0.2, 0, 0.2)), mesh, Pose::Identity()));
  EXPECT_TRUE(intersects(big_box, Pose::Identity(), mesh, make_pose(Vec3(0.1, 0, 0))));
  EXPECT_FALSE(intersects(mesh, Pose::Identity(), small_mesh, make_pose(Vec3(0.7, 0, 0))));
}

TEST(MeshCollision, BodyInTheCavityOfAHollowMeshIsFree) {
  const CollisionShape wall(Shape(shared(hollow_cube(1.0, 0.6))));
  const CollisionShape probe(Box{Vec3(0.1, 0.1, 0.1)});
  EXPECT_FALSE(intersects(wall, Pose::Identity(), probe, Pose::Identity()));
  EXPECT_TRUE(intersects(wall, Pose::Identity(), probe, make_pose(Vec3(0.4, 0, 0))));
}

TEST(MeshCollision, OpenOrNonFiniteMeshIsRefusedAsInvalidInput) {
  TriangleMesh open = cube(1.0);
  open.triangles.pop_back();
  TriangleMesh not_finite = cube(1.0);
  not_finite.vertices[0].x() = std::nan("");
  for (const TriangleMesh& mesh : {open, not_finite}) {
    try {
      const CollisionShape shape{Shape(shared(mesh))};
      ADD_FAILURE() << "expected the mesh to be refused";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInput);
      EXPECT_NE(std::string(e.what()).find("mesh 'cube' does not bound a solid"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace tenon::geometry
