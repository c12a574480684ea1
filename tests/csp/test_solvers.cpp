#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "random_csp.h"
#include "tenon/core/error.h"
#include "tenon/csp/backtracking.h"
#include "tenon/csp/enumerate.h"
#include "tenon/csp/min_conflicts.h"

namespace tenon::csp {
namespace {

using testing::make_random_csp;
using testing::RandomCsp;

using Solver = std::function<SearchOutcome(const Model&, const SearchSpec&, Rng&)>;

struct NamedSolver {
  std::string name;
  Solver solve;
  ValueOrder order;
  bool label_arc_consistency = false;
};

std::vector<NamedSolver> complete_solvers() {
  return {{"backtracking", backtracking, ValueOrder::kDomain},
          {"backtracking shuffled", backtracking, ValueOrder::kShuffled},
          {"complete_local_search", complete_local_search, ValueOrder::kDomain},
          {"complete_local_search shuffled", complete_local_search, ValueOrder::kShuffled},
          {"backtracking label-AC", backtracking, ValueOrder::kDomain, true},
          {"complete_local_search shuffled label-AC", complete_local_search, ValueOrder::kShuffled,
           true}};
}

constexpr int kRandomInstances = 600;

TEST(BruteForce, EnumeratorAgreesWithTheTablesOnRandomCsps) {
  for (int seed = 0; seed < kRandomInstances; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(static_cast<std::uint64_t>(seed));
    const auto csp = make_random_csp(rng);
    const auto solutions = enumerate_solutions(csp->model, csp->spec);
    ASSERT_EQ(solutions.size(), csp->count_solutions());
    for (const Assignment& solution : solutions) {
      ASSERT_TRUE(csp->solves(solution));
      ASSERT_TRUE(check_assignment(csp->model, solution, csp->spec.imposed).none());
    }
    if (!solutions.empty()) {
      EXPECT_EQ(enumerate_solutions(csp->model, csp->spec, 1).size(), 1u);
    }
  }
}

TEST(BruteForce, RefusesProblemsTooLargeToEnumerate) {
  Model model;
  SearchSpec spec;
  for (int i = 0; i < 8; ++i) spec.free.push_back(model.add_variable(10));
  EXPECT_THROW(enumerate_solutions(model, spec), Error);
}

TEST(CompleteSolvers, FindASolutionExactlyWhenBruteForceDoes) {
  int satisfiable = 0;
  int infeasible = 0;
  for (const NamedSolver& solver : complete_solvers()) {
    for (int seed = 0; seed < kRandomInstances; ++seed) {
      SCOPED_TRACE(solver.name + ", seed " + std::to_string(seed));
      Rng rng(static_cast<std::uint64_t>(seed));
      auto csp = make_random_csp(rng);
      csp->spec.value_order = solver.order;
      csp->spec.label_arc_consistency = solver.label_arc_consistency;
      const std::size_t count = csp->count_solutions();
      const std::uint64_t calls_before = csp->oracle->calls();
      const SearchOutcome outcome = solver.solve(csp->model, csp->spec, rng);
      EXPECT_EQ(outcome.stats.oracle_checks, csp->oracle->calls() - calls_before);
      if (count > 0) {
        ++satisfiable;
        ASSERT_EQ(outcome.status, SearchStatus::kSolved);
        EXPECT_EQ(outcome.stop_reason, StopReason::kCompleted);
        ASSERT_TRUE(csp->solves(outcome.assignment));
        ASSERT_TRUE(check_assignment(csp->model, outcome.assignment, csp->spec.imposed).none());
      } else {
        ++infeasible;
        ASSERT_EQ(outcome.status, SearchStatus::kInfeasible);
        EXPECT_EQ(outcome.assignment, csp->spec.given);
      }
    }
  }
  // The generator must produce both kinds in earnest, or the comparison proves little.
  EXPECT_GT(satisfiable, kRandomInstances);
  EXPECT_GT(infeasible, kRandomInstances / 2);
}

// Two variables joined only by an imposed soft constraint whose labels never meet: label arc
// consistency proves it at the root, forward checking only after refuting every value.
TEST(CompleteSolvers, LabelArcConsistencyRefutesDisjointLabelsWithoutSearch) {
  Model model;
  std::vector<std::int64_t> left, right;
  for (int v = 0; v < 50; ++v) {
    left.push_back(v);
    right.push_back(100 + v);
  }
  const VariableId a = model.add_variable(left);
  const VariableId b = model.add_variable(right);
  const VariableId c = model.add_variable(30);
  auto free_pairs = std::make_shared<FunctionOracle>(
      [](VariableId, ValueId, VariableId, ValueId) { return true; });
  model.add_hard_constraint(a, c, free_pairs);
  SearchSpec spec;
  spec.free = {a, b, c};
  spec.imposed = {model.add_soft_constraint(a, b)};
  Rng rng(3);
  const SearchOutcome plain = backtracking(model, spec, rng);
  spec.label_arc_consistency = true;
  const SearchOutcome with_ac = backtracking(model, spec, rng);
  EXPECT_EQ(plain.status, SearchStatus::kInfeasible);
  EXPECT_EQ(with_ac.status, SearchStatus::kInfeasible);
  EXPECT_EQ(with_ac.stats.nodes, 0u);
  EXPECT_GE(plain.stats.nodes, 50u);
}

TEST(CompleteSolvers, IndependentGroupsAreSolvedApart) {
  // Two groups: {a, b} unsatisfiable, {c, d} satisfiable only late in value order. Solving them
  // together would retry c and d for every value of a; apart, the failure is found once.
  Model model;
  const VariableId c = model.add_variable(20);
  const VariableId d = model.add_variable(20);
  const VariableId a = model.add_variable(20);
  const VariableId b = model.add_variable(20);
  auto never = std::make_shared<FunctionOracle>(
      [](VariableId, ValueId, VariableId, ValueId) { return false; });
  auto last_pair = std::make_shared<FunctionOracle>(
      [](VariableId, ValueId u, VariableId, ValueId v) { return u.value() == 19 && v.value() == 19; });
  model.add_hard_constraint(a, b, never);
  model.add_hard_constraint(c, d, last_pair);
  SearchSpec spec;
  spec.free = {c, d, a, b};
  Rng rng(1);
  const SearchOutcome outcome = backtracking(model, spec, rng);
  EXPECT_EQ(outcome.status, SearchStatus::kInfeasible);
  // {c, d} first (lower ids): 20 values of c; then {a, b}: 20 values of a. Together it would be
  // at least 20 x 20.
  EXPECT_LE(outcome.stats.nodes, 60u);
  spec.free = {c, d};
  const SearchOutcome solved = backtracking(model, spec, rng);
  ASSERT_TRUE(solved.solved());
  EXPECT_EQ(solved.assignment.value(c).value(), 19);
  EXPECT_EQ(solved.assignment.value(d).value(), 19);
}

TEST(CompleteSolvers, GeneratorMakesBothKinds) {
  int satisfiable = 0;
  int infeasible = 0;
  for (int seed = 0; seed < kRandomInstances; ++seed) {
    Rng rng(static_cast<std::uint64_t>(seed));
    (make_random_csp(rng)->count_solutions() > 0 ? satisfiable : infeasible)++;
  }
  EXPECT_GT(satisfiable, kRandomInstances / 4);
  EXPECT_GT(infeasible, kRandomInstances / 5);
}

TEST(CompleteSolvers, FindTheFirstSolutionInValueOrder) {
  // With several free variables the variable order decides which solution comes first; with one
  // free variable and domain order it must be the lowest consistent value, whatever was given.
  for (int seed = 0; seed < 200; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(static_cast<std::uint64_t>(seed));
    auto csp = make_random_csp(rng);
    if (csp->spec.free.size() != 1) continue;
    const auto solutions = enumerate_solutions(csp->model, csp->spec, 1);
    const SearchOutcome outcome = backtracking(csp->model, csp->spec, rng);
    if (solutions.empty()) {
      EXPECT_EQ(outcome.status, SearchStatus::kInfeasible);
    } else {
      ASSERT_TRUE(outcome.solved());
      EXPECT_EQ(outcome.assignment, solutions[0]);
    }
  }
}

TEST(CompleteLocalSearch, ReturnsTheGivenValuesWhenTheyAlreadySolve) {
  int checked = 0;
  for (int seed = 0; seed < 300; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(static_cast<std::uint64_t>(seed));
    auto csp = make_random_csp(rng);
    const auto solutions = enumerate_solutions(csp->model, csp->spec);
    if (solutions.empty()) continue;
    // A solution other than the one backtracking would reach first, when there is one.
    csp->spec.given = solutions.back();
    csp->spec.value_order = ValueOrder::kShuffled;
    const SearchOutcome outcome = complete_local_search(csp->model, csp->spec, rng);
    ASSERT_TRUE(outcome.solved());
    EXPECT_EQ(outcome.assignment, solutions.back());
    EXPECT_EQ(outcome.stats.nodes, csp->spec.free.size());
    EXPECT_EQ(outcome.stats.backtracks, 0u);
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

// Checks one min-conflicts outcome against the brute-force count; returns whether it solved.
bool check_min_conflicts_outcome(const RandomCsp& csp, const SearchOutcome& outcome,
                                 std::size_t count, std::uint64_t budget) {
  EXPECT_LE(outcome.stats.nodes, budget);
  switch (outcome.status) {
    case SearchStatus::kSolved:
      EXPECT_GT(count, 0u);
      EXPECT_TRUE(csp.solves(outcome.assignment));
      EXPECT_TRUE(check_assignment(csp.model, outcome.assignment, csp.spec.imposed).none());
      return true;
    case SearchStatus::kInfeasible:
      EXPECT_EQ(count, 0u);
      return false;
    case SearchStatus::kStopped:
      EXPECT_EQ(outcome.stop_reason, StopReason::kBudget);
      EXPECT_EQ(outcome.stats.nodes, budget);
      // The best assignment met keeps the fixed variables.
      for (std::size_t x = 0; x < csp.domain.size(); ++x) {
        if (csp.is_free[x] == 0) {
          EXPECT_EQ(outcome.assignment.value(VariableId(x)), csp.spec.given.value(VariableId(x)));
        }
      }
      return false;
  }
  return false;
}

TEST(MinConflicts, NeverReturnsAnInvalidSolutionAndSolvesMostSatisfiableInstances) {
  constexpr std::uint64_t kBudget = 500;
  for (const double random_walk : {0.0, 0.1}) {
    int satisfiable = 0;
    int solved = 0;
    for (int seed = 0; seed < kRandomInstances; ++seed) {
      SCOPED_TRACE("random walk " + std::to_string(random_walk) + ", seed " + std::to_string(seed));
      Rng rng(static_cast<std::uint64_t>(seed));
      auto csp = make_random_csp(rng);
      csp->spec.node_budget = kBudget;
      const std::size_t count = csp->count_solutions();
      const std::uint64_t calls_before = csp->oracle->calls();
      const SearchOutcome outcome =
          min_conflicts(csp->model, csp->spec, rng, {.random_walk = random_walk});
      EXPECT_EQ(outcome.stats.oracle_checks, csp->oracle->calls() - calls_before);
      if (count > 0) ++satisfiable;
      if (check_min_conflicts_outcome(*csp, outcome, count, kBudget)) ++solved;
    }
    EXPECT_GE(solved, satisfiable * 9 / 10) << solved << " of " << satisfiable << " solved";
  }
}

// Larger instances, too big to enumerate: backtracking says which are satisfiable.
TEST(MinConflicts, RandomWalkLeavesLocalMinimaOnMidSizeInstances) {
  constexpr std::uint64_t kBudget = 5000;
  int satisfiable = 0;
  int solved_plain = 0;
  int solved_walk = 0;
  for (int seed = 0; seed < 100; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(static_cast<std::uint64_t>(seed));
    auto csp = make_random_csp(rng, {.min_variables = 15,
                                     .max_variables = 25,
                                     .min_domain = 4,
                                     .max_domain = 8,
                                     .min_density = 0.2,
                                     .max_density = 0.4,
                                     .min_tightness = 0.1,
                                     .max_tightness = 0.3});
    Rng solver_rng(static_cast<std::uint64_t>(seed));
    if (!backtracking(csp->model, csp->spec, solver_rng).solved()) continue;
    ++satisfiable;
    csp->spec.node_budget = kBudget;
    for (const double random_walk : {0.0, 0.05}) {
      Rng walk_rng(static_cast<std::uint64_t>(seed));
      const SearchOutcome outcome =
          min_conflicts(csp->model, csp->spec, walk_rng, {.random_walk = random_walk});
      if (outcome.solved()) {
        EXPECT_TRUE(csp->solves(outcome.assignment));
        ++(random_walk > 0.0 ? solved_walk : solved_plain);
      }
    }
  }
  EXPECT_GT(satisfiable, 10);
  EXPECT_GE(solved_walk, satisfiable * 9 / 10) << solved_walk << " of " << satisfiable;
  EXPECT_GE(solved_walk, solved_plain) << "plain min-conflicts solved " << solved_plain;
}

TEST(MinConflicts, RejectsARandomWalkProbabilityOutsideZeroToOne) {
  Model model;
  SearchSpec spec;
  spec.free.push_back(model.add_variable(2));
  Rng rng(0);
  EXPECT_THROW(min_conflicts(model, spec, rng, {.random_walk = 1.5}), Error);
  EXPECT_THROW(min_conflicts(model, spec, rng, {.random_walk = -0.1}), Error);
}

}  // namespace
}  // namespace tenon::csp
