#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "scene/test_parts.h"
#include "tenon/core/error.h"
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
using geometry::Cylinder;
using geometry::Primitive;

TestPart panel() {  // the chair back: 0.30 m wide, 0.012 m thick, 0.25 m tall
  return make_part({{Box{Vec3(0.30, 0.012, 0.25)}, Pose::Identity(), "panel"}});
}

// The h-shaped side frame of the chair: two legs joined by a rail that touches both.
TestPart h_frame() {
  return make_part({
      {Box{Vec3(0.02, 0.02, 0.40)}, make_pose(Vec3(-0.15, 0, 0)), "front_leg"},
      {Box{Vec3(0.02, 0.02, 0.40)}, make_pose(Vec3(0.15, 0, 0)), "back_leg"},
      {Box{Vec3(0.28, 0.02, 0.02)}, Pose::Identity(), "rail"},
  });
}

// The fingers and palm built here from the gripper description, independently of the code under
// test, at the pose of a grasp.
bool gripper_touches(const Grasp& grasp, const CollisionBody& part, double opening,
                     double palm_forward) {
  const auto& gripper = youbot_gripper();
  const CollisionBody fingers("fingers", gripper.fingers(opening));
  if (geometry::intersects(fingers, grasp.X_PG, part, Pose::Identity())) return true;
  const CollisionBody palm("palm", gripper.palm);
  return geometry::intersects(palm, grasp.X_PG * make_pose(Vec3(0, 0, palm_forward)), part,
                              Pose::Identity());
}

void expect_valid_grasps(const std::vector<Grasp>& grasps, const TestPart& part,
                         const GraspGenerationOptions& options) {
  const auto& gripper = youbot_gripper();
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    const Grasp& grasp = grasps[g];
    SCOPED_TRACE("grasp " + std::to_string(g));
    EXPECT_LE(grasp.width, gripper.max_opening);
    EXPECT_GT(grasp.width, 0.0);
    EXPECT_FALSE(grasp.explicit_grasp);
    ASSERT_GE(grasp.primitive, 0);
    ASSERT_LT(grasp.primitive, static_cast<int>(part.shape.primitives.size()));
    // Approach perpendicular to the closing axis, and a right-handed frame.
    const Mat3 R = grasp.X_PG.linear();
    EXPECT_NEAR(R.col(1).dot(R.col(2)), 0.0, 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    // Opened by the clearance, neither fingers nor palm touch the part...
    EXPECT_FALSE(
        gripper_touches(grasp, part.body, grasp.width + 2 * options.clearance, options.clearance));
    // ...and closed a little past the width, the fingers do: they sit on the faces.
    const CollisionBody closed("closed", gripper.fingers(grasp.width - 0.0005));
    EXPECT_TRUE(geometry::intersects(closed, grasp.X_PG, part.body, Pose::Identity()));
  }
}

TEST(GenerateGrasps, PanelClosesAcrossItsThicknessOnly) {
  const TestPart part = panel();
  const GraspGenerationOptions options;
  const auto grasps = generate_grasps(part.shape, part.body, youbot_gripper(), options);
  ASSERT_FALSE(grasps.empty());
  for (const Grasp& grasp : grasps) {
    EXPECT_NEAR(grasp.width, 0.012, 1e-12);
    EXPECT_EQ(grasp.primitive, 0);
    // The closing axis is the panel's thickness axis, through the panel's mid-plane.
    EXPECT_NEAR(std::abs(grasp.X_PG.linear().col(1).dot(Vec3::UnitY())), 1.0, 1e-12);
    EXPECT_NEAR(grasp.X_PG.translation().y(), 0.0, 1e-12);
  }
  expect_valid_grasps(grasps, part, options);
  // Four edges; each gives tens to a couple of hundred grasps at the default step.
  EXPECT_GE(grasps.size(), 4u * 20u);
  EXPECT_LE(grasps.size(), 4u * 200u);
}

