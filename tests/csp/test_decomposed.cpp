#include <gtest/gtest.h>

#include <string>

#include "random_csp.h"
#include "tenon/core/error.h"
#include "tenon/csp/backtracking.h"
#include "tenon/csp/decomposed.h"
#include "tenon/csp/enumerate.h"
#include "tenon/csp/min_conflicts.h"

namespace tenon::csp {
namespace {

using testing::make_random_csp;
using testing::RandomCspShape;

constexpr int kRandomInstances = 600;

// Sparse hard constraints and many soft ones: several blocks joined by imposed label equalities,
// in trees and in cycles, the case the decomposition is for.
constexpr RandomCspShape kBlocky{.min_variables = 2,
                                 .max_variables = 8,
                                 .min_domain = 1,
                                 .max_domain = 4,
                                 .min_density = 0.0,
                                 .max_density = 0.4};

struct Variant {
  std::string name;
  RandomCspShape shape;
  ValueOrder order;
  DecomposedOptions options;
  bool label_arc_consistency = false;
};

TEST(Decomposed, FindsASolutionExactlyWhenBruteForceDoes) {
  const std::vector<Variant> variants{{"dense", {}, ValueOrder::kDomain, {}},
                                      {"blocky", kBlocky, ValueOrder::kDomain, {}},
                                      {"blocky shuffled, restarts",
                                       kBlocky,
                                       ValueOrder::kShuffled,
                                       {.restart_nodes = 1, .block_node_budget = std::nullopt}},
                                      {"blocky label-AC",
                                       kBlocky,
                                       ValueOrder::kShuffled,
                                       {.restart_nodes = 2, .block_node_budget = std::nullopt},
                                       true}};
  int satisfiable = 0;
  int infeasible = 0;
  int multi_block = 0;
  for (const Variant& variant : variants) {
    for (int seed = 0; seed < kRandomInstances; ++seed) {
      SCOPED_TRACE(variant.name + ", seed " + std::to_string(seed));
      Rng rng(static_cast<std::uint64_t>(seed));
      auto csp = make_random_csp(rng, variant.shape);
      csp->spec.value_order = variant.order;
      csp->spec.label_arc_consistency = variant.label_arc_consistency;
      const std::size_t count = csp->count_solutions();
      const std::uint64_t calls_before = csp->oracle->calls();
      const SearchOutcome outcome = decomposed_search(csp->model, csp->spec, rng, variant.options);
      EXPECT_EQ(outcome.stats.oracle_checks, csp->oracle->calls() - calls_before);
      // Count instances where two free variables share no hard constraint path: more than one
      // block, so the elimination really ran.
      if (csp->spec.free.size() >= 2 && !csp->spec.imposed.empty()) {
        std::size_t components = 0;
        std::vector<char> seen(csp->model.num_variables(), 0);
        std::vector<char> is_free(csp->model.num_variables(), 0);
        for (VariableId x : csp->spec.free) is_free[x.index()] = 1;
        for (VariableId x : csp->spec.free) {
          if (seen[x.index()] != 0) continue;
          ++components;
          std::vector<VariableId> stack{x};
          seen[x.index()] = 1;
          while (!stack.empty()) {
            const VariableId y = stack.back();
            stack.pop_back();
            for (const Neighbour& n : csp->model.neighbours(y)) {
              if (is_free[n.variable.index()] == 0 || seen[n.variable.index()] != 0) continue;
              seen[n.variable.index()] = 1;
              stack.push_back(n.variable);
            }
          }
        }
        multi_block += components >= 2;
      }
      ASSERT_NO_FATAL_FAILURE(
          testing::expect_complete_answer(*csp, outcome, count, satisfiable, infeasible));
    }
  }
  EXPECT_GT(satisfiable, kRandomInstances);
  EXPECT_GT(infeasible, kRandomInstances / 2);
  EXPECT_GT(multi_block, kRandomInstances);
}

// A chain of blocks like a row of operations, each handing one label to the next: only one
// label runs through every block, and it is the last in every domain. Backtracking over the whole
// chain retries the later blocks for every dead end of the earlier ones; the decomposition solves
// each block once per label.
TEST(Decomposed, SolvesAChainOfBlocksWithWorkLinearInItsLength) {
  constexpr int kBlocks = 6;
  constexpr int kLabels = 6;
  constexpr int kValuesPerLabel = 3;
  Model model;
  SearchSpec spec;
  std::vector<std::int64_t> labels;
  for (int l = 0; l < kLabels; ++l) {
    for (int v = 0; v < kValuesPerLabel; ++v) labels.push_back(l);
  }
  // In block k, the input variable and the output variable may go together only when the input's
  // label is the one the chain carries (the last) or the output's label differs by one.
  auto pairs = std::make_shared<FunctionOracle>([&](VariableId, ValueId u, VariableId, ValueId v) {
    const std::int64_t lu = labels[u.index()];
    const std::int64_t lv = labels[v.index()];
    return lu == kLabels - 1 ? lv == kLabels - 1 : lv == lu + 1 && lv != kLabels - 1;
  });
  std::vector<VariableId> inputs, outputs;
  for (int k = 0; k < kBlocks; ++k) {
    inputs.push_back(model.add_variable(labels));
    outputs.push_back(model.add_variable(labels));
    model.add_hard_constraint(inputs.back(), outputs.back(), pairs);
    spec.free.push_back(inputs.back());
    spec.free.push_back(outputs.back());
  }
  for (int k = 0; k + 1 < kBlocks; ++k) {
    spec.imposed.push_back(model.add_soft_constraint(outputs[k], inputs[k + 1]));
  }
  // The last output must carry the chain's label.
  const VariableId end = model.add_variable(std::vector<std::int64_t>{kLabels - 1});
  spec.imposed.push_back(model.add_soft_constraint(outputs.back(), end));
  spec.given = Assignment(model.num_variables());
  spec.given.assign(end, ValueId(std::size_t{0}));

  Rng rng(5);
  const SearchOutcome outcome = decomposed_search(model, spec, rng);
  ASSERT_TRUE(outcome.solved());
  EXPECT_TRUE(check_assignment(model, outcome.assignment, spec.imposed).none());
  for (VariableId x : spec.free)
    EXPECT_EQ(model.label(x, outcome.assignment.value(x)), kLabels - 1);
  // Each block once per label of its one open class, at most kLabels x (values per label + 1)
  // nodes for each of them.
  EXPECT_LE(outcome.stats.nodes,
            static_cast<std::uint64_t>(kBlocks * kLabels * (2 * kValuesPerLabel + 2)));
  const SearchOutcome whole = backtracking(model, spec, rng);
  ASSERT_TRUE(whole.solved());
}

TEST(Decomposed, ABlockOutOfItsBudgetIsNoProofOfInfeasibility) {
  // Two blocks joined by one label; the second is infeasible, but only a search of all its
  // 20 x 20 pairs shows it, more than the block budget allows.
  Model model;
  const std::vector<std::int64_t> one_label(20, 7);
  const VariableId a = model.add_variable(one_label);
  const VariableId b = model.add_variable(one_label);
  const VariableId c = model.add_variable(one_label);
  const VariableId d = model.add_variable(one_label);
  auto any = std::make_shared<FunctionOracle>(
      [](VariableId, ValueId, VariableId, ValueId) { return true; });
  auto never = std::make_shared<FunctionOracle>(
      [](VariableId, ValueId, VariableId, ValueId) { return false; });
  model.add_hard_constraint(a, b, any);
  model.add_hard_constraint(c, d, never);
  SearchSpec spec;
  spec.free = {a, b, c, d};
  spec.imposed = {model.add_soft_constraint(b, c)};
  Rng rng(2);
  const SearchOutcome bounded = decomposed_search(model, spec, rng, {.block_node_budget = 5});
  EXPECT_EQ(bounded.status, SearchStatus::kStopped);
  EXPECT_EQ(bounded.stop_reason, StopReason::kBudget);
  const SearchOutcome complete = decomposed_search(model, spec, rng);
  EXPECT_EQ(complete.status, SearchStatus::kInfeasible);
  spec.node_budget = 3;
  const SearchOutcome overall = decomposed_search(model, spec, rng);
  EXPECT_EQ(overall.status, SearchStatus::kStopped);
  EXPECT_EQ(overall.stop_reason, StopReason::kBudget);
  EXPECT_LE(overall.stats.nodes, 3u);
}

TEST(LabelRestrictions, BacktrackingKeepsOnlyTheAllowedLabels) {
  for (int seed = 0; seed < kRandomInstances; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(static_cast<std::uint64_t>(seed));
    auto csp = make_random_csp(rng);
    if (csp->spec.free.empty()) continue;
    // Restrict the first free variable to label 0: the solutions are the brute-force ones with
    // that label there.
    const VariableId x = csp->spec.free.front();
    std::size_t expected = 0;
    for (const Assignment& a : enumerate_solutions(csp->model, csp->spec)) {
      expected += csp->model.label(x, a.value(x)) == 0;
    }
    SearchSpec restricted = csp->spec;
    restricted.label_restrictions = {{x, {0}}};
    const SearchOutcome outcome = backtracking(csp->model, restricted, rng);
    if (expected > 0) {
      ASSERT_TRUE(outcome.solved());
      EXPECT_TRUE(csp->solves(outcome.assignment));
      EXPECT_EQ(csp->model.label(x, outcome.assignment.value(x)), 0);
    } else {
      EXPECT_EQ(outcome.status, SearchStatus::kInfeasible);
    }
  }
}

TEST(LabelRestrictions, MisuseIsAnError) {
  Model model;
  const VariableId a = model.add_variable(std::vector<std::int64_t>{0, 1, 2});
  const VariableId b = model.add_variable(std::vector<std::int64_t>{0, 1});
  SearchSpec spec;
  spec.free = {a};
  Rng rng(1);
  spec.label_restrictions = {{b, {0}}};  // not free
  EXPECT_THROW(backtracking(model, spec, rng), Error);
  spec.label_restrictions = {{a, {2, 1}}};  // not sorted
  EXPECT_THROW(backtracking(model, spec, rng), Error);
  spec.label_restrictions = {{a, {1}}, {a, {2}}};  // twice
  EXPECT_THROW(backtracking(model, spec, rng), Error);
  spec.label_restrictions = {{a, {1}}};
  EXPECT_THROW(min_conflicts(model, spec, rng), Error);
  EXPECT_THROW(enumerate_solutions(model, spec), Error);
  EXPECT_THROW(decomposed_search(model, spec, rng), Error);
  const SearchOutcome outcome = backtracking(model, spec, rng);
  ASSERT_TRUE(outcome.solved());
  EXPECT_EQ(outcome.assignment.value(a).value(), 1);
}

// Regression: a caller's stop condition that reads kBudget (a planner-level work budget) was
// taken for a block's own node budget running out, so the block search restarted until its
// restart budget overflowed and the search ended kStopped with no reason. It must stop at once
// with the caller's reason.
TEST(Decomposed, ACallerStopThatReadsBudgetStopsItWithThatReason) {
  int stopped = 0;
  for (int seed = 0; seed < 200; ++seed) {
    for (const int checks_before_stop : {1, 3, 10, 40}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", stop after " +
                   std::to_string(checks_before_stop) + " checks");
      Rng rng(static_cast<std::uint64_t>(seed));
      auto csp = make_random_csp(rng, kBlocky);
      csp->spec.value_order = ValueOrder::kShuffled;
      auto checks = std::make_shared<int>(0);
      csp->spec.stop = stop_when([checks, checks_before_stop] {
        return ++*checks > checks_before_stop ? StopReason::kBudget : StopReason::kNone;
      });
      const SearchOutcome outcome = decomposed_search(
          csp->model, csp->spec, rng, {.restart_nodes = 1, .block_node_budget = std::nullopt});
      if (outcome.status != SearchStatus::kStopped) continue;
      ++stopped;
      EXPECT_EQ(outcome.stop_reason, StopReason::kBudget);
      EXPECT_LE(*checks, checks_before_stop + 8) << "went on long after the stop";
    }
  }
  EXPECT_GT(stopped, 100);
}

}  // namespace
}  // namespace tenon::csp
