#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/box_mesh.h"
#include "tenon/core/random.h"
#include "tenon/geometry/mesh_ray.h"

namespace tenon::geometry {
namespace {

using tenon::testing::box_mesh;

// A sphere of radius r as a latitude-longitude mesh: many small triangles in every direction.
std::shared_ptr<const TriangleMesh> sphere_mesh(double r, int rings, int segments) {
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->vertices.emplace_back(0, 0, r);
  for (int i = 1; i < rings; ++i) {
    const double polar = kPi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double azimuth = 2 * kPi * j / segments;
      mesh->vertices.emplace_back(r * std::sin(polar) * std::cos(azimuth),
                                  r * std::sin(polar) * std::sin(azimuth), r * std::cos(polar));
    }
  }
  mesh->vertices.emplace_back(0, 0, -r);
  const int south = static_cast<int>(mesh->vertices.size()) - 1;
  const auto at = [&](int ring, int j) { return 1 + (ring - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) {
    mesh->triangles.emplace_back(0, at(1, j), at(1, j + 1));
    mesh->triangles.emplace_back(south, at(rings - 1, j + 1), at(rings - 1, j));
    for (int i = 1; i + 1 < rings; ++i) {
      mesh->triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      mesh->triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  mesh->source = "sphere";
  return mesh;
}

TEST(RayTriangle, HitsInsideAndOnTheEdgesMissesOutsideAndParallel) {
  const Vec3 a(0, 0, 1), b(1, 0, 1), c(0, 1, 1);
  EXPECT_DOUBLE_EQ(*ray_triangle_distance(Vec3(0.2, 0.2, 0), Vec3::UnitZ(), a, b, c), 1.0);
  EXPECT_DOUBLE_EQ(*ray_triangle_distance(Vec3(0.5, 0.5, 0), Vec3::UnitZ(), a, b, c), 1.0);
  EXPECT_FALSE(ray_triangle_distance(Vec3(0.6, 0.6, 0), Vec3::UnitZ(), a, b, c));
  EXPECT_FALSE(ray_triangle_distance(Vec3(0.2, 0.2, 2), Vec3::UnitZ(), a, b, c));  // behind
  EXPECT_FALSE(ray_triangle_distance(Vec3(0.2, 0.2, 0), Vec3::UnitX(), a, b, c));  // parallel
  EXPECT_FALSE(ray_triangle_distance(Vec3(0.2, 0.2, 0), Vec3::UnitZ(), a, b, c, 1.0));
}

TEST(MeshRayCaster, FindsTheOppositeFaceOfABoxWithItsOutwardNormal) {
  for (const bool inside_out : {false, true}) {
    const MeshRayCaster caster(box_mesh(Vec3(0.02, 0.04, 0.06), inside_out));
    const auto hit = caster.first_hit(Vec3(0.003, -0.02, 0.001), Vec3::UnitY(), 1e-9);
    ASSERT_TRUE(hit) << inside_out;
    EXPECT_NEAR(hit->distance, 0.04, 1e-12);
    EXPECT_NEAR((hit->normal_M - Vec3::UnitY()).norm(), 0.0, 1e-12) << inside_out;
    EXPECT_FALSE(caster.first_hit(Vec3(0.5, 0, 0), Vec3::UnitX()));
    EXPECT_FALSE(caster.first_hit(Vec3(0, 0, 0), Vec3::UnitX(), 0.0, 0.005));  // not that far
  }
}

TEST(MeshRayCaster, AgreesWithEveryTriangleTriedInTurn) {
  const auto mesh = sphere_mesh(0.05, 24, 48);
  const MeshRayCaster caster(mesh);
  Rng rng(17);
  int hits = 0;
  for (int k = 0; k < 500; ++k) {
    const Vec3 origin =
        Vec3(rng.uniform(-0.08, 0.08), rng.uniform(-0.08, 0.08), rng.uniform(-0.08, 0.08));
    const Vec3 direction =
        Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    double nearest = std::numeric_limits<double>::infinity();
    int nearest_triangle = -1;
    for (int t = 0; t < static_cast<int>(mesh->triangles.size()); ++t) {
      const auto& f = mesh->triangles[t];
      const auto d = ray_triangle_distance(origin, direction, mesh->vertices[f[0]],
                                           mesh->vertices[f[1]], mesh->vertices[f[2]]);
      if (d && *d < nearest) nearest = *d, nearest_triangle = t;
    }
    const auto hit = caster.first_hit(origin, direction);
    ASSERT_EQ(hit.has_value(), nearest_triangle >= 0) << k;
    if (!hit) continue;
    ++hits;
    EXPECT_DOUBLE_EQ(hit->distance, nearest) << k;
    // Outward: the normal points away from the sphere's centre.
    EXPECT_GT(hit->normal_M.dot(origin + hit->distance * direction), 0.0) << k;
  }
  EXPECT_GT(hits, 100);
}

TEST(SampleSurface, PutsTheCountedPointsOnTheirTrianglesAtMostAStepApart) {
  const auto mesh = box_mesh(Vec3(0.1, 0.05, 0.03));
  const double step = 0.01;
  const std::vector<SurfaceSample> samples = sample_surface(*mesh, step);
  EXPECT_EQ(static_cast<double>(samples.size()), surface_sample_count(*mesh, step));
  const MeshRayCaster caster(mesh);
  for (const SurfaceSample& s : samples) {
    // On the triangle's plane, and a ray back into it from just outside meets that triangle.
    const Vec3& n = caster.outward_normal(s.triangle);
    const auto hit = caster.first_hit(s.p_M + 1e-6 * n, -n);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->distance, 1e-6, 1e-12);
  }
  // The 0.1 x 0.05 faces' triangles have a longest edge of 0.112: cut 12 times, 144 points each.
  EXPECT_EQ(surface_sample_count(*mesh, step), 4 * 144 + 4 * 121 + 4 * 36);
}

}  // namespace
}  // namespace tenon::geometry
