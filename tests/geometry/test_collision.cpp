#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/core/random.h"
#include "tenon/geometry/collision.h"

namespace tenon::geometry {
namespace {

std::shared_ptr<const TriangleMesh> unit_cube_mesh() {
  auto mesh = std::make_shared<TriangleMesh>();
  for (int i = 0; i < 8; ++i) {
    mesh->vertices.emplace_back((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
  }
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) mesh->triangles.emplace_back(f[0], f[1], f[2]);
  mesh->source = "unit cube";
  return mesh;
}

TEST(Collision, BoxesOverlapExactlyWhenTheirSeparationIsBelowTheSumOfHalfSizes) {
  const CollisionShape a(Box{Vec3(0.2, 0.2, 0.2)});
  const CollisionShape b(Box{Vec3(0.1, 0.1, 0.1)});
  EXPECT_TRUE(intersects(a, make_pose(Vec3(0, 0, 0)), b, make_pose(Vec3(0.149, 0, 0))));
  EXPECT_FALSE(intersects(a, make_pose(Vec3(0, 0, 0)), b, make_pose(Vec3(0.151, 0, 0))));
  // Rotating the small box by 45 degrees brings its corner 0.0707 m out: contact at 0.17.
  const Pose rotated = make_pose(Vec3(0.165, 0, 0), rot_z(kPi / 4));
  EXPECT_TRUE(intersects(a, Pose::Identity(), b, rotated));
  const Pose farther = make_pose(Vec3(0.175, 0, 0), rot_z(kPi / 4));
  EXPECT_FALSE(intersects(a, Pose::Identity(), b, farther));
}

TEST(Collision, CylinderAgainstBoxUsesTheRoundSide) {
  const CollisionShape cylinder(Cylinder{0.05, 0.2});
  const CollisionShape box(Box{Vec3(0.1, 0.1, 0.1)});
  // Box corner towards the cylinder axis at 45 degrees: the square corner would touch, the round
  // side does not.
  const double d = 0.05 / std::sqrt(2.0) + 0.05 + 0.01;
  EXPECT_FALSE(intersects(cylinder, Pose::Identity(), box, make_pose(Vec3(d, d, 0))));
  EXPECT_TRUE(intersects(cylinder, Pose::Identity(), box, make_pose(Vec3(0.095, 0, 0))));
}

TEST(Collision, FloorHalfSpaceCatchesShapesBelowItsHeight) {
  const CollisionShape floor = CollisionShape::half_space_below(0.0);
  const CollisionShape box(Box{Vec3(0.1, 0.1, 0.1)});
  EXPECT_TRUE(intersects(box, make_pose(Vec3(0, 0, 0.049)), floor, Pose::Identity()));
  EXPECT_FALSE(intersects(box, make_pose(Vec3(3, -2, 0.051)), floor, Pose::Identity()));
  const CollisionBody body("block", {{Box{Vec3(0.1, 0.1, 0.1)}, make_pose(Vec3(0, 0, 0.2)), ""}});
  EXPECT_FALSE(intersects(body, make_pose(Vec3(0, 0, 0)), floor, Pose::Identity()));
  EXPECT_TRUE(intersects(body, make_pose(Vec3(0, 0, -0.16)), floor, Pose::Identity()));
}

// A box of 5 to 60 cm a side, the sizes of a robot's links.
Vec3 random_box_size(Rng& rng) {
  return Vec3(rng.uniform(0.05, 0.6), rng.uniform(0.05, 0.6), rng.uniform(0.05, 0.6));
}

// FCL alone, primitive by primitive: the shape-level query has none of the bodies' shortcuts.
bool fcl_on_some_primitive_pair(const CollisionBody& a, const Pose& X_WA, const CollisionBody& b,
                                const Pose& X_WB) {
  for (std::size_t i = 0; i < a.shapes().size(); ++i) {
    for (std::size_t j = 0; j < b.shapes().size(); ++j) {
      if (intersects(a.shapes()[i], X_WA * a.primitives()[i].X_FS, b.shapes()[j],
                     X_WB * b.primitives()[j].X_FS)) {
        return true;
      }
    }
  }
  return false;
}

// Bodies of boxes skip FCL for box pairs that a separating axis proves apart, with or without the
// bodies' own boxes first. Against FCL on every primitive pair (the shape-level query has no such
// shortcut), on random poses, many of them near contact and some with aligned edges, where a
// rounding slip would show; one body in ten has more primitives than are posed at once.
TEST(Collision, BoxBodiesAgreeWithFclOnEveryPrimitivePair) {
  Rng rng(21);
  const auto random_box = [&] { return Box{random_box_size(rng)}; };
  const auto random_rotation = [&](bool aligned) {
    if (aligned) return rot_z(kPi / 2 * static_cast<double>(rng.below(4)));
    return rot_rpy(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
  };
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const bool aligned = rng.below(4) == 0;
    std::vector<Primitive> parts_a, parts_b;
    const int count = trial % 10 == 0 ? 10 : 3;
    for (int i = 0; i < count; ++i) {
      parts_a.push_back({random_box(),
                         make_pose(Vec3(rng.uniform(-0.3, 0.3), 0, 0), random_rotation(aligned)),
                         "box"});
      parts_b.push_back({random_box(),
                         make_pose(Vec3(0, rng.uniform(-0.3, 0.3), 0), random_rotation(aligned)),
                         "box"});
    }
    const CollisionBody a("a", parts_a), b("b", parts_b);
    const double reach = rng.uniform(0.0, 1.6);
    const double heading = rng.uniform(-kPi, kPi);
    const Pose X_WA = make_pose(Vec3::Zero(), random_rotation(aligned));
    const Pose X_WB = make_pose(
        Vec3(reach * std::cos(heading), reach * std::sin(heading), rng.uniform(-0.3, 0.3)),
        random_rotation(aligned));
    const bool any_pair = fcl_on_some_primitive_pair(a, X_WA, b, X_WB);
    ASSERT_EQ(intersects(a, X_WA, b, X_WB), any_pair) << "trial " << trial;
    ASSERT_EQ(primitives_intersect(a, X_WA, b, X_WB), any_pair) << "trial " << trial;
    (any_pair ? hits : misses) += 1;
  }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(misses, 2000);
}

// A box, a cylinder or a cube mesh whose vertices sit off its frame's origin, of random size.
Shape random_solid(Rng& rng) {
  switch (rng.below(3)) {
    case 0:
      return Box{random_box_size(rng)};
    case 1:
      return Cylinder{rng.uniform(0.01, 0.2), rng.uniform(0.02, 0.8)};
    default: {
      auto mesh = std::make_shared<TriangleMesh>(*unit_cube_mesh());
      const Vec3 scale = random_box_size(rng);
      const Vec3 offset(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
      for (Vec3& vertex : mesh->vertices) vertex = scale.cwiseProduct(vertex) + offset;
      return std::shared_ptr<const TriangleMesh>(std::move(mesh));
    }
  }
}

// Bodies of boxes, cylinders and off-centre meshes answer as FCL does on their primitives, at
// random poses and around the contact distance found by bisection on FCL's answer: the oriented
// bounding boxes that prove pairs apart before FCL is asked never prove apart a pair that
// touches.
TEST(Collision, MixedBodiesAgreeWithFclOnEveryPrimitivePair) {
  Rng rng(24);
  const auto random_rotation = [&] {
    return rot_rpy(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
  };
  int hits = 0, misses = 0, near_hits = 0, near_misses = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    std::vector<Primitive> parts_a, parts_b;
    for (int i = 0; i < 3; ++i) {
      parts_a.push_back({random_solid(rng),
                         make_pose(Vec3(rng.uniform(-0.3, 0.3), 0, 0), random_rotation()), "a"});
      parts_b.push_back({random_solid(rng),
                         make_pose(Vec3(0, rng.uniform(-0.3, 0.3), 0), random_rotation()), "b"});
    }
    const CollisionBody a("a", parts_a), b("b", parts_b);
    const Pose X_WA = make_pose(Vec3::Zero(), random_rotation());
    const Mat3 R_WB = random_rotation();
    const Vec3 direction =
        Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    const auto fcl_at = [&](double distance) {
      return fcl_on_some_primitive_pair(a, X_WA, b, make_pose(distance * direction, R_WB));
    };
    const auto expect_agreement = [&](double distance, int& hit, int& miss) {
      const bool fcl = fcl_at(distance);
      ASSERT_EQ(primitives_intersect(a, X_WA, b, make_pose(distance * direction, R_WB)), fcl)
          << "trial " << trial << ", distance " << distance;
      (fcl ? hit : miss) += 1;
    };
    expect_agreement(rng.uniform(0.0, 2.0), hits, misses);
    if (trial % 4 != 0) continue;
    double inside = 0.0, outside = 4.0;
    if (!fcl_at(inside)) continue;
    for (int step = 0; step < 40; ++step) {
      const double middle = (inside + outside) / 2;
      (fcl_at(middle) ? inside : outside) = middle;
    }
    for (const double offset : {-1e-3, -2e-5, 2e-5, 1e-3}) {
      expect_agreement(outside + offset, near_hits, near_misses);
    }
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 1000);
  EXPECT_GT(near_hits, 1000);
  EXPECT_GT(near_misses, 1000);
}

// The same on two boxes set face to face, a random gap or overlap of at most 20 micrometres
// apart, with edges parallel or nearly so: where the shortcuts must leave the answer to FCL.
TEST(Collision, BoxBodiesAgreeWithFclAtContact) {
  Rng rng(22);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Vec3 size_a = random_box_size(rng);
    const Vec3 size_b = random_box_size(rng);
    const CollisionBody a("a", {{Box{size_a}, Pose::Identity(), "box"}});
    const CollisionBody b("b", {{Box{size_b}, Pose::Identity(), "box"}});
    const double gap = rng.uniform(-2e-5, 2e-5);
    const double tilt = rng.below(2) == 0 ? 0.0 : rng.uniform(-1e-6, 1e-6);
    const Pose X_WA = make_pose(Vec3::Zero(), rot_z(rng.uniform(-kPi, kPi)));
    const Pose X_AB = make_pose(
        Vec3(size_a.x() / 2 + size_b.x() / 2 + gap, rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)),
        rot_rpy(tilt, tilt, kPi / 2 * static_cast<double>(rng.below(2))));
    // A quarter turn swaps the x and y extents of b.
    const bool turned = std::abs(X_AB.linear()(0, 0)) < 0.5;
    const Pose X_WB =
        X_WA * (turned ? make_pose(X_AB.translation() + Vec3((size_b.y() - size_b.x()) / 2, 0, 0),
                                   X_AB.linear())
                       : X_AB);
    const bool fcl = intersects(a.shapes()[0], X_WA, b.shapes()[0], X_WB);
    ASSERT_EQ(intersects(a, X_WA, b, X_WB), fcl) << "trial " << trial << ", gap " << gap;
    (fcl ? hits : misses) += 1;
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 1000);
}

// And at the contact distance of random orientations, found by bisection on FCL's answer along
// a random direction, then moved a little nearer or farther: many of these contacts are edge on
// edge, where only a cross-product axis separates the boxes.
TEST(Collision, BoxBodiesAgreeWithFclAroundTheContactDistance) {
  Rng rng(23);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const CollisionBody a("a", {{Box{random_box_size(rng)}, Pose::Identity(), "box"}});
    const CollisionBody b("b", {{Box{random_box_size(rng)}, Pose::Identity(), "box"}});
    const Pose X_WA = make_pose(
        Vec3::Zero(), rot_rpy(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)));
    const Mat3 R_WB = rot_rpy(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
    const Vec3 direction =
        Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    const auto fcl_at = [&](double distance) {
      return intersects(a.shapes()[0], X_WA, b.shapes()[0], make_pose(distance * direction, R_WB));
    };
    double inside = 0.0, outside = 3.0;  // the boxes are smaller than 1.1 m across
    for (int step = 0; step < 40; ++step) {
      const double middle = (inside + outside) / 2;
      (fcl_at(middle) ? inside : outside) = middle;
    }
    for (const double offset : {-1e-3, -1e-4, -2e-5, 2e-5, 1e-4, 1e-3}) {
      const double distance = outside + offset;
      const bool fcl = fcl_at(distance);
      ASSERT_EQ(intersects(a, X_WA, b, make_pose(distance * direction, R_WB)), fcl)
          << "trial " << trial << ", offset " << offset;
      (fcl ? hits : misses) += 1;
    }
  }
  EXPECT_GT(hits, 3000);
  EXPECT_GT(misses, 3000);
}

TEST(Collision, MeshAgreesWithTheEquivalentBoxOnRandomPoses) {
  const CollisionShape mesh(unit_cube_mesh());
  const CollisionShape cube(Box{Vec3(1, 1, 1)});
  const CollisionShape probe(Box{Vec3(0.3, 0.2, 0.1)});
  Rng rng(11);
  int hits = 0, wholly_inside = 0, disagreements = 0;
  for (int i = 0; i < 300; ++i) {
    const Pose X = make_pose(Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)),
                             rot_rpy(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)));
    // A probe wholly inside the cube crosses none of the mesh's triangles: the mesh is a solid
    // all the same.
    const Aabb probe_box = probe.local_aabb().transformed(X);
    wholly_inside += (probe_box.min.array() > -0.5).all() && (probe_box.max.array() < 0.5).all();
    const bool with_box = intersects(cube, Pose::Identity(), probe, X);
    const bool with_mesh = intersects(mesh, Pose::Identity(), probe, X);
    hits += with_box;
    disagreements += with_box != with_mesh;
  }
  EXPECT_GT(hits, 30);
  EXPECT_GT(wholly_inside, 5);
  EXPECT_EQ(disagreements, 0);
}

