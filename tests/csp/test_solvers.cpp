#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "random_csp.h"
#include "tenon/core/error.h"
#include "tenon/csp/backtracking.h"
#include "tenon/csp/enumerate.h"
#include "tenon/csp/min_conflicts.h"
#include "tenon/csp/value_scores.h"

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
           true},
          {"backtracking least-constraining", backtracking, ValueOrder::kScored},
          {"complete_local_search least-constraining label-AC", complete_local_search,
           ValueOrder::kScored, true}};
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
      std::optional<ValueScores> scores;
      if (solver.order == ValueOrder::kScored) {
        scores = least_constraining_scores(csp->model, csp->spec.free, 3, rng, nullptr);
        ASSERT_TRUE(scores.has_value());
        csp->spec.value_scores = &*scores;
      }
      const std::size_t count = csp->count_solutions();
      const std::uint64_t calls_before = csp->oracle->calls();
      const SearchOutcome outcome = solver.solve(csp->model, csp->spec, rng);
      EXPECT_EQ(outcome.stats.oracle_checks, csp->oracle->calls() - calls_before);
      ASSERT_NO_FATAL_FAILURE(
          testing::expect_complete_answer(*csp, outcome, count, satisfiable, infeasible));
      if (count > 0) {
        ASSERT_TRUE(check_assignment(csp->model, outcome.assignment, csp->spec.imposed).none());
      }
    }
  }
  // The generator must produce both kinds in earnest, or the comparison proves little.
  EXPECT_GT(satisfiable, kRandomInstances);
  EXPECT_GT(infeasible, kRandomInstances / 2);
}

// Propagation alone proves infeasibility only of infeasible problems, and proves it of some.
TEST(Propagation, RefutesOnlyInfeasibleProblems) {
  for (const bool labels_only : {true, false}) {
    int refuted = 0;
    int infeasible = 0;
    for (int seed = 0; seed < kRandomInstances; ++seed) {
      SCOPED_TRACE("labels only " + std::to_string(labels_only) + ", seed " + std::to_string(seed));
      Rng rng(static_cast<std::uint64_t>(seed));
      auto csp = make_random_csp(rng);
      const std::size_t count = csp->count_solutions();
      const std::uint64_t calls_before = csp->oracle->calls();
      const bool refutes = refuted_by_propagation(csp->model, csp->spec, labels_only);
      if (labels_only) {
        EXPECT_EQ(csp->oracle->calls(), calls_before);
      }
      if (refutes) {
        ++refuted;
        ASSERT_EQ(count, 0u);
      }
      infeasible += count == 0;
    }
    EXPECT_GT(refuted, 0);
    EXPECT_LT(refuted, infeasible);  // propagation is not a complete solver
  }
}

// Imposed constraints only ask for equal labels, so on labels alone propagation is complete:
// it refutes exactly the instances that have no solution once their hard constraints are
// dropped (the judge counts those from its own tables).
TEST(Propagation, OnLabelsAloneRefutesExactlyWhatTheHardConstraintsDoNotDecide) {
  int refuted = 0;
  int kept = 0;
  for (int seed = 0; seed < kRandomInstances; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(static_cast<std::uint64_t>(seed));
    auto csp = make_random_csp(rng, {.min_variables = 2, .max_domain = 4});
    csp->edges.clear();
    const bool solvable_on_labels = csp->count_solutions() > 0;
    const std::uint64_t calls_before = csp->oracle->calls();
    const bool refutes = refuted_by_propagation(csp->model, csp->spec, /*labels_only=*/true);
    EXPECT_EQ(csp->oracle->calls(), calls_before);
    EXPECT_EQ(refutes, !solvable_on_labels);
    refuted += refutes ? 1 : 0;
    kept += refutes ? 0 : 1;
  }
  EXPECT_GT(refuted, kRandomInstances / 20);
  EXPECT_GT(kept, kRandomInstances / 20);
}

