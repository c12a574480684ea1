#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "random_csp.h"
#include "tenon/core/error.h"
#include "tenon/core/stop.h"
#include "tenon/csp/backtracking.h"
#include "tenon/csp/min_conflicts.h"

namespace tenon::csp {
namespace {

using Solver = std::function<SearchOutcome(const Model&, const SearchSpec&, Rng&)>;

const std::vector<std::pair<std::string, Solver>>& all_solvers() {
  static const std::vector<std::pair<std::string, Solver>> solvers = {
      {"backtracking", backtracking},
      {"complete_local_search", complete_local_search},
      {"min_conflicts", [](const Model& model, const SearchSpec& spec,
                           Rng& rng) { return min_conflicts(model, spec, rng); }},
      {"min_conflicts with random walk", [](const Model& model, const SearchSpec& spec, Rng& rng) {
         return min_conflicts(model, spec, rng, {.random_walk = 0.1});
       }}};
  return solvers;
}

// `pigeons` variables with `holes` values each, pairwise different: infeasible when there are
// more pigeons than holes, and exponentially hard for backtracking to prove so.
struct Pigeonhole {
  Model model;
  SearchSpec spec;
  std::shared_ptr<std::atomic<std::uint64_t>> calls =
      std::make_shared<std::atomic<std::uint64_t>>(0);