// An L-shaped prism, the profile (0,0) (2,0) (2,1) (1,1) (1,2) (0,2) extruded from z = 0 to 1:
// not convex, so the collision layer keeps its triangles and interior.
std::shared_ptr<const TriangleMesh> ell_prism_mesh() {
  auto mesh = std::make_shared<TriangleMesh>();
  const double profile[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  for (const double z : {0.0, 1.0}) {
    for (const auto& p : profile) mesh->vertices.emplace_back(p[0], p[1], z);
  }
  // Caps counter-clockwise seen from outside: the profile split into two rectangles.
  const int top[4][3] = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}};
  for (const auto& t : top) {
    mesh->triangles.emplace_back(t[0] + 6, t[1] + 6, t[2] + 6);
    mesh->triangles.emplace_back(t[0], t[2], t[1]);
  }
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    mesh->triangles.emplace_back(i, j, j + 6);
    mesh->triangles.emplace_back(i, j + 6, i + 6);
  }
  mesh->source = "ell prism";
  return mesh;
}

TEST(Collision, NonConvexMeshAgreesWithTheBoxesItIsMadeOf) {
  const CollisionBody mesh("mesh", {{ell_prism_mesh(), Pose::Identity(), ""}});
  const CollisionBody boxes("boxes", {{Box{Vec3(2, 1, 1)}, make_pose(Vec3(1, 0.5, 0.5)), ""},
                                      {Box{Vec3(1, 1, 1)}, make_pose(Vec3(0.5, 1.5, 0.5)), ""}});
  const CollisionBody probe("probe", {{Box{Vec3(0.3, 0.2, 0.1)}, Pose::Identity(), ""}});
  Rng rng(12);
  int hits = 0, in_the_notch = 0, disagreements = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 p(rng.uniform(-0.3, 2.3), rng.uniform(-0.3, 2.3), rng.uniform(-0.3, 1.3));
    const Pose X =
        make_pose(p, rot_rpy(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)));
    const bool with_boxes = intersects(boxes, Pose::Identity(), probe, X);
    hits += with_boxes;
    in_the_notch += !with_boxes && p.x() > 1.2 && p.y() > 1.2;
    disagreements += with_boxes != intersects(mesh, Pose::Identity(), probe, X);
  }
  EXPECT_GT(hits, 50);
  EXPECT_GT(in_the_notch, 10);
  EXPECT_EQ(disagreements, 0);
}