TEST(GenerateGrasps, PadsOverlapTheFaceByTheMinimumAlongTheApproach) {
  const TestPart part = panel();
  const GraspGenerationOptions options;
  const auto& gripper = youbot_gripper();
  const double pad_tip = gripper.finger_center_z + gripper.finger_size.z() / 2;
  for (const Grasp& grasp : generate_grasps(part.shape, part.body, gripper, options)) {
    // The pad tip, in the panel frame, lies inside the panel by at least the overlap.
    const Vec3 approach = grasp.X_PG.linear().col(2);
    const Vec3 tip = grasp.X_PG * Vec3(0, 0, pad_tip);
    const Vec3 half = Vec3(0.15, 0.006, 0.125);
    const double depth_inside = half.dot(approach.cwiseAbs()) + tip.dot(approach);
    EXPECT_GE(depth_inside, options.min_finger_overlap - 1e-9);
  }
}

TEST(GenerateGrasps, BothFingerOrientationsAreSeparateGrasps) {
  const TestPart part = panel();
  const auto grasps = generate_grasps(part.shape, part.body, youbot_gripper(), {});
  int flipped_pairs = 0;
  for (const Grasp& a : grasps) {
    const Pose flipped = a.X_PG * make_pose(Vec3::Zero(), rot_z(kPi));
    for (const Grasp& b : grasps) {
      if (rotation_distance(b.X_PG, flipped) < 1e-9 &&
          translation_distance(b.X_PG, flipped) < 1e-9) {
        ++flipped_pairs;
        break;
      }
    }
  }
  EXPECT_EQ(flipped_pairs, static_cast<int>(grasps.size()));
}

TEST(GenerateGrasps, BoxTooWideForTheGripperHasNone) {
  const TestPart cube = make_part({{Box{Vec3(0.05, 0.05, 0.05)}, Pose::Identity(), "cube"}});
  EXPECT_TRUE(generate_grasps(cube.shape, cube.body, youbot_gripper(), {}).empty());
}

TEST(GenerateGrasps, MeshWithoutOpposedFacesHasNone) {
  auto mesh = std::make_shared<geometry::TriangleMesh>();
  mesh->vertices = {Vec3(0, 0, 0), Vec3(0.01, 0, 0), Vec3(0, 0.01, 0), Vec3(0, 0, 0.01)};
  mesh->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const TestPart part = make_part(
      {{std::shared_ptr<const geometry::TriangleMesh>(mesh), Pose::Identity(), "tetrahedron"}});
  MeshGraspStats stats;
  EXPECT_TRUE(generate_grasps(part.shape, part.body, youbot_gripper(), {}, &stats).empty());
  // A tetrahedron's faces meet at 70 degrees or more: no pair lies within a friction cone of 0.5.
  EXPECT_GT(stats.contacts, 0u);
  EXPECT_EQ(stats.not_opposed, stats.contacts);
}

TEST(GenerateGrasps, RotatedPrimitiveGraspsFollowItsFrame) {
  const Pose X_PS = make_pose(Vec3(0.1, -0.2, 0.05), rot_rpy(0.3, -0.2, 1.1));
  const TestPart part = make_part({{Box{Vec3(0.2, 0.015, 0.1)}, X_PS, "tilted"}});
  const GraspGenerationOptions options;
  const auto grasps = generate_grasps(part.shape, part.body, youbot_gripper(), options);
  ASSERT_FALSE(grasps.empty());
  const Vec3 thickness_axis = X_PS.linear().col(1);
  for (const Grasp& grasp : grasps) {
    EXPECT_NEAR(grasp.width, 0.015, 1e-12);
    EXPECT_NEAR(std::abs(grasp.X_PG.linear().col(1).dot(thickness_axis)), 1.0, 1e-9);
  }
  expect_valid_grasps(grasps, part, options);
}