  Pigeonhole(int pigeons, int holes) {
    auto counter = calls;
    auto differ =
        std::make_shared<FunctionOracle>([counter](VariableId, ValueId u, VariableId, ValueId v) {
          counter->fetch_add(1, std::memory_order_relaxed);
          return u != v;
        });
    for (int i = 0; i < pigeons; ++i) {
      spec.free.push_back(model.add_variable(static_cast<std::size_t>(holes)));
    }
    for (int i = 0; i < pigeons; ++i) {
      for (int j = i + 1; j < pigeons; ++j) {
        model.add_hard_constraint(VariableId(std::size_t(i)), VariableId(std::size_t(j)), differ);
      }
    }
  }
};

TEST(Pigeonhole, ProvenInfeasibleWithOneHoleTooFewAndSolvedOtherwise) {
  Rng rng(1);
  Pigeonhole too_many(6, 5);
  const SearchOutcome infeasible = backtracking(too_many.model, too_many.spec, rng);
  EXPECT_EQ(infeasible.status, SearchStatus::kInfeasible);
  EXPECT_GT(infeasible.stats.backtracks, 0u);
  EXPECT_EQ(infeasible.stats.oracle_checks, too_many.calls->load());

  Pigeonhole fits(6, 6);
  const SearchOutcome solved = backtracking(fits.model, fits.spec, rng);
  ASSERT_TRUE(solved.solved());
  EXPECT_TRUE(check_assignment(fits.model, solved.assignment).none());
  EXPECT_TRUE(solved.assignment.complete());
  // Forward checking on "differ" never needs to undo a value when holes suffice.
  EXPECT_EQ(solved.stats.nodes, 6u);
}

TEST(VariableOrder, FewestRemainingValuesFirstThenMoreConstraintsThenLowerId) {
  Rng rng(2);
  // Equal domains and degrees: lowest id first, lowest value first, so x_i = i.
  Pigeonhole fits(5, 5);
  const SearchOutcome in_order = backtracking(fits.model, fits.spec, rng);
  ASSERT_TRUE(in_order.solved());
  for (std::size_t i = 0; i < 5; ++i)
    EXPECT_EQ(in_order.assignment.value(VariableId(i)), ValueId(i));

  // A one-valued variable that rules out every value of another: refuted after one node, if and
  // only if it is chosen first.
  Model model;
  SearchSpec spec;
  auto never = std::make_shared<FunctionOracle>(
      [](VariableId, ValueId, VariableId, ValueId) { return false; });
  auto always = std::make_shared<FunctionOracle>(
      [](VariableId, ValueId, VariableId, ValueId) { return true; });
  spec.free = {model.add_variable(5), model.add_variable(5), model.add_variable(1)};
  model.add_hard_constraint(spec.free[0], spec.free[2], never);
  model.add_hard_constraint(spec.free[0], spec.free[1], always);
  const SearchOutcome refuted = backtracking(model, spec, rng);
  EXPECT_EQ(refuted.status, SearchStatus::kInfeasible);
  EXPECT_EQ(refuted.stats.nodes, 1u);

  // Equal domains: the variable with more constraints to free variables goes first. The centre
  // of a star (id 3) takes value 0 and its leaves, sharing its constraints, cannot.
  Model star;
  SearchSpec star_spec;
  auto differ = std::make_shared<FunctionOracle>(
      [](VariableId, ValueId u, VariableId, ValueId v) { return u != v; });
  for (int i = 0; i < 4; ++i) star_spec.free.push_back(star.add_variable(2));
  for (int i = 0; i < 3; ++i)
    star.add_hard_constraint(VariableId(std::size_t(i)), VariableId(std::size_t{3}), differ);
  const SearchOutcome centred = backtracking(star, star_spec, rng);
  ASSERT_TRUE(centred.solved());
  EXPECT_EQ(centred.assignment.value(VariableId(std::size_t{3})), ValueId(std::size_t{0}));
  EXPECT_EQ(centred.assignment.value(VariableId(std::size_t{0})), ValueId(std::size_t{1}));
}

TEST(Stopping, ZeroBudgetStopsAtOnce) {
  for (const auto& [name, solve] : all_solvers()) {
    SCOPED_TRACE(name);
    Pigeonhole problem(4, 4);
    problem.spec.node_budget = 0;
    Rng rng(3);
    const SearchOutcome outcome = solve(problem.model, problem.spec, rng);
    EXPECT_EQ(outcome.status, SearchStatus::kStopped);
    EXPECT_EQ(outcome.stop_reason, StopReason::kBudget);
    EXPECT_EQ(outcome.stats.nodes, 0u);
    EXPECT_EQ(outcome.stats.oracle_checks, 0u);
    EXPECT_EQ(problem.calls->load(), 0u);
  }
}

TEST(Stopping, ExpiredStopConditionStopsAtOnceWithItsReason) {
  auto raised = std::make_shared<StopFlag>();
  raised->request();
  const std::vector<std::pair<StopConditionPtr, StopReason>> conditions = {
      {stop_after(0.0), StopReason::kTimeLimit},
      {stop_on_flag(raised), StopReason::kInterrupt},
      {stop_when([] { return StopReason::kRegraspCost; }), StopReason::kRegraspCost}};
  for (const auto& [name, solve] : all_solvers()) {
    for (const auto& [condition, reason] : conditions) {
      SCOPED_TRACE(name + " " + std::string(to_string(reason)));
      Pigeonhole problem(4, 4);
      problem.spec.stop = condition;
      Rng rng(3);
      const SearchOutcome outcome = solve(problem.model, problem.spec, rng);
      EXPECT_EQ(outcome.status, SearchStatus::kStopped);
      EXPECT_EQ(outcome.stop_reason, reason);
      EXPECT_EQ(outcome.stats.nodes, 0u);
      EXPECT_EQ(problem.calls->load(), 0u);
    }
  }
}

TEST(Stopping, NodeBudgetBoundsTheSearchExactly) {
  for (const auto& [name, solve] : all_solvers()) {
    SCOPED_TRACE(name);
    Pigeonhole problem(9, 8);
    problem.spec.node_budget = 137;
    Rng rng(5);
    const SearchOutcome outcome = solve(problem.model, problem.spec, rng);
    EXPECT_EQ(outcome.status, SearchStatus::kStopped);
    EXPECT_EQ(outcome.stop_reason, StopReason::kBudget);
    EXPECT_EQ(outcome.stats.nodes, 137u);
  }
}

TEST(Stopping, StopRequestedFromAnotherThreadEndsALongSearch) {
  for (const auto& [name, solve] : all_solvers()) {
    SCOPED_TRACE(name);
    // Far too many nodes to finish; the budget only keeps a broken stop from hanging the suite.
    Pigeonhole problem(14, 13);
    auto flag = std::make_shared<StopFlag>();
    problem.spec.stop = stop_on_flag(flag);
    problem.spec.node_budget = 500'000'000;
    std::atomic<bool> done{false};
    std::thread requester([&] {
      // Wait until the search is well under way, measured in work rather than time.
      while (!done.load() && problem.calls->load() < 20'000) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      flag->request();
    });
    Rng rng(11);
    const SearchOutcome outcome = solve(problem.model, problem.spec, rng);
    done.store(true);
    requester.join();
    EXPECT_EQ(outcome.status, SearchStatus::kStopped);
    EXPECT_EQ(outcome.stop_reason, StopReason::kInterrupt);
    EXPECT_GE(outcome.stats.oracle_checks, 20'000u);
  }
}

TEST(Determinism, SameSeedSameOutcome) {
  for (const auto& [name, solve] : all_solvers()) {
    for (int seed = 0; seed < 20; ++seed) {
      SCOPED_TRACE(name + ", seed " + std::to_string(seed));
      Rng instance_rng(static_cast<std::uint64_t>(seed));
      auto csp = testing::make_random_csp(
          instance_rng,
          {.min_variables = 12, .max_variables = 16, .min_domain = 5, .max_domain = 9});
      csp->spec.value_order = ValueOrder::kShuffled;
      csp->spec.node_budget = 3000;
      Rng first_rng(1000 + static_cast<std::uint64_t>(seed));
      Rng second_rng(1000 + static_cast<std::uint64_t>(seed));
      const SearchOutcome first = solve(csp->model, csp->spec, first_rng);
      const SearchOutcome second = solve(csp->model, csp->spec, second_rng);
      EXPECT_EQ(first.status, second.status);
      EXPECT_EQ(first.stop_reason, second.stop_reason);
      EXPECT_EQ(first.assignment, second.assignment);
      EXPECT_EQ(first.stats.nodes, second.stats.nodes);
      EXPECT_EQ(first.stats.backtracks, second.stats.backtracks);
      EXPECT_EQ(first.stats.oracle_checks, second.stats.oracle_checks);
    }
  }
}

TEST(SearchSpec, MisuseIsAnError) {
  for (const auto& [name, solve] : all_solvers()) {
    SCOPED_TRACE(name);
    Pigeonhole problem(3, 3);
    Rng rng(0);
    SearchSpec twice = problem.spec;
    twice.free.push_back(VariableId(std::size_t{0}));
    EXPECT_THROW(solve(problem.model, twice, rng), Error);
    SearchSpec unknown = problem.spec;
    unknown.free.push_back(VariableId(std::size_t{3}));
    EXPECT_THROW(solve(problem.model, unknown, rng), Error);
    SearchSpec wrong_size = problem.spec;
    wrong_size.given = Assignment(2);
    EXPECT_THROW(solve(problem.model, wrong_size, rng), Error);
    SearchSpec bad_soft = problem.spec;
    bad_soft.imposed.push_back(SoftConstraintId(0));
    EXPECT_THROW(solve(problem.model, bad_soft, rng), Error);
  }
}

// Long chains of variables with thousands of values, consecutive ones joined by a hard
// constraint and an imposed equality of labels: the label index must prune before any oracle call.
TEST(LabelPruning, ImposedEqualitiesPruneBeforeTheOracleIsAsked) {
  constexpr std::size_t kVariables = 30;
  constexpr std::size_t kValues = 2000;
  constexpr std::int64_t kLabels = 100;  // 20 values per label
  Model model;
  SearchSpec spec;
  std::vector<std::int64_t> labels(kValues);
  for (std::size_t v = 0; v < kValues; ++v) labels[v] = static_cast<std::int64_t>(v) % kLabels;
  for (std::size_t i = 0; i < kVariables; ++i) spec.free.push_back(model.add_variable(labels));
  // Neighbouring values must not be too close: a real, if cheap, geometric-style conflict.
  auto apart = std::make_shared<FunctionOracle>([](VariableId, ValueId u, VariableId, ValueId v) {
    return std::abs(u.value() - v.value()) >= 150;
  });
  for (std::size_t i = 0; i + 1 < kVariables; ++i) {
    model.add_hard_constraint(VariableId(i), VariableId(i + 1), apart);
    spec.imposed.push_back(model.add_soft_constraint(VariableId(i), VariableId(i + 1)));
  }
  Rng rng(9);
  const SearchOutcome outcome = backtracking(model, spec, rng);
  ASSERT_TRUE(outcome.solved());
  EXPECT_TRUE(check_assignment(model, outcome.assignment, spec.imposed).none());
  // Each node filters at most two neighbours, each already cut to one label's 20 values.
  EXPECT_LE(outcome.stats.oracle_checks, outcome.stats.nodes * 2 * (kValues / kLabels));
}

}  // namespace
}  // namespace tenon::csp