// x: value 0 fits everything, value 1 nothing, value 2 only y. z is left out of the scoring.
TEST(ValueScores, CountConflictsWithSampledValuesOfScoredNeighbours) {
  Model model;
  const VariableId x = model.add_variable(3);
  const VariableId y = model.add_variable(5);
  const VariableId z = model.add_variable(4);
  auto rule = std::make_shared<FunctionOracle>([&](VariableId a, ValueId u, VariableId b, ValueId) {
    EXPECT_EQ(a, x);
    if (u.value() == 0) return true;
    if (u.value() == 1) return false;
    return b == y;
  });
  model.add_hard_constraint(x, y, rule);
  model.add_hard_constraint(x, z, rule);
  Rng rng(5);
  const std::vector<VariableId> all{x, y, z};
  const auto scores = least_constraining_scores(model, all, 6, rng, nullptr);
  ASSERT_TRUE(scores.has_value());
  EXPECT_EQ((*scores)[x.index()], (std::vector<std::uint32_t>{0, 12, 6}));
  ASSERT_EQ((*scores)[y.index()].size(), 5u);
  ASSERT_EQ((*scores)[z.index()].size(), 4u);
  const std::vector<VariableId> without_z{x, y};
  const auto partial = least_constraining_scores(model, without_z, 6, rng, nullptr);
  ASSERT_TRUE(partial.has_value());
  EXPECT_EQ((*partial)[x.index()], (std::vector<std::uint32_t>{0, 6, 0}));
  EXPECT_TRUE((*partial)[z.index()].empty());
  EXPECT_FALSE(least_constraining_scores(model, all, 6, rng, stop_after(0.0)).has_value());
}

TEST(ValueScores, ScoredOrderTriesTheLowestScoreFirst) {
  Model model;
  const VariableId x = model.add_variable(6);
  SearchSpec spec;
  spec.free = {x};
  spec.value_order = ValueOrder::kScored;
  const ValueScores scores{{5, 4, 9, 1, 7, 3}};
  spec.value_scores = &scores;
  Rng rng(1);
  const SearchOutcome outcome = backtracking(model, spec, rng);
  ASSERT_TRUE(outcome.solved());
  EXPECT_EQ(outcome.assignment.value(x), ValueId(3));
  const ValueScores wrong_size{{1, 2}};
  spec.value_scores = &wrong_size;
  EXPECT_THROW(backtracking(model, spec, rng), Error);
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
  auto last_pair =
      std::make_shared<FunctionOracle>([](VariableId, ValueId u, VariableId, ValueId v) {
        return u.value() == 19 && v.value() == 19;
      });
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

TEST(MinConflicts, PreferenceNeverBreaksCorrectness) {
  constexpr std::uint64_t kBudget = 500;
  int satisfiable = 0;
  int solved = 0;
  for (int seed = 0; seed < kRandomInstances; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(static_cast<std::uint64_t>(seed));
    auto csp = make_random_csp(rng);
    csp->spec.node_budget = kBudget;
    const auto scores = least_constraining_scores(csp->model, csp->spec.free, 3, rng, nullptr);
    ASSERT_TRUE(scores.has_value());
    const std::size_t count = csp->count_solutions();
    const SearchOutcome outcome =
        min_conflicts(csp->model, csp->spec, rng, {.preference = &*scores});
    if (count > 0) ++satisfiable;
    if (check_min_conflicts_outcome(*csp, outcome, count, kBudget)) ++solved;
  }
  EXPECT_GE(solved, satisfiable * 9 / 10) << solved << " of " << satisfiable << " solved";
}

// Aligned starts from no values and from random values of the free variables (so that classes
// of imposed constraints start out disagreeing): only the start differs, never the correctness.
TEST(MinConflicts, AlignedStartNeverBreaksCorrectness) {
  constexpr std::uint64_t kBudget = 500;
  for (const bool random_start : {false, true}) {
    int satisfiable = 0;
    int solved = 0;
    for (int seed = 0; seed < kRandomInstances; ++seed) {
      SCOPED_TRACE(std::string(random_start ? "random" : "empty") + " start, seed " +
                   std::to_string(seed));
      Rng rng(static_cast<std::uint64_t>(seed));
      auto csp = make_random_csp(rng);
      csp->spec.node_budget = kBudget;
      const std::size_t count = csp->count_solutions();
      SearchSpec spec = csp->spec;
      if (random_start) {
        for (VariableId x : spec.free) {
          if (csp->model.domain_size(x) > 0)
            spec.given.assign(x, ValueId(rng.index(csp->model.domain_size(x))));
        }
      }
      const SearchOutcome outcome =
          min_conflicts(csp->model, spec, rng, {.random_walk = 0.1, .align_labels = true});
      if (count > 0) ++satisfiable;
      if (check_min_conflicts_outcome(*csp, outcome, count, kBudget)) ++solved;
    }
    EXPECT_GE(solved, satisfiable * 9 / 10) << solved << " of " << satisfiable << " solved";
  }
}

// A chain of five variables that imposed constraints make share one label, starting on labels
// 0 and 1, where only label 2 is free of conflicts with the fixed neighbours. Repair steps change
// one variable each, so plain min-conflicts needs at least five; the aligned start needs none.
TEST(MinConflicts, AlignedStartMovesAChainOntoTheLabelWithFewestConflicts) {
  constexpr int kChain = 5;
  Model model;
  // Two values per label: label l is values 2l and 2l + 1.
  const std::vector<std::int64_t> labels{0, 0, 1, 1, 2, 2, 3, 3};
  // Only the second value of label 2 (value 5) goes with the fixed neighbour.
  auto only_value_5 = std::make_shared<FunctionOracle>(
      [](VariableId, ValueId u, VariableId, ValueId) { return u.value() == 5; });
  SearchSpec spec;
  std::vector<VariableId> chain;
  for (int i = 0; i < kChain; ++i) {
    chain.push_back(model.add_variable(labels));
    const VariableId fixed = model.add_variable(std::vector<std::int64_t>{9});
    model.add_hard_constraint(chain.back(), fixed, only_value_5);
    spec.free.push_back(chain.back());
  }
  spec.given = Assignment(model.num_variables());
  for (int i = 0; i < kChain; ++i) {
    spec.given.assign(VariableId(static_cast<std::size_t>(2 * i + 1)), ValueId(std::size_t{0}));
    spec.given.assign(chain[static_cast<std::size_t>(i)],
                      ValueId(i < 3 ? std::size_t{0} : std::size_t{2}));
  }
  for (int i = 0; i + 1 < kChain; ++i) {
    spec.imposed.push_back(model.add_soft_constraint(chain[static_cast<std::size_t>(i)],
                                                     chain[static_cast<std::size_t>(i + 1)]));
  }
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    Rng rng(seed);
    spec.node_budget = kChain - 1;
    const SearchOutcome plain = min_conflicts(model, spec, rng);
    EXPECT_FALSE(plain.solved());
    const SearchOutcome aligned = min_conflicts(model, spec, rng, {.align_labels = true});
    ASSERT_TRUE(aligned.solved());
    EXPECT_EQ(aligned.stats.nodes, 0u);
    for (VariableId x : chain) EXPECT_EQ(aligned.assignment.value(x), ValueId(5));
    spec.node_budget = 1000;
    EXPECT_TRUE(min_conflicts(model, spec, rng).solved());
  }
}