// A cube of side `size` as a mesh turned inside out as a whole (still the same solid).
std::shared_ptr<const TriangleMesh> inside_out_cube(double size) {
  auto mesh = std::make_shared<TriangleMesh>(*unit_cube_mesh());
  for (auto& v : mesh->vertices) v *= size;
  for (auto& t : mesh->triangles) std::swap(t[1], t[2]);
  return mesh;
}

TEST(Collision, ConvexMeshTurnedInsideOutAgreesWithTheBox) {
  const CollisionShape mesh{inside_out_cube(1.0)};
  const CollisionShape cube{Box{Vec3(1, 1, 1)}};
  const CollisionShape probe{Box{Vec3(0.3, 0.2, 0.1)}};
  Rng rng(13);
  int disagreements = 0;
  for (int i = 0; i < 300; ++i) {
    const Pose X = make_pose(Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)),
                             rot_rpy(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)));
    disagreements += intersects(cube, Pose::Identity(), probe, X) !=
                     intersects(mesh, Pose::Identity(), probe, X);
  }
  EXPECT_EQ(disagreements, 0);
}

TEST(Collision, ConvexMeshAgainstANonConvexOneIsSolidBothWays) {
  const CollisionShape ell{ell_prism_mesh()};
  const CollisionShape small_mesh{inside_out_cube(0.3)};
  const CollisionShape small_box{Box{Vec3(0.3, 0.3, 0.3)}};
  Rng rng(14);
  int hits = 0, disagreements = 0;
  for (int i = 0; i < 400; ++i) {
    const Pose X =
        make_pose(Vec3(rng.uniform(-0.2, 2.2), rng.uniform(-0.2, 2.2), rng.uniform(-0.2, 1.2)),
                  rot_rpy(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)));
    const bool with_box = intersects(ell, Pose::Identity(), small_box, X);
    hits += with_box;
    disagreements += with_box != intersects(ell, Pose::Identity(), small_mesh, X);
    disagreements += with_box != intersects(small_mesh, X, ell, Pose::Identity());
  }
  EXPECT_GT(hits, 100);
  EXPECT_EQ(disagreements, 0);
}