TEST(GenerateGrasps, CylinderAcrossTheDiameterApproachesTowardTheAxis) {
  const double radius = 0.008;
  const TestPart dowel = make_part({{Cylinder{radius, 0.2}, Pose::Identity(), "dowel"}});
  const GraspGenerationOptions options;
  const auto grasps = generate_grasps(dowel.shape, dowel.body, youbot_gripper(), options);
  ASSERT_FALSE(grasps.empty());
  for (const Grasp& grasp : grasps) {
    EXPECT_NEAR(grasp.width, 2 * radius, 1e-12);
    const Mat3 R = grasp.X_PG.linear();
    EXPECT_NEAR(R.col(2).dot(Vec3::UnitZ()), 0.0, 1e-12);  // approach perpendicular to the axis
    EXPECT_NEAR(R.col(1).dot(Vec3::UnitZ()), 0.0, 1e-12);  // closing across the diameter
    // The closing line passes through the axis, so both fingers meet the widest chord.
    EXPECT_NEAR(grasp.X_PG.translation().dot(R.col(1)), 0.0, 1e-12);
  }
  expect_valid_grasps(grasps, dowel, options);
}

TEST(GenerateGrasps, ShortCylinderClosesAcrossItsLength) {
  const TestPart puck = make_part({{Cylinder{0.03, 0.02}, Pose::Identity(), "puck"}});
  const GraspGenerationOptions options;
  const auto grasps = generate_grasps(puck.shape, puck.body, youbot_gripper(), options);
  ASSERT_FALSE(grasps.empty());  // 2r = 0.06 is too wide, the 0.02 length is not
  for (const Grasp& grasp : grasps) {
    EXPECT_NEAR(grasp.width, 0.02, 1e-12);
    const Mat3 R = grasp.X_PG.linear();
    EXPECT_NEAR(std::abs(R.col(1).dot(Vec3::UnitZ())), 1.0, 1e-12);
    EXPECT_NEAR(R.col(2).dot(Vec3::UnitZ()), 0.0, 1e-12);
  }
  expect_valid_grasps(grasps, puck, options);
}

TEST(GenerateGrasps, SphereClosesAcrossADiameterFromEveryAxis) {
  const double radius = 0.009;
  const TestPart ball =
      make_part({{geometry::Sphere{radius}, make_pose(Vec3(0.01, 0, 0)), "ball"}});
  const GraspGenerationOptions options;
  const auto grasps = generate_grasps(ball.shape, ball.body, youbot_gripper(), options);
  ASSERT_FALSE(grasps.empty());
  std::vector<int> approaches(6, 0);
  for (const Grasp& grasp : grasps) {
    EXPECT_NEAR(grasp.width, 2 * radius, 1e-12);
    const Mat3 R = grasp.X_PG.linear();
    // The closing line passes through the centre: both fingers meet the ball's widest circle.
    const Vec3 centre_G = grasp.X_PG.inverse() * Vec3(0.01, 0, 0);
    EXPECT_NEAR(centre_G.y(), 0.0, 1e-12);
    EXPECT_NEAR(centre_G.x(), youbot_gripper().finger_center_x, 1e-12);
    for (int axis = 0; axis < 3; ++axis) {
      if (std::abs(R.col(2)[axis]) > 1 - 1e-12) ++approaches[2 * axis + (R.col(2)[axis] < 0)];
    }
  }
  for (int a = 0; a < 6; ++a) EXPECT_GT(approaches[a], 0) << "approach " << a;
  expect_valid_grasps(grasps, ball, options);
  // Wider than the opening: no grasp.
  const TestPart boulder = make_part({{geometry::Sphere{0.02}, Pose::Identity(), ""}});
  EXPECT_TRUE(generate_grasps(boulder.shape, boulder.body, youbot_gripper(), options).empty());
}

