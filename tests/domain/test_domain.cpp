#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "tenon/core/random.h"
#include "tenon/domain/domain.h"
#include "tenon/domain/robot_collision.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/robot/robot_in_world.h"

namespace tenon::domain {
namespace {

// The chair's domains, built once for the whole test program.
struct Chair {
  scene::Problem problem = io::load_problem(std::string(TENON_SOURCE_DIR) + "/examples/chair.yaml");
  Domains domains = [this] {
    DomainOptions options;
    options.discretization = problem.discretization;
    return build_domains(problem, options);
  }();
};

const Chair& chair() {
  static const Chair instance;
  return instance;
}

TEST(ChairDomains, EveryVariableHasHundredsOfValues) {
  const auto& c = chair();
  ASSERT_EQ(c.domains.variables.size(), 18u);  // 8 picks + 3 + 3 + 4 inputs
  EXPECT_TRUE(c.domains.complete);
  for (const auto& variable : c.domains.variables) {
    SCOPED_TRACE(variable.name);
    EXPECT_GE(variable.values.size(), 100u) << variable.stats.summary();
  }
}

TEST(ChairDomains, RejectionCountsAddUpToTheCandidates) {
  for (const auto& variable : chair().domains.variables) {
    const auto& s = variable.stats;
    std::size_t rejected = s.unreachable_grasps + s.self_collision + s.floor + s.held_assembly;
    for (const auto& [name, count] : s.obstacles) rejected += count;
    for (const auto& [name, count] : s.parts) rejected += count;
    EXPECT_EQ(s.accepted + rejected, s.candidates()) << variable.name;
    EXPECT_EQ(s.accepted, variable.values.size()) << variable.name;
  }
}

TEST(ChairDomains, VariableOfFindsEachVariableByOperationAndInput) {
  const auto& c = chair();
  for (const auto& variable : c.domains.variables) {
    EXPECT_EQ(c.domains.variable_of(variable.operation, variable.input), variable.id)
        << variable.name;
    EXPECT_EQ(c.problem.operation(variable.operation).input(variable.input).assembly,
              variable.assembly);
  }
  const OperationId last(c.problem.operations.size() - 1);
  const InputIndex past(c.problem.operation(last).inputs.size());
  EXPECT_THROW((void)c.domains.variable_of(last, past), std::out_of_range);
}

// Every value puts the gripper on the grasp it claims, inside the joint limits, with the gripper
// closed to that grasp's width.
TEST(ChairDomains, EveryValueRealizesItsGraspWithinLimits) {
  const auto& c = chair();
  const auto& model = *c.problem.team.model;
  const auto world = robot::RobotInWorld::on_floor(model, c.problem.floor_height);
  for (const auto& variable : c.domains.variables) {
    const auto& operation = c.problem.operation(variable.operation);
    const auto& input = operation.input(variable.input);
    const auto& assembly = c.problem.assembly(variable.assembly);
    for (std::size_t k = 0; k < variable.values.size(); k += 7) {
      const Value& value = variable.values[k];
      const scene::PartPlacement* placement = nullptr;
      for (const auto& p : assembly.parts) {
        if (p.part == value.part) placement = &p;
      }
      ASSERT_NE(placement, nullptr) << variable.name << " value " << k;
      const auto& grasp = c.problem.part(value.part).grasps.at(value.grasp.index());
      const Pose expected = operation.X_WO * input.X_OI * placement->X_AP * grasp.X_PG;
      const Pose actual = world.gripper_pose(value.q);
      ASSERT_LT(translation_distance(expected, actual), 1e-7) << variable.name << " value " << k;
      ASSERT_LT(rotation_distance(expected, actual), 1e-7) << variable.name << " value " << k;
      ASSERT_TRUE(model.within_limits(value.q.arm)) << variable.name << " value " << k;
      ASSERT_DOUBLE_EQ(value.q.gripper_opening, grasp.width);
      ASSERT_FALSE(model.self_collides(value.q)) << variable.name << " value " << k;
    }
  }
}

// Brute force: every primitive of every body of one robot against every primitive of every body of
// the other, with poses recomputed from forward kinematics and no bounding-box culling.
bool brute_force_collide(const robot::RobotInWorld& world, const robot::RobotConfiguration& a,
                         const robot::RobotConfiguration& b) {
  std::vector<Pose> X_WA, X_WB;
  world.body_poses(a, X_WA);
  world.body_poses(b, X_WB);
  const auto bodies = world.model().bodies();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const auto& gi = bodies[i].geometry;
    for (std::size_t j = 0; j < bodies.size(); ++j) {
      const auto& gj = bodies[j].geometry;
      for (std::size_t p = 0; p < gi.shapes().size(); ++p) {
        for (std::size_t q = 0; q < gj.shapes().size(); ++q) {
          if (geometry::intersects(gi.shapes()[p], X_WA[i] * gi.primitives()[p].X_FS,
                                   gj.shapes()[q], X_WB[j] * gj.primitives()[q].X_FS)) {
            return true;
          }
        }
      }
    }
  }
  return false;
}

TEST(RobotCollisionQuery, AgreesWithBruteForceFclOnRandomPairs) {
  const auto& c = chair();
  RobotCollisionQuery query(c.domains, *c.problem.team.model);
  const auto world = robot::RobotInWorld::on_floor(*c.problem.team.model, c.problem.floor_height);
  Rng rng(20261214);
  int collisions = 0, checked = 0;
  for (std::size_t o = 0; o < c.domains.of_operation.size(); ++o) {
    const auto& vars = c.domains.of_operation[o];
    if (vars.size() < 2) continue;
    for (int trial = 0; trial < 450; ++trial) {
      const VariableId x = vars[rng.index(vars.size())];
      VariableId y = vars[rng.index(vars.size())];
      if (x == y) continue;
      const auto& vx = c.domains.variable(x);
      const auto& vy = c.domains.variable(y);
      // Half the pairs are chosen among values whose robots' boxes overlap, so that the narrow
      // phase is exercised, not only the broad-phase reject.
      ValueId u(rng.index(vx.values.size())), v(rng.index(vy.values.size()));
      if (trial % 2 == 0) {
        for (int attempt = 0; attempt < 50; ++attempt) {
          if (vx.robot_aabbs[u.index()].overlaps(vy.robot_aabbs[v.index()])) break;
          v = ValueId(rng.index(vy.values.size()));
        }
      }
      const bool expected =
          brute_force_collide(world, vx.values[u.index()].q, vy.values[v.index()].q);
      ASSERT_EQ(query.collide(x, u, y, v), expected)
          << "operation " << o << " x " << x << " u " << u << " y " << y << " v " << v;
      // Asked again, in the other order, the memo must give the same answer.
      ASSERT_EQ(query.collide(y, v, x, u), expected);
      collisions += expected;
      ++checked;
    }
  }
  EXPECT_GT(checked, 800);
  EXPECT_GT(collisions, 50) << "the sample must contain real collisions";
  EXPECT_LT(collisions, checked - 50) << "and real near misses";
  EXPECT_GT(query.statistics().memo_hits, 0u);
  EXPECT_GT(query.statistics().narrow_phase_queries, 0u);
}

TEST(Domains, BuildingIsDeterministicAndIndependentOfThreads) {
  const auto& c = chair();
  DomainOptions options;
  options.discretization = c.problem.discretization;
  options.threads = 1;
  const Domains single = build_domains(c.problem, options);
  ASSERT_EQ(single.variables.size(), c.domains.variables.size());
  for (std::size_t i = 0; i < single.variables.size(); ++i) {
    const auto& a = single.variables[i].values;
    const auto& b = c.domains.variables[i].values;
    ASSERT_EQ(a.size(), b.size()) << single.variables[i].name;
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(a[k].grasp, b[k].grasp);
      ASSERT_EQ(a[k].q.base.x, b[k].q.base.x);
      ASSERT_EQ(a[k].q.base.yaw, b[k].q.base.yaw);
      ASSERT_EQ(a[k].q.arm.values, b[k].q.arm.values);
    }
  }
}