TEST(Collision, ShapesOfOneMeshShareItsGeometry) {
  const auto mesh = ell_prism_mesh();
  const CollisionShape a{mesh};
  const CollisionShape b{mesh};
  EXPECT_EQ(&a.impl(), &b.impl());
  const CollisionShape other{ell_prism_mesh()};  // the same triangles, another mesh
  EXPECT_NE(&a.impl(), &other.impl());
}

TEST(Collision, UnsupportedPairThrowsInsteadOfReportingNoContact) {
  const CollisionShape floor_a = CollisionShape::half_space_below(0.0);
  const CollisionShape floor_b = CollisionShape::half_space_below(1.0);
  EXPECT_THROW(intersects(floor_a, Pose::Identity(), floor_b, Pose::Identity()), UnsupportedQuery);
}

TEST(Collision, DegenerateShapeIsRejected) {
  EXPECT_THROW(CollisionShape(Box{Vec3(0.1, 0.0, 0.1)}), Error);
  EXPECT_THROW(CollisionShape(Cylinder{0.0, 0.1}), Error);
}

TEST(Collision, BodyAabbRejectAgreesWithPrimitiveByPrimitiveFcl) {
  // An L-shaped body: its AABB overlaps the probe in the notch, the primitives do not.
  const CollisionBody ell("ell",
                          {{Box{Vec3(0.4, 0.1, 0.1)}, make_pose(Vec3(0.2, 0.05, 0)), "bar"},
                           {Box{Vec3(0.1, 0.4, 0.1)}, make_pose(Vec3(0.05, 0.2, 0)), "post"}});
  const CollisionBody probe("probe", {{Box{Vec3(0.05, 0.05, 0.05)}, Pose::Identity(), ""}});
  EXPECT_FALSE(intersects(ell, Pose::Identity(), probe, make_pose(Vec3(0.3, 0.3, 0))));
  EXPECT_TRUE(intersects(ell, Pose::Identity(), probe, make_pose(Vec3(0.3, 0.1, 0))));
  Rng rng(5);
  for (int i = 0; i < 500; ++i) {
    const Pose X =
        make_pose(Vec3(rng.uniform(-0.2, 0.6), rng.uniform(-0.2, 0.6), rng.uniform(-0.2, 0.2)),
                  rot_rpy(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)));
    bool brute = false;
    for (std::size_t k = 0; k < ell.shapes().size(); ++k) {
      brute = brute || intersects(ell.shapes()[k], ell.primitives()[k].X_FS, probe.shapes()[0], X);
    }
    ASSERT_EQ(intersects(ell, Pose::Identity(), probe, X), brute) << "sample " << i;
  }
}