TEST(GenerateGrasps, HFrameBarsBlockSomeGraspsOfEachOther) {
  const TestPart frame = h_frame();
  const GraspGenerationOptions options;
  const auto grasps = generate_grasps(frame.shape, frame.body, youbot_gripper(), options);
  ASSERT_FALSE(grasps.empty());
  expect_valid_grasps(grasps, frame, options);

  // Each bar alone gets more grasps than it keeps inside the frame.
  std::vector<int> in_frame(3, 0);
  for (const Grasp& grasp : grasps) ++in_frame[static_cast<std::size_t>(grasp.primitive)];
  for (std::size_t bar = 0; bar < 3; ++bar) {
    const TestPart alone = make_part({frame.shape.primitives[bar]});
    const auto alone_grasps = generate_grasps(alone.shape, alone.body, youbot_gripper(), options);
    EXPECT_GT(in_frame[bar], 0) << frame.shape.primitives[bar].name;
    EXPECT_LT(in_frame[bar], static_cast<int>(alone_grasps.size()))
        << frame.shape.primitives[bar].name;
  }
}

TEST(GenerateGrasps, CountGrowsAsTheStepShrinks) {
  const TestPart part = panel();
  std::size_t previous = 0;
  for (const double step : {0.04, 0.02, 0.01, 0.005}) {
    GraspGenerationOptions options;
    options.step = step;
    const std::size_t count =
        generate_grasps(part.shape, part.body, youbot_gripper(), options).size();
    EXPECT_GT(count, previous) << "step " << step;
    previous = count;
  }
}

TEST(GenerateGrasps, SameInputGivesTheSameGraspsInTheSameOrder) {
  const TestPart frame = h_frame();
  const auto first = generate_grasps(frame.shape, frame.body, youbot_gripper(), {});
  const auto second = generate_grasps(frame.shape, frame.body, youbot_gripper(), {});
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t g = 0; g < first.size(); ++g) {
    EXPECT_TRUE(first[g].X_PG.isApprox(second[g].X_PG, 0.0)) << g;
  }
}

TEST(GenerateGrasps, NonPositiveStepIsRefused) {
  const TestPart part = panel();
  GraspGenerationOptions options;
  options.step = 0.0;
  EXPECT_THROW(generate_grasps(part.shape, part.body, youbot_gripper(), options), Error);
}

// Generating grasps with a sample count no int holds is refused with the field and the count,
// where it once reached std::vector::reserve with a wrapped count.
void expect_sample_count_refused(const TestPart& part, double step,
                                 const std::vector<std::string>& fragments) {
  GraspGenerationOptions options;
  options.step = step;
  try {
    (void)generate_grasps(part.shape, part.body, youbot_gripper(), options);
    ADD_FAILURE() << "expected the sample count to be refused";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    const std::string message = e.what();
    for (const std::string& fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos) << fragment << " in: " << message;
    }
  }
}

TEST(GenerateGrasps, FaceTooLongForTheStepIsRefused) {
  const TestPart long_panel = make_part({{Box{Vec3(1e9, 0.012, 0.25)}, Pose::Identity(), "long"}});
  expect_sample_count_refused(
      long_panel, 0.01,
      {"grasp_step", "positions along a face", "1e+11 samples", "10000000 allowed"});
}

TEST(GenerateGrasps, StepTooFineForTheFaceIsRefused) {
  expect_sample_count_refused(panel(), 1e-300,
                              {"grasp_step", "positions along a face", "at a step of 1e-300"});
}

TEST(GenerateGrasps, CylinderAnglesTooManyForTheStepAreRefused) {
  const TestPart dowel = make_part({{Cylinder{0.008, 0.2}, Pose::Identity(), "dowel"}});
  expect_sample_count_refused(dowel, 1e-300, {"grasp_step", "angles around a cylinder"});
  const TestPart drum = make_part({{Cylinder{1e9, 0.015}, Pose::Identity(), "drum"}});
  expect_sample_count_refused(drum, 0.01, {"angles around a cylinder", "6.28319e+11 samples"});
}

// A grasp from above on the panel's top edge, G's z pointing down, closing across the thickness.
Grasp top_edge_grasp(double x, double y_offset, double tcp_height) {
  const Mat3 R_PG = rot_x(kPi);  // y -> -y, z -> -z
  return Grasp{.X_PG = make_pose(Vec3(x, y_offset, tcp_height), R_PG), .explicit_grasp = true};
}

