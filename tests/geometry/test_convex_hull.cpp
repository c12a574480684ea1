// The convex hull against brute force: every input point inside or on it, every hull vertex an
// input point, every extreme point of the input a hull vertex, the hull closed, outward and convex.
#include <gtest/gtest.h>

#include <map>
#include <utility>

#include "tenon/core/error.h"
#include "tenon/core/random.h"
#include "tenon/geometry/collision.h"
#include "tenon/geometry/convex_hull.h"
#include "tenon/geometry/mesh.h"

namespace tenon::geometry {
namespace {

TriangleMesh points(std::vector<Vec3> vertices, std::string name = "points") {
  TriangleMesh mesh;
  mesh.vertices = std::move(vertices);
  mesh.source = std::move(name);
  return mesh;
}

double signed_volume(const TriangleMesh& mesh) {
  double volume = 0;
  for (const auto& t : mesh.triangles) {
    volume += mesh.vertices[static_cast<std::size_t>(t[0])].dot(
        mesh.vertices[static_cast<std::size_t>(t[1])].cross(
            mesh.vertices[static_cast<std::size_t>(t[2])]));
  }
  return volume / 6;
}

// Every property the hull must have, checked by brute force over the input.
void expect_hull_of(const TriangleMesh& hull, const TriangleMesh& input) {
  Aabb box;
  for (const Vec3& v : input.vertices) box.extend(v);
  const double tolerance = 1e-9 * (box.max - box.min).norm();
  // Every hull vertex is an input vertex, exactly.
  for (const Vec3& v : hull.vertices) {
    EXPECT_NE(std::find(input.vertices.begin(), input.vertices.end(), v), input.vertices.end())
        << v.transpose();
  }
  // Closed and consistently oriented: each directed edge once, and its reverse once.
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : hull.triangles) {
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : edges) {
    EXPECT_EQ(count, 1) << edge.first << "-" << edge.second;
    EXPECT_EQ(edges.count({edge.second, edge.first}), 1u) << edge.first << "-" << edge.second;
  }
  EXPECT_GT(signed_volume(hull), 0.0);  // outward
  // Convex and containing: every input point on or inside every face plane; no face degenerate.
  for (const auto& t : hull.triangles) {
    const Vec3& a = hull.vertices[static_cast<std::size_t>(t[0])];
    const Vec3 n = (hull.vertices[static_cast<std::size_t>(t[1])] - a)
                       .cross(hull.vertices[static_cast<std::size_t>(t[2])] - a);
    ASSERT_GT(n.norm(), 1e-12 * (box.max - box.min).squaredNorm());
    const Vec3 unit = n.normalized();
    int outside = 0;
    for (const Vec3& p : input.vertices) outside += unit.dot(p - a) > tolerance;
    EXPECT_EQ(outside, 0);
  }
  // Extreme in a random direction means a hull vertex: the hull reaches as far as the input.
  Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const Vec3 u = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    double input_reach = -1e300, hull_reach = -1e300;
    for (const Vec3& p : input.vertices) input_reach = std::max(input_reach, u.dot(p));
    for (const Vec3& p : hull.vertices) hull_reach = std::max(hull_reach, u.dot(p));
    EXPECT_EQ(hull_reach, input_reach);
  }
}

TEST(ConvexHull, RandomPointsInABox) {
  Rng rng(1);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 500; ++i) {
    cloud.emplace_back(rng.uniform(-0.2, 0.3), rng.uniform(0, 0.1), rng.uniform(-1, 1));
  }
  const TriangleMesh input = points(cloud);
  const auto hull = convex_hull(input);
  expect_hull_of(*hull, input);
  EXPECT_LT(hull->vertices.size(), cloud.size());
}

TEST(ConvexHull, PointsOnASphereAreAllVertices) {
  Rng rng(2);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 300; ++i) {
    cloud.push_back(0.05 *
                    Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized());
  }
  const TriangleMesh input = points(cloud);
  const auto hull = convex_hull(input);
  expect_hull_of(*hull, input);
  EXPECT_EQ(hull->vertices.size(), cloud.size());
  EXPECT_EQ(hull->triangles.size(), 2 * cloud.size() - 4);  // Euler, all simplicial
}

// A grid puts many points on each face, its edges and inside: the hull is the cube of 8 corners.
TEST(ConvexHull, GridCubeIsItsEightCorners) {
  std::vector<Vec3> grid;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j) {
      for (int k = 0; k <= 4; ++k) grid.emplace_back(0.25 * i, 0.25 * j, 0.25 * k);
    }
  }
  const TriangleMesh input = points(grid);
  const auto hull = convex_hull(input);
  expect_hull_of(*hull, input);
  EXPECT_EQ(hull->vertices.size(), 8u);
  EXPECT_EQ(hull->triangles.size(), 12u);
  EXPECT_NEAR(signed_volume(*hull), 1.0, 1e-12);
  // Solid to the collision layer, and the same solid as the unit box.
  const CollisionShape solid(hull);
  const CollisionShape box(Box{Vec3(1, 1, 1)});
  const CollisionShape probe(Sphere{0.05});
  Rng rng(4);
  for (int i = 0; i < 300; ++i) {
    const Vec3 p(rng.uniform(-0.3, 1.3), rng.uniform(-0.3, 1.3), rng.uniform(-0.3, 1.3));
    const Vec3 q = p - Vec3::Constant(0.5);
    const double gap = (q - q.cwiseMax(Vec3::Constant(-0.5)).cwiseMin(Vec3::Constant(0.5))).norm();
    if (std::abs(gap - 0.05) < 1e-6) continue;
    EXPECT_EQ(intersects(solid, Pose::Identity(), probe, make_pose(p)),
              intersects(box, make_pose(Vec3::Constant(0.5)), probe, make_pose(p)))
        << p.transpose();
  }
}

// A non-convex mesh of the shipped chair (the back panel with its hole): the hull fills the hole.
TEST(ConvexHull, OfAChairMeshFillsItsHole) {
  const auto back =
      load_mesh(std::string(TENON_SOURCE_DIR) + "/examples/meshes/back_with_hole.stl", 0.001);
  const auto hull = convex_hull(*back);
  expect_hull_of(*hull, *back);
  EXPECT_GT(signed_volume(*hull), signed_volume(*back));
  const Aabb box = local_aabb(back);
  const Vec3 centre = 0.5 * (box.min + box.max);
  const CollisionShape exact(back), solid(hull), pin(Sphere{0.002});
  // The hole is at the panel's centre: the pin there misses the panel and hits its hull.
  EXPECT_FALSE(intersects(exact, Pose::Identity(), pin, make_pose(centre)));
  EXPECT_TRUE(intersects(solid, Pose::Identity(), pin, make_pose(centre)));
}

TEST(ConvexHull, FlatOrTooFewPointsAreRefused) {
  const TriangleMesh flat = points(
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(0.5, 0.2, 0)}, "flat.stl");
  try {
    (void)convex_hull(flat);
    ADD_FAILURE() << "a flat mesh got a hull";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find("mesh 'flat.stl'"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)convex_hull(points({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)})), Error);
}

}  // namespace
}  // namespace tenon::geometry