// Penetration depth: the known overlap of pairs with a closed-form answer.
TEST(PenetrationDepth, BoxesOverlappingAlongOneAxis) {
  const CollisionShape cube(Box{Vec3(0.1, 0.1, 0.1)});
  for (const double x : {0.05, 0.09, 0.0995}) {
    EXPECT_NEAR(penetration_depth(cube, Pose::Identity(), cube, make_pose(Vec3(x, 0, 0))), 0.1 - x,
                1e-6)
        << x;
  }
  EXPECT_EQ(penetration_depth(cube, Pose::Identity(), cube, make_pose(Vec3(0.1005, 0, 0))), 0.0);
}

TEST(PenetrationDepth, RodThroughAPlate) {
  const CollisionShape plate(Box{Vec3(0.16, 0.012, 0.12)});
  const CollisionShape rod(Cylinder{0.009, 0.2});
  const Pose X_rod_along_x = make_pose(Vec3::Zero(), rot_rpy(0, kPi / 2, 0));
  for (const double y : {0.001, 0.005, 0.010, 0.0145}) {
    const Pose X_WR = make_pose(Vec3(0, y, 0)) * X_rod_along_x;
    EXPECT_NEAR(penetration_depth(plate, Pose::Identity(), rod, X_WR), 0.015 - y, 1e-5) << y;
    EXPECT_NEAR(penetration_depth(rod, X_WR, plate, Pose::Identity()), 0.015 - y, 1e-5) << y;
  }
  EXPECT_EQ(penetration_depth(plate, Pose::Identity(), rod,
                              make_pose(Vec3(0, 0.0151, 0)) * X_rod_along_x),
            0.0);
}