TEST(ExplicitGrasp, CentredTopEdgeGraspIsAccepted) {
  const TestPart part = panel();
  const Grasp grasp = top_edge_grasp(0.05, 0.0, 0.125 - 0.005);
  EXPECT_EQ(check_explicit_grasp(grasp, part.body, youbot_gripper(), {}), "");
  const GraspMeasurement measured = measure_grasp(grasp.X_PG, part.body, youbot_gripper(), {});
  EXPECT_NEAR(measured.width, 0.012, 1e-5);
  EXPECT_EQ(measured.primitive, 0);
}

TEST(ExplicitGrasp, MeasuredWidthMatchesGeneratedGrasps) {
  const TestPart frame = h_frame();
  const auto grasps = generate_grasps(frame.shape, frame.body, youbot_gripper(), {});
  ASSERT_FALSE(grasps.empty());
  for (std::size_t g = 0; g < grasps.size(); g += 37) {
    const GraspMeasurement measured =
        measure_grasp(grasps[g].X_PG, frame.body, youbot_gripper(), {});
    EXPECT_EQ(measured.problem, "") << g;
    EXPECT_NEAR(measured.width, grasps[g].width, 1e-5) << g;
  }
}

TEST(ExplicitGrasp, OffCentreGraspIsRejected) {
  const TestPart part = panel();
  const std::string reason =
      check_explicit_grasp(top_edge_grasp(0.05, 0.004, 0.12), part.body, youbot_gripper(), {});
  EXPECT_NE(reason.find("not centred"), std::string::npos) << reason;
}

TEST(ExplicitGrasp, GraspAboveThePartHasNothingBetweenTheFingers) {
  const TestPart part = panel();
  const std::string reason =
      check_explicit_grasp(top_edge_grasp(0.05, 0.0, 0.20), part.body, youbot_gripper(), {});
  EXPECT_NE(reason.find("nothing lies between the fingers"), std::string::npos) << reason;
}

TEST(ExplicitGrasp, PartWiderThanTheOpeningIsRejected) {
  const TestPart part = panel();
  // Closing across the panel's 0.30 m width.
  Grasp grasp{.X_PG = make_pose(Vec3(0, 0, 0.12), rot_x(kPi) * rot_z(kPi / 2))};
  const std::string reason = check_explicit_grasp(grasp, part.body, youbot_gripper(), {});
  EXPECT_NE(reason.find("wider than the gripper opens"), std::string::npos) << reason;
}

TEST(ExplicitGrasp, PalmPenetratingThePartIsRejected) {
  const TestPart part = panel();
  // The pads reach 0.0225 m behind G; the palm starts just behind them.
  const std::string reason = check_explicit_grasp(top_edge_grasp(0.05, 0.0, 0.125 - 0.04),
                                                  part.body, youbot_gripper(), {});
  EXPECT_NE(reason.find("palm penetrates"), std::string::npos) << reason;
}

// The work estimate counts at least the grasps generation makes, at every step.
TEST(GraspCountBound, CoversTheGeneratedGrasps) {
  const TestPart rod =
      make_part({{Cylinder{.radius = 0.009, .length = 0.2}, Pose::Identity(), ""}});
  const TestPart disc =
      make_part({{Cylinder{.radius = 0.05, .length = 0.015}, Pose::Identity(), ""}});
  const TestPart ball = make_part({{geometry::Sphere{0.009}, Pose::Identity(), ""}});
  for (const TestPart& part : {panel(), h_frame(), rod, disc, ball}) {
    for (const double step : {0.05, 0.02, 0.007}) {
      GraspGenerationOptions options;
      options.step = step;
      const auto grasps = generate_grasps(part.shape, part.body, youbot_gripper(), options);
      EXPECT_LE(static_cast<double>(grasps.size()),
                grasp_count_bound(part.shape, youbot_gripper(), step))
          << "step " << step;
    }
  }
  EXPECT_GT(grasp_count_bound(panel().shape, youbot_gripper(), 1e-9), 1e8);
}

}  // namespace
}  // namespace tenon::scene
