// The exact planner, with its warm start (the anytime planner first) and without it (the
// elimination alone): the same plan with any thread count, a proven lower bound when stopped
// early, and the regrasp-cost minimum of the weighted problems checked against the naive planner.

#include <gtest/gtest.h>

#include <tuple>

#include "planners/budget.h"
#include "planners/small_problems.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/planner.h"

namespace tenon::planners {
namespace {

using tenon::testing::data_file;
using tenon::testing::loaded;
using tenon::testing::solve_within;

constexpr std::uint64_t kFinishCalls = 100000;

std::vector<std::string> problems() {
  auto names = tenon::testing::small_problem_names();
  names.push_back("small_tight_weighted");
  names.push_back("small_chain_weighted");
  return names;
}

// A problem, and the warm start's passes (0: the elimination alone).
using ExactCase = std::tuple<std::string, std::uint64_t>;

class Exact : public ::testing::TestWithParam<ExactCase> {
 protected:
  const tenon::testing::LoadedProblem& p() const {
    return loaded(data_file(std::get<0>(GetParam()) + ".yaml"));
  }
  [[nodiscard]] PlannerOptions options(int threads) const {
    PlannerOptions options;
    options.threads = threads;
    options.warm_start_passes = std::get<1>(GetParam());
    return options;
  }

  PlannerResult solve(int threads, PlannerBudget budget = {.solver_calls = kFinishCalls}) const {
    GraspCsp csp(p().problem, p().domains);
    return solve_within(*make_planner(kExactPlanner), csp, options(threads), {.budget = budget});
  }
};

TEST_P(Exact, ThreadsDoNotChangeThePlan) {
  const PlannerResult one = solve(1);
  const PlannerResult two = solve(2);
  const PlannerResult four = solve(4);
  ASSERT_TRUE(one.best.has_value());
  EXPECT_TRUE(one.optimal);
  EXPECT_EQ(one.best, two.best);
  EXPECT_EQ(one.best, four.best);
  EXPECT_EQ(one.regrasp_cost, four.regrasp_cost);
  EXPECT_EQ(one.lower_bound, one.regrasp_cost);
  // The label queries run in fixed batches: the work does not depend on the threads either.
  EXPECT_EQ(one.solver_calls, two.solver_calls);
  EXPECT_EQ(one.solver_calls, four.solver_calls);
}

// Parallel searches are counted at the end of their batch, so a stop on counted work falls at the
// same point for every thread count.
TEST_P(Exact, AWorkBudgetStopsAtTheSamePointWithAnyThreads) {
  const PlannerResult full = solve(1);
  for (std::uint64_t calls = 1; calls < full.solver_calls; calls += 1 + calls / 2) {
    SCOPED_TRACE("budget of " + std::to_string(calls) + " searches");
    const PlannerResult one = solve(1, {.solver_calls = calls});
    const PlannerResult two = solve(2, {.solver_calls = calls});
    EXPECT_EQ(one.stopped_by, two.stopped_by);
    EXPECT_EQ(one.solver_calls, two.solver_calls);
    EXPECT_EQ(one.best, two.best);
    EXPECT_EQ(one.lower_bound, two.lower_bound);
  }
}

// The robot-robot questions the planner asks through its compatibility rows join the collision
// query's statistics, so that benchmarks compare them with the other planners'.
TEST_P(Exact, CountsItsCollisionQueries) {
  GraspCsp csp(p().problem, p().domains);
  const PlannerResult result = solve_within(*make_planner(kExactPlanner), csp, options(1),
                                            {.budget = {.solver_calls = kFinishCalls}});
  ASSERT_TRUE(result.optimal);
  const auto& statistics = csp.collision_query().statistics();
  bool joined = false;  // whether some operation has two robots to compare
  for (std::size_t o = 0; o < p().problem.operations.size(); ++o) {
    joined = joined || csp.operation_variables(OperationId(o)).size() > 1;
  }
  if (joined) {
    EXPECT_GT(statistics.queries, 0U);
  }
  EXPECT_EQ(statistics.queries, statistics.broad_phase_rejects + statistics.narrow_phase_queries +
                                    statistics.memo_hits);
}

TEST_P(Exact, EqualsTheNaivePlannersCost) {
  const PlannerResult exact = solve(1);
  GraspCsp csp(p().problem, p().domains);
  const PlannerResult naive = solve_within(*make_planner(kNaivePlanner), csp, {.seed = 1},
                                           {.budget = {.solver_calls = kFinishCalls}});
  ASSERT_EQ(naive.stopped_by, StopReason::kCompleted);
  EXPECT_EQ(exact.regrasp_cost, naive.regrasp_cost);
  // With unequal costs (a free regrasp) plans of the least cost may differ in their count.
  if (csp.uniform_costs()) {
    EXPECT_EQ(exact.regrasps, naive.regrasps);
  }
}

// Stopped after each number of searches in turn: the plan (once there is one) costs at least the
// optimum and the lower bound at most, and `optimal` is set only on a finished run.
TEST_P(Exact, StoppedEarlyTheBoundIsProven) {
  const PlannerResult full = solve(1);
  ASSERT_TRUE(full.optimal);
  const double optimum = full.regrasp_cost;
  int stopped = 0;
  for (std::uint64_t calls = 1; calls < full.solver_calls; calls += 1 + calls / 4) {
    SCOPED_TRACE("stopped after " + std::to_string(calls) + " searches");
    const PlannerResult run = solve(1, {.solver_calls = calls});
    if (run.stopped_by != StopReason::kBudget) continue;
    ++stopped;
    if (run.regrasp_cost != 0.0) {
      EXPECT_FALSE(run.optimal);
    }
    // Recorded from the start: 0 until the elimination proves more.
    ASSERT_TRUE(run.lower_bound.has_value());
    EXPECT_GE(*run.lower_bound, 0.0);
    EXPECT_LE(*run.lower_bound, optimum);
    if (run.best) {
      EXPECT_GE(run.regrasp_cost, optimum);
    }
  }
  EXPECT_GT(stopped, 0);
}

INSTANTIATE_TEST_SUITE_P(SmallProblems, Exact,
                         ::testing::Combine(::testing::ValuesIn(problems()),
                                            ::testing::Values(std::uint64_t{0}, std::uint64_t{2})),
                         [](const auto& info) {
                           return std::get<0>(info.param) + (std::get<1>(info.param) == 0
                                                                 ? "_elimination_alone"
                                                                 : "_warm_start");
                         });

}  // namespace
}  // namespace tenon::planners