TEST(PenetrationDepth, ShapesBelowTheFloor) {
  const CollisionShape floor = CollisionShape::half_space_below(0.0);
  const CollisionShape rod(Cylinder{0.009, 0.2});
  const Pose X_rod_along_x = make_pose(Vec3::Zero(), rot_rpy(0, kPi / 2, 0));
  EXPECT_NEAR(
      penetration_depth(rod, make_pose(Vec3(0, 0, 0.004)) * X_rod_along_x, floor, Pose::Identity()),
      0.005, 1e-6);
  EXPECT_EQ(penetration_depth(rod, make_pose(Vec3(0, 0, 0.0095)) * X_rod_along_x, floor,
                              Pose::Identity()),
            0.0);
  const CollisionBody block("block", {{Box{Vec3(0.1, 0.1, 0.1)}, make_pose(Vec3(0, 0, 0.05)), ""}});
  EXPECT_NEAR(penetration_depth(block, make_pose(Vec3(0, 0, -0.03)), floor, Pose::Identity()), 0.03,
              1e-6);
}

// ---- Spheres: FCL's exact ball, checked against closed-form distances.

// Distance from p to the box of half sizes h centred on the origin (0 inside), and how deep p
// lies inside it (distance to the nearest face, 0 outside).
double distance_to_box(const Vec3& p, const Vec3& h) {
  return (p - p.cwiseMax(-h).cwiseMin(h)).norm();
}
double depth_in_box(const Vec3& p, const Vec3& h) {
  return std::max(0.0, (h - p.cwiseAbs()).minCoeff());
}

TEST(Sphere, AgainstABoxCollidesExactlyWithinItsRadiusOfTheBox) {
  const Vec3 size(0.2, 0.1, 0.06);
  const CollisionShape box(Box{size});
  const double radius = 0.03;
  const CollisionShape ball(Sphere{radius});
  Rng rng(21);
  int hits = 0, misses = 0, near_corners = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(rng.uniform(-0.15, 0.15), rng.uniform(-0.1, 0.1), rng.uniform(-0.08, 0.08));
    const double gap = distance_to_box(p, size / 2) - radius;
    if (std::abs(gap) < 1e-6) continue;  // a touch either way is allowed
    // The box is turned, the ball's centre turned with it: the answer is the box's own frame's.
    const Pose X_WB = make_pose(Vec3(0.4, -0.2, 0.1), rot_rpy(0.3, -0.5, 1.1));
    const bool expected = gap < 0;
    EXPECT_EQ(intersects(box, X_WB, ball, X_WB * make_pose(p)), expected) << p.transpose();
    EXPECT_EQ(intersects(ball, X_WB * make_pose(p), box, X_WB), expected) << p.transpose();
    (expected ? hits : misses) += 1;
    // Beyond a corner, where a box as wide as the ball would already touch.
    near_corners += !expected && (p.cwiseAbs() - size / 2).minCoeff() > 0;
  }
  EXPECT_GT(hits, 300);
  EXPECT_GT(misses, 300);
  EXPECT_GT(near_corners, 10);
}