TEST(Domains, AnExpiredStopConditionStopsBuildingAndSaysSo) {
  const auto& c = chair();
  DomainOptions options;
  options.discretization = c.problem.discretization;
  options.stop = stop_after(0.0);
  const Domains stopped = build_domains(c.problem, options);
  EXPECT_FALSE(stopped.complete);
  EXPECT_LT(stopped.total_values(), c.domains.total_values());
}

// An operation out of every robot's reach has an empty domain, and the summary says why.
TEST(Domains, UnreachableOperationExplainsItsEmptyDomain) {
  const std::string text = R"(
tenon: 1
name: unreachable
robots: {model: youbot, count: 1}
parts:
  - name: block
    shapes: [{box: [0.015, 0.05, 0.05]}]
operations:
  - {name: pick_high, pick: block, pose: {xyz: [0, 0, 1.5]}}
)";
  const auto problem = io::load_problem_from_string(text, "unreachable.yaml");
  DomainOptions options;
  options.discretization = problem.discretization;
  const Domains domains = build_domains(problem, options);
  ASSERT_EQ(domains.empty_variables().size(), 1u);
  const auto& stats = domains.variables[0].stats;
  EXPECT_EQ(stats.unreachable_grasps, stats.grasps);
  EXPECT_NE(stats.summary().find("0 of "), std::string::npos) << stats.summary();
  EXPECT_NE(stats.summary().find("out of reach"), std::string::npos) << stats.summary();
}

// A robot through an obstacle is rejected and counted under that obstacle's name.
TEST(Domains, ObstacleRejectionsAreCountedByName) {
  const auto& c = chair();
  const auto wall = c.problem.find_operation("attach_back");
  ASSERT_TRUE(wall);
  std::size_t wall_hits = 0;
  for (const VariableId x : c.domains.of_operation[wall->index()]) {
    for (const auto& [name, count] : c.domains.variable(x).stats.obstacles) {
      if (name == "wall") wall_hits += count;
    }
  }
  EXPECT_GT(wall_hits, 1000u);
}

}  // namespace
}  // namespace tenon::domain
