#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <vector>

#include "tenon/geometry/collision.h"
#include "tenon/robot/youbot.h"
#include "tenon/scene/grasps.h"
#include "tenon/scene/problem.h"

namespace tenon::scene {
namespace {

using geometry::Box;
using geometry::CollisionBody;

Part make_part(const std::string& name, const Vec3& box_size, const robot::RobotModel& model) {
  Part part;
  part.name = name;
  part.shape.primitives = {{Box{box_size}, Pose::Identity(), name}};
  part.body = CollisionBody(name, part.shape.primitives);
  part.grasps = generate_grasps(part.shape, part.body, model.gripper(), {});
  return part;
}

// A bar with a block resting across its middle: the block is too big to grasp and blocks the
// bar's grasps near the middle. Operation 0 holds the bar and the block as two inputs.
Problem bar_and_block() {
  Problem problem;
  problem.name = "bar_and_block";
  problem.team.model = robot::make_youbot();
  problem.team.model_name = "youbot";
  problem.team.count = 2;
  problem.parts.push_back(make_part("bar", Vec3(0.30, 0.02, 0.02), *problem.team.model));
  problem.parts.push_back(make_part("block", Vec3(0.06, 0.06, 0.06), *problem.team.model));

  for (std::size_t p = 0; p < 2; ++p) {
    Assembly single;
    single.name = problem.parts[p].name;
    single.parts = {{.part = PartId(p), .X_AP = Pose::Identity()}};
    single.simple_part = PartId(p);
    problem.assemblies.push_back(single);
  }
  Assembly joined;
  joined.name = "bar_with_block";
  joined.parts = {{.part = PartId(0), .X_AP = Pose::Identity()},
                  {.part = PartId(1), .X_AP = make_pose(Vec3(0.0, 0.0, 0.04))}};
  joined.producer = OperationId(0);
  problem.assemblies.push_back(joined);

  Operation join;
  join.name = "join";
  join.inputs = {{.assembly = AssemblyId(0), .X_OI = Pose::Identity()},
                 {.assembly = AssemblyId(1), .X_OI = make_pose(Vec3(0.0, 0.0, 0.04), rot_z(0.5))}};
  join.output = AssemblyId(2);
  join.X_WO = make_pose(Vec3(1.0, 2.0, 0.3), rot_z(kPi / 2));
  problem.operations.push_back(join);
  problem.assemblies[0].consumer = OperationId(0);
  problem.assemblies[1].consumer = OperationId(0);
  return problem;
}

TEST(Problem, FindsThingsByName) {
  const Problem problem = bar_and_block();
  EXPECT_EQ(problem.find_part("block"), PartId(1));
  EXPECT_EQ(problem.find_assembly("bar_with_block"), AssemblyId(2));
  EXPECT_EQ(problem.find_operation("join"), OperationId(0));
  EXPECT_FALSE(problem.find_part("seat").has_value());
  EXPECT_FALSE(problem.find_assembly("chair").has_value());
  EXPECT_FALSE(problem.find_operation("pick_seat").has_value());
}

TEST(GraspIdentity, OrdersByPartThenGraspAndPrintsBoth) {
  const GraspIdentity a{PartId(1), GraspId(9)};
  const GraspIdentity b{PartId(2), GraspId(0)};
  const GraspIdentity c{PartId(2), GraspId(3)};
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
  EXPECT_EQ(a, (GraspIdentity{PartId(1), GraspId(9)}));
  EXPECT_NE(b, c);
  const std::unordered_set<GraspIdentity> set{a, b, c, GraspIdentity{PartId(9), GraspId(1)}};
  EXPECT_EQ(set.size(), 4u);
  std::ostringstream out;
  out << a;
  EXPECT_EQ(out.str(), "part 1 grasp 9");
}

TEST(Operation, InputsByIndex) {
  const Problem problem = bar_and_block();
  const Operation& join = problem.operations[0];
  EXPECT_EQ(join.input(InputIndex(1)).assembly, AssemblyId(1));
  EXPECT_THROW((void)join.input(InputIndex(2)), std::out_of_range);
}

TEST(OperationParts, ComposesOperationInputAndPartPoses) {
  const Problem problem = bar_and_block();
  const auto placed = operation_parts(problem, OperationId(0));
  ASSERT_EQ(placed.size(), 2u);
  const Operation& op = problem.operations[0];
  EXPECT_EQ(placed[0].part, PartId(0));
  EXPECT_EQ(placed[0].input, InputIndex(0));
  EXPECT_TRUE(placed[0].X_WP.isApprox(op.X_WO, 1e-12));
  EXPECT_EQ(placed[1].part, PartId(1));
  EXPECT_EQ(placed[1].input, InputIndex(1));
  const Pose expected = make_pose(Vec3(1.0, 2.0, 0.34), rot_z(kPi / 2 + 0.5));
  EXPECT_TRUE(placed[1].X_WP.isApprox(expected, 1e-12));
}

TEST(AssemblyGrasps, SinglePartAssemblyKeepsEveryGrasp) {
  const Problem problem = bar_and_block();
  const auto grasps = assembly_grasps(problem, AssemblyId(0));
  ASSERT_EQ(grasps.size(), problem.parts[0].grasps.size());
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    EXPECT_EQ(grasps[g].grasp, GraspId(g));
    EXPECT_TRUE(grasps[g].X_AG.isApprox(problem.parts[0].grasps[g].X_PG, 1e-12));
  }
}

TEST(AssemblyGrasps, DropsGraspsTheOtherPartBlocks) {
  const Problem problem = bar_and_block();
  ASSERT_TRUE(problem.parts[1].grasps.empty());  // the block is too wide to grasp
  const auto kept = assembly_grasps(problem, AssemblyId(2));
  const auto& bar_grasps = problem.parts[0].grasps;
  ASSERT_FALSE(kept.empty());
  EXPECT_LT(kept.size(), bar_grasps.size());

  const auto& gripper = problem.team.model->gripper();
  const double clearance = GraspGenerationOptions{}.clearance;
  const CollisionBody& block = problem.parts[1].body;
  const Pose X_AB = problem.assemblies[2].parts[1].X_AP;
  std::vector<bool> is_kept(bar_grasps.size(), false);
  for (const AssemblyGrasp& grasp : kept) {
    EXPECT_EQ(grasp.part, PartId(0));
    is_kept[grasp.grasp.index()] = true;
    EXPECT_NEAR(grasp.width, bar_grasps[grasp.grasp.index()].width, 0.0);
  }
  // Checked against the block directly: every kept grasp is clear of it, every dropped one not.
  for (std::size_t g = 0; g < bar_grasps.size(); ++g) {
    const Pose& X_AG = bar_grasps[g].X_PG;  // the bar sits at the assembly origin
    const CollisionBody fingers("fingers", gripper.fingers(bar_grasps[g].width + 2 * clearance));
    const CollisionBody palm("palm", gripper.palm);
    const bool blocked =
        geometry::intersects(fingers, X_AG, block, X_AB) ||
        geometry::intersects(palm, X_AG * make_pose(Vec3(0, 0, clearance)), block, X_AB);
    EXPECT_EQ(is_kept[g], !blocked) << "grasp " << g;
  }
}

TEST(AssemblyGrasps, NeedsARobotModel) {
  Problem problem = bar_and_block();
  problem.team.model = nullptr;
  EXPECT_THROW(assembly_grasps(problem, AssemblyId(2)), Error);
}

}  // namespace
}  // namespace tenon::scene
