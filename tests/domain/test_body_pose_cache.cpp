#include <gtest/gtest.h>

#include <map>

#include "tenon/core/random.h"
#include "tenon/domain/body_pose_cache.h"
#include "tenon/domain/robot_collision.h"
#include "tenon/io/problem_yaml.h"

namespace tenon::domain {
namespace {

struct Stairs {
  scene::Problem problem =
      io::load_problem(std::string(TENON_SOURCE_DIR) + "/examples/stairs-4.yaml");
  Domains domains = build_domains(problem, DomainOptions{});
};

const Stairs& stairs() {
  static const Stairs instance;
  return instance;
}

void expect_same_bodies(const robot::WorldBodies& a, const robot::WorldBodies& b) {
  ASSERT_EQ(a.X_WB.size(), b.X_WB.size());
  for (std::size_t i = 0; i < a.X_WB.size(); ++i) {
    EXPECT_EQ(a.X_WB[i].matrix(), b.X_WB[i].matrix());
    EXPECT_EQ(a.body_aabbs[i].min, b.body_aabbs[i].min);
    EXPECT_EQ(a.body_aabbs[i].max, b.body_aabbs[i].max);
  }
  EXPECT_EQ(a.robot_aabb.min, b.robot_aabb.min);
  EXPECT_EQ(a.robot_aabb.max, b.robot_aabb.max);
}

TEST(BodyPoseCache, PosesEveryValueAsDomainBuildingDidWhateverTheCapacity) {
  const auto& s = stairs();
  const auto& model = *s.problem.team.model;
  const auto world = robot::RobotInWorld::on_floor(model, s.problem.floor_height);
  BodyPoseCache small(s.domains, model, 2);
  Rng rng(7);
  robot::WorldBodies expected;
  for (int trial = 0; trial < 300; ++trial) {
    const auto& variable = s.domains.variables[rng.index(s.domains.variables.size())];
    const ValueId u(rng.index(variable.values.size()));
    world.world_bodies(variable.values[u.index()].q, expected);
    expect_same_bodies(small.bodies(variable.id, u), expected);
    // The box the domain keeps is the one the cache recomputes.
    EXPECT_EQ(small.bodies(variable.id, u).robot_aabb.min, variable.robot_aabbs[u.index()].min);
  }
  EXPECT_LE(small.size(), 2u);
}

TEST(BodyPoseCache, StandsTheRobotsOnTheDomainsFloor) {
  const auto& s = stairs();
  Domains lifted = s.domains;
  lifted.floor_height = s.problem.floor_height + 0.25;
  BodyPoseCache on_floor(s.domains, *s.problem.team.model);
  BodyPoseCache raised(lifted, *s.problem.team.model);
  const VariableId x = s.domains.variables.front().id;
  const auto& low = on_floor.bodies(x, ValueId(0));
  const auto& high = raised.bodies(x, ValueId(0));
  for (std::size_t b = 0; b < low.X_WB.size(); ++b) {
    EXPECT_DOUBLE_EQ(high.X_WB[b].translation().z(), low.X_WB[b].translation().z() + 0.25);
  }
}

TEST(BodyPoseCache, KeepsTheMostRecentlyUsedValues) {
  const auto& s = stairs();
  const VariableId x = s.domains.variables.front().id;
  ASSERT_GE(s.domains.variable(x).values.size(), 4u);
  BodyPoseCache cache(s.domains, *s.problem.team.model, 3);
  for (std::size_t u = 0; u < 3; ++u) (void)cache.bodies(x, ValueId(u));
  EXPECT_EQ(cache.misses(), 3u);
  (void)cache.bodies(x, ValueId(0));  // 0 becomes the most recent; 1 the least
  EXPECT_EQ(cache.misses(), 3u);
  (void)cache.bodies(x, ValueId(3));  // evicts 1
  EXPECT_EQ(cache.misses(), 4u);
  (void)cache.bodies(x, ValueId(0));
  (void)cache.bodies(x, ValueId(2));
  EXPECT_EQ(cache.misses(), 4u);
  (void)cache.bodies(x, ValueId(1));
  EXPECT_EQ(cache.misses(), 5u);
  EXPECT_EQ(cache.size(), 3u);
}

TEST(BodyPoseCache, CollisionAnswersDoNotDependOnTheCapacity) {
  const auto& s = stairs();
  const auto& model = *s.problem.team.model;
  RobotCollisionQuery roomy(s.domains, model);
  RobotCollisionQuery tight(s.domains, model, 2);
  Rng rng(11);
  int collisions = 0;
  for (const auto& variables : s.domains.of_operation) {
    if (variables.size() < 2) continue;
    const auto& vx = s.domains.variable(variables[0]);
    const auto& vy = s.domains.variable(variables[1]);
    for (int trial = 0; trial < 400; ++trial) {
      const ValueId u(rng.index(vx.values.size())), v(rng.index(vy.values.size()));
      const bool answer = roomy.collide(vx.id, u, vy.id, v);
      ASSERT_EQ(tight.collide_uncached(vx.id, u, vy.id, v), answer);
      ASSERT_EQ(tight.collide(vy.id, v, vx.id, u), answer);
      collisions += answer;
    }
  }
  EXPECT_GT(collisions, 0);
  EXPECT_GT(tight.body_poses().misses(), roomy.body_poses().misses());
}

// The collision memo's open-addressing table against std::map: random cells, repeats, growth
// well past its first size, and a clear.
TEST(SparseAnswers, AnswersAsAMapDoesThroughGrowthAndClear) {
  SparseAnswers table;
  std::map<std::uint64_t, bool> oracle;
  Rng rng(11);
  for (int round = 0; round < 2; ++round) {
    for (int i = 0; i < 20000; ++i) {
      // Small and huge cells, many repeated, so hits, misses and collisions all occur.
      const std::uint64_t cell =
          rng.below(2) == 0 ? rng.below(5000) : (std::uint64_t{1} << 40) + rng.below(1U << 30);
      const bool collide = rng.below(2) == 1;
      const bool is_new = oracle.emplace(cell, collide).second;
      EXPECT_EQ(table.insert(cell, collide), is_new);
      const std::uint64_t probe = rng.below(6000);
      const auto known = oracle.find(probe);
      const std::optional<bool> found = table.find(probe);
      ASSERT_EQ(found.has_value(), known != oracle.end()) << probe;
      if (found) {
        EXPECT_EQ(*found, known->second);
      }
    }
    EXPECT_EQ(table.size(), oracle.size());
    for (const auto& [cell, collide] : oracle) ASSERT_EQ(table.find(cell), collide);
    EXPECT_GE(table.bytes(), 2 * table.size() * sizeof(std::uint64_t));
    table.clear();
    oracle.clear();
    EXPECT_EQ(table.size(), 0u);
    EXPECT_EQ(table.bytes(), 0u);
    EXPECT_FALSE(table.find(0).has_value());
  }
}

}  // namespace
}  // namespace tenon::domain