TEST(Sphere, PenetrationIntoABoxIsTheClosedFormDepth) {
  const Vec3 size(0.2, 0.1, 0.06);
  const CollisionShape box(Box{size});
  const double radius = 0.03;
  const CollisionShape ball(Sphere{radius});
  Rng rng(22);
  int outside = 0, inside = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec3 p(rng.uniform(-0.13, 0.13), rng.uniform(-0.08, 0.08), rng.uniform(-0.06, 0.06));
    const double out = distance_to_box(p, size / 2);
    if (out >= radius) continue;
    // Outside the box the ball reaches r - d past the surface; inside, r plus the centre's depth.
    const double expected = out > 0 ? radius - out : radius + depth_in_box(p, size / 2);
    EXPECT_NEAR(penetration_depth(box, Pose::Identity(), ball, make_pose(p)), expected, 1e-9)
        << p.transpose();
    (out > 0 ? outside : inside) += 1;
  }
  EXPECT_GT(outside, 50);
  EXPECT_GT(inside, 50);
}

TEST(Sphere, TwoSpheresCollideExactlyWithinTheSumOfRadii) {
  const CollisionShape small(Sphere{0.02});
  const CollisionShape large(Sphere{0.05});
  Rng rng(23);
  int hits = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 a(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1));
    const Vec3 b(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1));
    const double separation = (a - b).norm();
    if (std::abs(separation - 0.07) < 1e-6 || separation < 1e-6) continue;
    const bool expected = separation < 0.07;
    EXPECT_EQ(intersects(small, make_pose(a), large, make_pose(b)), expected);
    if (expected) {
      EXPECT_NEAR(penetration_depth(small, make_pose(a), large, make_pose(b)), 0.07 - separation,
                  1e-9);
    }
    hits += expected;
  }
  EXPECT_GT(hits, 100);
  EXPECT_LT(hits, 900);
}

TEST(Sphere, SizeBoundsFloorAndContainment) {
  const CollisionShape ball(Sphere{0.04});
  EXPECT_EQ(ball.local_aabb().min, Vec3::Constant(-0.04));
  EXPECT_EQ(ball.local_aabb().max, Vec3::Constant(0.04));
  EXPECT_THROW(CollisionShape(Sphere{0.0}), Error);
  const CollisionShape floor = CollisionShape::half_space_below(0.0);
  EXPECT_TRUE(intersects(ball, make_pose(Vec3(1, 2, 0.039)), floor, Pose::Identity()));
  EXPECT_FALSE(intersects(ball, make_pose(Vec3(1, 2, 0.041)), floor, Pose::Identity()));
  EXPECT_NEAR(penetration_depth(ball, make_pose(Vec3(0, 0, 0.01)), floor, Pose::Identity()), 0.03,
              1e-12);
  // Wholly inside a non-convex mesh, and a mesh wholly inside the ball: both collide.
  const CollisionShape ell(ell_prism_mesh());
  const CollisionShape pebble(Sphere{0.1});
  EXPECT_TRUE(intersects(ell, Pose::Identity(), pebble, make_pose(Vec3(0.5, 0.5, 0.5))));
  EXPECT_FALSE(intersects(ell, Pose::Identity(), pebble, make_pose(Vec3(1.5, 1.5, 0.5))));
  const CollisionShape cube(unit_cube_mesh());
  const CollisionShape globe(Sphere{2.0});
  EXPECT_TRUE(intersects(globe, Pose::Identity(), cube, make_pose(Vec3(0.1, 0, 0))));
  // Against the cube as a mesh, the same answer as against the box.
  const CollisionShape box(Box{Vec3(1, 1, 1)});
  Rng rng(24);
  for (int i = 0; i < 300; ++i) {
    const Pose X(
        make_pose(Vec3(rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7))));
    const double gap = distance_to_box(X.translation(), Vec3::Constant(0.5)) - 0.1;
    if (std::abs(gap) < 1e-6) continue;
    EXPECT_EQ(intersects(cube, Pose::Identity(), pebble, X), gap < 0) << X.translation();
    EXPECT_EQ(intersects(box, Pose::Identity(), pebble, X), gap < 0) << X.translation();
  }
}

}  // namespace
}  // namespace tenon::geometry
