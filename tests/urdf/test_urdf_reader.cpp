#include <gtest/gtest.h>

#include <cmath>

#include "tenon/core/error.h"
#include "urdf/urdf_fixtures.h"

namespace tenon::robot {
namespace {

using testing::kRobots;

const char* const kTwoLinks = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <link name="upper">
    <collision><origin xyz="0.5 0 0"/><geometry><box size="1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="lower">
    <collision><geometry><sphere radius="0.05"/></geometry></collision>
    <collision><geometry><cylinder radius="0.02" length="0.3"/></geometry></collision>
  </link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="upper"/><child link="lower"/>
    <origin xyz="1 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="lower"/><child link="tip"/><origin xyz="0 0 0.1"/>
  </joint>
  <link name="side"/>
  <joint name="side_joint" type="fixed"><parent link="base"/><child link="side"/></joint>
</robot>
)";

KinematicChain two_links() {
  return parse_urdf(kTwoLinks, "two.urdf", ".", {"base", "tip"});
}

TEST(UrdfReader, ReadsLinksJointsLimitsAndCollision) {
  const KinematicChain chain = two_links();
  ASSERT_EQ(chain.links.size(), 5u);
  EXPECT_EQ(chain.links[0].name, "base");
  EXPECT_EQ(chain.links[static_cast<std::size_t>(chain.tool_link)].name, "tip");
  ASSERT_EQ(chain.arm_joints.size(), 2u);
  const std::vector<JointLimit> limits = chain.arm_limits();
  EXPECT_EQ(limits[0].name, "shoulder");
  EXPECT_DOUBLE_EQ(limits[0].lower, -3.0);
  EXPECT_EQ(limits[1].name, "slide");
  EXPECT_DOUBLE_EQ(limits[1].upper, 0.5);
  const ChainLink& lower = chain.links[static_cast<std::size_t>(chain.find_link("lower"))];
  ASSERT_EQ(lower.collision.size(), 2u);
  EXPECT_TRUE(std::holds_alternative<geometry::Sphere>(lower.collision[0].shape));
  EXPECT_TRUE(std::holds_alternative<geometry::Cylinder>(lower.collision[1].shape));
}

TEST(UrdfReader, SphereStaysASphere) {
  const KinematicChain chain = two_links();
  const auto* sphere = std::get_if<geometry::Sphere>(
      &chain.links[static_cast<std::size_t>(chain.find_link("lower"))].collision[0].shape);
  ASSERT_NE(sphere, nullptr);
  EXPECT_DOUBLE_EQ(sphere->radius, 0.05);
}

TEST(UrdfReader, ForwardKinematicsByHand) {
  const KinematicChain chain = two_links();
  JointVector q;
  q.size = 2;
  q[0] = kPi / 2;
  q[1] = 0.2;
  std::vector<Pose> X_BL;
  chain.link_poses(q, X_BL);
  const Pose& X_BT = X_BL[static_cast<std::size_t>(chain.tool_link)];
  EXPECT_NEAR((X_BT.translation() - Vec3(0, 1.2, 0.1)).norm(), 0, 1e-12);
  EXPECT_NEAR((X_BT.linear() - rot_z(kPi / 2)).norm(), 0, 1e-12);
}

std::string error_of(const std::string& xml, const std::string& base = "base",
                     const std::string& tool = "tip") {
  try {
    parse_urdf(xml, "bad.urdf", ".", {base, tool});
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

TEST(UrdfReader, MalformedXmlNamesTheFile) {
  const std::string message = error_of("<robot name=\"x\"><link name=\"a\"></robot>");
  EXPECT_NE(message.find("bad.urdf"), std::string::npos) << message;
  EXPECT_NE(message.find("cannot parse"), std::string::npos) << message;
  EXPECT_NE(message.find("no line numbers"), std::string::npos) << message;
}

TEST(UrdfReader, UnknownLinksAreListed) {
  const std::string message = error_of(kTwoLinks, "base", "hand");
  EXPECT_NE(message.find("no link 'hand' for tool_link"), std::string::npos) << message;
  EXPECT_NE(message.find("base, lower, side, tip, upper"), std::string::npos) << message;
}

TEST(UrdfReader, ToolMustHangBelowBase) {
  const std::string message = error_of(kTwoLinks, "side", "tip");
  EXPECT_NE(message.find("does not hang below base_link 'side'"), std::string::npos) << message;
}

TEST(UrdfReader, MovingJointAboveBaseIsRefused) {
  const std::string message = error_of(kTwoLinks, "upper", "tip");
  EXPECT_NE(message.find("joint 'shoulder' above base_link 'upper' moves"), std::string::npos)
      << message;
  // The line is the first one naming the joint.
  EXPECT_NE(message.find("bad.urdf:12:"), std::string::npos) << message;
}

TEST(UrdfReader, InvertedLimitsNameTheJointAndLine) {
  const std::string xml =
      replaced(kTwoLinks, "lower=\"0\" upper=\"0.5\"", "lower=\"1\" upper=\"0.5\"");
  const std::string message = error_of(xml);
  EXPECT_NE(message.find("bad.urdf:16:"), std::string::npos) << message;
  EXPECT_NE(message.find("joint 'slide': lower limit 1 is above upper limit 0.5"),
            std::string::npos)
      << message;
}

TEST(UrdfReader, PackageMeshesAreRefused) {
  const std::string xml = replaced(kTwoLinks, "<sphere radius=\"0.05\"/>",
                                   "<mesh filename=\"package://robot/meshes/lower.stl\"/>");
  const std::string message = error_of(xml);
  EXPECT_NE(message.find("link 'lower': mesh 'package://robot/meshes/lower.stl' uses package://"),
            std::string::npos)
      << message;
}

TEST(UrdfReader, MissingMeshNamesLinkAndFile) {
  const std::string xml =
      replaced(kTwoLinks, "<sphere radius=\"0.05\"/>", "<mesh filename=\"missing.stl\"/>");
  const std::string message = error_of(xml);
  EXPECT_NE(message.find("link 'lower': collision"), std::string::npos) << message;
  EXPECT_NE(message.find("missing.stl"), std::string::npos) << message;
}

TEST(UrdfReader, MeshesAreReadRelativeToTheUrdf) {
  const std::string xml =
      replaced(kTwoLinks, "<sphere radius=\"0.05\"/>", "<mesh filename=\"meshes/seat.stl\"/>");
  const KinematicChain chain =
      parse_urdf(xml, "two.urdf", std::string(TENON_SOURCE_DIR) + "/examples", {"base", "tip"});
  const auto& mesh = std::get<std::shared_ptr<const geometry::TriangleMesh>>(
      chain.links[static_cast<std::size_t>(chain.find_link("lower"))].collision[0].shape);
  EXPECT_GT(mesh->triangles.size(), 0u);
}

// mesh_collision: convex_hull puts each mesh's convex hull in its place: fewer vertices, all of
// them the mesh's own, and the mesh's bounding box.
TEST(UrdfReader, ConvexHullOptionReplacesMeshesByTheirHulls) {
  const std::string xml =
      replaced(kTwoLinks, "<sphere radius=\"0.05\"/>",
               "<mesh filename=\"meshes/back_with_hole.stl\" scale=\"0.001 0.001 0.001\"/>");
  const std::string folder = std::string(TENON_SOURCE_DIR) + "/examples";
  using MeshPtr = std::shared_ptr<const geometry::TriangleMesh>;
  const auto mesh_of = [&](MeshCollision meshes) {
    const KinematicChain chain =
        parse_urdf(xml, "two.urdf", folder,
                   {.base_link = "base", .tool_link = "tip", .mesh_collision = meshes});
    return std::get<MeshPtr>(
        chain.links[static_cast<std::size_t>(chain.find_link("lower"))].collision[0].shape);
  };
  const MeshPtr exact = mesh_of(MeshCollision::kExact);
  const MeshPtr hull = mesh_of(MeshCollision::kConvexHull);
  EXPECT_NE(hull->source.find("(convex hull)"), std::string::npos) << hull->source;
  EXPECT_LT(hull->vertices.size(), exact->vertices.size());
  for (const Vec3& v : hull->vertices) {
    EXPECT_NE(std::find(exact->vertices.begin(), exact->vertices.end(), v), exact->vertices.end());
  }
  const geometry::Aabb a = geometry::local_aabb(exact), b = geometry::local_aabb(hull);
  EXPECT_EQ(a.min, b.min);
  EXPECT_EQ(a.max, b.max);
}

TEST(UrdfReader, MissingFileIsAnInputError) {
  EXPECT_THROW(read_urdf(kRobots + "nowhere.urdf", {"base_link", "tool0"}), InputError);
}

TEST(UrdfReader, ShippedRobotsRead) {
  const KinematicChain youbot = testing::youbot_chain();
  EXPECT_EQ(youbot.arm_joints.size(), 5u);
  EXPECT_NEAR(youbot.X_RootBase.translation().z(), 0.084, 1e-15);
  const KinematicChain ur5e = testing::ur5e_chain();
  EXPECT_EQ(ur5e.arm_joints.size(), 6u);
}

}  // namespace
}  // namespace tenon::robot