// A fixed neighbour of the class decides the label: the start solves it, with no repair step.
TEST(MinConflicts, AlignedStartTakesTheLabelAFixedNeighbourDemands) {
  Model model;
  const std::vector<std::int64_t> labels{0, 1, 2};
  const VariableId a = model.add_variable(labels);
  const VariableId b = model.add_variable(labels);
  const VariableId fixed = model.add_variable(labels);
  SearchSpec spec;
  spec.free = {a, b};
  spec.imposed = {model.add_soft_constraint(a, b), model.add_soft_constraint(b, fixed)};
  spec.given = Assignment(model.num_variables());
  spec.given.assign(a, ValueId(std::size_t{0}));
  spec.given.assign(b, ValueId(std::size_t{0}));
  spec.given.assign(fixed, ValueId(std::size_t{1}));
  spec.node_budget = 1000;
  Rng rng(3);
  const SearchOutcome aligned = min_conflicts(model, spec, rng, {.align_labels = true});
  ASSERT_TRUE(aligned.solved());
  EXPECT_EQ(aligned.stats.nodes, 0u);
  EXPECT_EQ(aligned.assignment.value(a), ValueId(1));
  EXPECT_EQ(aligned.assignment.value(b), ValueId(1));
}

// With no conflicts to tell values apart, the preferred value is taken.
TEST(MinConflicts, PrefersTheLowestScoreAmongFewestConflicts) {
  Model model;
  const VariableId x = model.add_variable(5);
  const VariableId y = model.add_variable(4);
  auto only_odd_x = std::make_shared<FunctionOracle>(
      [](VariableId, ValueId u, VariableId, ValueId) { return u.value() % 2 == 1; });
  model.add_hard_constraint(x, y, only_odd_x);
  SearchSpec spec;
  spec.free = {x, y};
  spec.node_budget = 100;
  // x's best score is on value 0, which conflicts; among the conflict-free odd values 3 wins.
  const ValueScores scores{{0, 6, 2, 1, 5}, {3, 3, 0, 3}};
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Rng rng(seed);
    const SearchOutcome outcome = min_conflicts(model, spec, rng, {.preference = &scores});
    ASSERT_TRUE(outcome.solved());
    EXPECT_EQ(outcome.assignment.value(y), ValueId(2));
    EXPECT_EQ(outcome.assignment.value(x), ValueId(3));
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
