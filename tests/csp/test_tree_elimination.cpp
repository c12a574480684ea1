// The tree solver against an independent brute force over random tree-structured weighted CSPs:
// the judge reads its own tables and costs, never the solver's model.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/core/random.h"
#include "tenon/csp/tree_elimination.h"

namespace tenon::csp {
namespace {

// A random tree CSP as plain data, with the model and tree built from it.
struct RandomTree : ConcurrentCompatibility {
  struct Edge {
    std::size_t x = 0;
    std::size_t y = 0;
    std::vector<char> allowed;  // allowed[u * domain[y] + v]
  };
  std::vector<std::size_t> domain;
  std::vector<std::vector<std::int64_t>> labels;
  std::vector<Edge> edges;
  std::vector<std::vector<std::size_t>> clusters;
  std::vector<int> parent;  // -1: a root
  std::vector<std::size_t> link_variable;
  std::vector<double> link_cost;

  Model model;
  TreeCsp tree;

  bool consistent(VariableId x, ValueId u, VariableId y, ValueId v) const override {
    for (const Edge& e : edges) {
      if (e.x == x.index() && e.y == y.index()) {
        return e.allowed[u.index() * domain[e.y] + v.index()] != 0;
      }
      if (e.y == x.index() && e.x == y.index()) {
        return e.allowed[v.index() * domain[e.y] + u.index()] != 0;
      }
    }
    return true;
  }

  // The judge: whether the values satisfy every table, and their cost from the links.
  [[nodiscard]] bool holds(const std::vector<std::size_t>& value) const {
    for (const Edge& e : edges) {
      if (e.allowed[value[e.x] * domain[e.y] + value[e.y]] == 0) return false;
    }
    return true;
  }
  [[nodiscard]] bool link_kept(std::size_t c, const std::vector<std::size_t>& value) const {
    const std::int64_t wanted = labels[link_variable[c]][value[link_variable[c]]];
    bool kept = false;
    for (const std::size_t x : clusters[c]) kept = kept || labels[x][value[x]] == wanted;
    return kept;
  }
  [[nodiscard]] double cost(const std::vector<std::size_t>& value) const {
    double sum = 0.0;
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      if (parent[c] >= 0 && !link_kept(c, value)) sum += link_cost[c];
    }
    return sum;
  }
  [[nodiscard]] std::size_t broken_links(const std::vector<std::size_t>& value) const {
    std::size_t broken = 0;
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      if (parent[c] >= 0 && !link_kept(c, value)) ++broken;
    }
    return broken;
  }
  // The least cost over every assignment, or none when no assignment satisfies the tables.
  [[nodiscard]] std::optional<double> brute_force_optimum() const {
    std::vector<std::size_t> value(domain.size(), 0);
    for (const std::size_t size : domain) {
      if (size == 0) return std::nullopt;
    }
    std::optional<double> best;
    while (true) {
      if (holds(value) && (!best || cost(value) < *best)) best = cost(value);
      std::size_t i = domain.size();
      while (i > 0 && ++value[i - 1] == domain[i - 1]) value[--i] = 0;
      if (i == 0) return best;
    }
  }
  // Every assignment that satisfies the tables, in counting order.
  [[nodiscard]] std::vector<Assignment> all_solutions() const {
    std::vector<Assignment> solutions;
    for (const std::size_t size : domain) {
      if (size == 0) return solutions;
    }
    std::vector<std::size_t> value(domain.size(), 0);
    while (true) {
      if (holds(value)) {
        Assignment a(domain.size());
        for (std::size_t x = 0; x < value.size(); ++x) a.assign(VariableId(x), ValueId(value[x]));
        solutions.push_back(a);
      }
      std::size_t i = domain.size();
      while (i > 0 && ++value[i - 1] == domain[i - 1]) value[--i] = 0;
      if (i == 0) return solutions;
    }
  }
  [[nodiscard]] std::vector<std::size_t> values_of(const Assignment& a) const {
    std::vector<std::size_t> value;
    for (std::size_t x = 0; x < domain.size(); ++x) value.push_back(a.value(VariableId(x)).index());
    return value;
  }
  // The first of the costliest solutions (a search for a plan keeping every link starts there).
  [[nodiscard]] Assignment costliest(const std::vector<Assignment>& solutions) const {
    return *std::max_element(solutions.begin(), solutions.end(),
                             [&](const Assignment& a, const Assignment& b) {
                               return cost(values_of(a)) < cost(values_of(b));
                             });
  }
  [[nodiscard]] bool some_solution_keeps_every_link(
      const std::vector<Assignment>& solutions) const {
    return std::any_of(solutions.begin(), solutions.end(),
                       [&](const Assignment& plan) { return broken_links(values_of(plan)) == 0; });
  }
};

// Clusters of 1-3 variables, domains of 0-4 values (rarely empty), 1-6 labels, tight random
// tables inside clusters, each cluster linked to an earlier one (sometimes a second root), link
// costs unit or drawn from {0, 0.5, 1.25, 2} (exact in binary, so sums compare exactly).
std::unique_ptr<RandomTree> make_random_tree(Rng& rng, bool weighted) {
  auto t = std::make_unique<RandomTree>();
  const auto pick = [&](int low, int high) {
    return low + static_cast<int>(rng.below(static_cast<std::uint64_t>(high - low + 1)));
  };
  const int cluster_count = pick(1, 5);
  const int label_count = pick(1, 6);
  const double tightness = rng.uniform(0.1, 0.7);
  // At most 9 variables of at most 4 values: the brute force tries at most 4^9 assignments.
  for (int c = 0; c < cluster_count && t->domain.size() <= 6; ++c) {
    std::vector<std::size_t> members;
    for (int k = pick(1, 3); k > 0; --k) {
      const std::size_t x = t->domain.size();
      const auto size = static_cast<std::size_t>(rng.below(40) == 0 ? 0 : pick(1, 4));
      std::vector<std::int64_t> labels(size);
      for (auto& label : labels) label = pick(0, label_count - 1);
      t->domain.push_back(size);
      t->labels.push_back(labels);
      t->model.add_variable(std::move(labels));
      for (const std::size_t y : members) {
        if (rng.uniform() < 0.3) continue;
        std::vector<char> allowed(t->domain[y] * size);
        for (auto& cell : allowed) cell = rng.uniform() >= tightness ? 1 : 0;
        t->edges.push_back({y, x, std::move(allowed)});
      }
      members.push_back(x);
    }
    t->clusters.push_back(members);
    const bool root = c == 0 || rng.below(8) == 0;
    t->parent.push_back(root ? -1 : pick(0, c - 1));
    const auto& parent_members =
        root ? members : t->clusters[static_cast<std::size_t>(t->parent.back())];
    t->link_variable.push_back(parent_members[rng.index(parent_members.size())]);
    const double costs[] = {0.0, 0.5, 1.25, 2.0};
    t->link_cost.push_back(weighted ? costs[rng.index(4)] : 1.0);
  }
  return t;
}

// Builds the model's constraints and the tree once the data is drawn.
void build(RandomTree& t, bool concurrent) {
  for (const auto& e : t.edges) {
    auto oracle =
        std::make_shared<FunctionOracle>([&t](VariableId x, ValueId u, VariableId y, ValueId v) {
          return t.consistent(x, u, y, v);
        });
    t.model.add_hard_constraint(VariableId(e.x), VariableId(e.y), oracle);
  }
  t.tree.model = &t.model;
  for (std::size_t c = 0; c < t.clusters.size(); ++c) {
    std::vector<VariableId> members;
    for (const std::size_t x : t.clusters[c]) members.emplace_back(x);
    t.tree.clusters.push_back(members);
    if (t.parent[c] < 0) {
      t.tree.links.emplace_back();
    } else {
      t.tree.links.push_back(TreeLink{static_cast<std::size_t>(t.parent[c]),
                                      VariableId(t.link_variable[c]), t.link_cost[c]});
    }
  }
  t.tree.compatibility = concurrent ? &t : nullptr;
}

// The tree of one trial: weighted links on odd trials, the concurrent compatibility on every
// third.
std::unique_ptr<RandomTree> draw_tree(Rng& rng, int trial) {
  auto t = make_random_tree(rng, trial % 2 == 1);
  build(*t, /*concurrent=*/trial % 3 == 0);
  return t;
}

// A trial of the search for a plan keeping every link: a drawn tree of two clusters or more with
// a solution, its solutions, and the costliest, the plan that search starts from.
struct SearchTrial {
  std::unique_ptr<RandomTree> t;
  std::vector<Assignment> solutions;
  Assignment costliest;

  // That search alone, from the costliest plan.
  [[nodiscard]] TreeSolveOptions keep_every_link_only() const {
    TreeSolveOptions options;
    options.known_plans = {costliest};
    options.keep_every_link_only = true;
    return options;
  }
};

// None when the draw has no such tree, or, with `costly`, when its costliest plan costs nothing.
std::optional<SearchTrial> draw_search_trial(Rng& rng, int trial, bool costly) {
  SearchTrial drawn{draw_tree(rng, trial), {}, {}};
  drawn.solutions = drawn.t->all_solutions();
  if (drawn.solutions.empty() || drawn.t->clusters.size() < 2) return std::nullopt;
  drawn.costliest = drawn.t->costliest(drawn.solutions);
  if (costly && drawn.t->cost(drawn.t->values_of(drawn.costliest)) == 0.0) return std::nullopt;
  return drawn;
}

// `body` for each of `trials` draws that give a search trial, under a trace of the trial's number.
void for_each_search_trial(Rng& rng, int trials, bool costly,
                           const std::function<void(const SearchTrial&)>& body) {
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const std::optional<SearchTrial> drawn = draw_search_trial(rng, trial, costly);
    if (drawn) body(*drawn);
  }
}

void expect_optimal(const RandomTree& t, const TreeOutcome& outcome,
                    std::optional<double> optimum) {
  if (!optimum) {
    ASSERT_EQ(outcome.status, TreeStatus::kInfeasible);
    ASSERT_TRUE(outcome.infeasible.has_value());
    return;
  }
  ASSERT_EQ(outcome.status, TreeStatus::kOptimal);
  ASSERT_TRUE(outcome.best.has_value());
  const auto values = t.values_of(*outcome.best);
  EXPECT_TRUE(t.holds(values));
  EXPECT_EQ(t.cost(values), *optimum);
  EXPECT_EQ(outcome.cost, *optimum);
  EXPECT_EQ(outcome.lower_bound, *optimum);
  EXPECT_EQ(tree_cost(t.tree, *outcome.best), *optimum);
}

TEST(TreeElimination, OptimumEqualsBruteForceOnRandomTrees) {
  Rng rng(13);
  int infeasible = 0;
  int with_cost = 0;
  for (int trial = 0; trial < 400; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    auto t = make_random_tree(rng, trial % 2 == 1);
    build(*t, /*concurrent=*/false);
    const auto optimum = t->brute_force_optimum();
    infeasible += !optimum;
    with_cost += optimum && *optimum > 0;
    std::vector<double> offered;
    TreeSolveOptions options;
    options.on_improvement = [&](const Assignment& a, double cost) {
      EXPECT_TRUE(t->holds(t->values_of(a)));
      EXPECT_EQ(t->cost(t->values_of(a)), cost);
      offered.push_back(cost);
    };
    const TreeOutcome outcome = solve_tree(t->tree, options);
    ASSERT_NO_FATAL_FAILURE(expect_optimal(*t, outcome, optimum));
    for (std::size_t k = 1; k < offered.size(); ++k) EXPECT_LT(offered[k], offered[k - 1]);
  }
  EXPECT_GT(infeasible, 20);
  EXPECT_GT(with_cost, 40);
}

TEST(TreeElimination, ThreadsGiveTheSameAnswer) {
  Rng rng(7);
  for (int trial = 0; trial < 150; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    auto t = make_random_tree(rng, trial % 2 == 0);
    build(*t, /*concurrent=*/true);
    TreeSolveOptions one;
    TreeSolveOptions four;
    four.threads = 4;
    const TreeOutcome a = solve_tree(t->tree, one);
    const TreeOutcome b = solve_tree(t->tree, four);
    ASSERT_NO_FATAL_FAILURE(expect_optimal(*t, a, t->brute_force_optimum()));
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.best, b.best);
    EXPECT_EQ(a.cost, b.cost);
  }
}

TEST(TreeElimination, InfeasibleClusterIsNamedWithAConflictThatHasNoAssignment) {
  Rng rng(21);
  int seen = 0;
  for (int trial = 0; trial < 600 && seen < 40; ++trial) {
    auto t = make_random_tree(rng, false);
    build(*t, false);
    if (t->brute_force_optimum()) continue;
    ++seen;
    const TreeOutcome outcome = solve_tree(t->tree, {});
    ASSERT_EQ(outcome.status, TreeStatus::kInfeasible);
    const auto& conflict = outcome.infeasible->conflict;
    ASSERT_FALSE(conflict.empty());
    // The conflict's variables alone have no assignment: enumerate them against the tables.
    RandomTree sub;
    for (const VariableId x : conflict) {
      EXPECT_NE(std::find(t->tree.clusters[outcome.infeasible->cluster].begin(),
                          t->tree.clusters[outcome.infeasible->cluster].end(), x),
                t->tree.clusters[outcome.infeasible->cluster].end());
      sub.domain.push_back(t->domain[x.index()]);
    }
    for (const auto& e : t->edges) {
      const auto at = [&](std::size_t x) {
        return std::find(conflict.begin(), conflict.end(), VariableId(x)) - conflict.begin();
      };
      if (at(e.x) < static_cast<long>(conflict.size()) &&
          at(e.y) < static_cast<long>(conflict.size())) {
        sub.edges.push_back(
            {static_cast<std::size_t>(at(e.x)), static_cast<std::size_t>(at(e.y)), e.allowed});
      }
    }
    EXPECT_FALSE(sub.brute_force_optimum().has_value());
  }
  EXPECT_GE(seen, 20);
}

TEST(TreeElimination, StoppedEarlyKeepsAPlanAndAProvenLowerBound) {
  Rng rng(5);
  int stopped = 0;
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    auto t = make_random_tree(rng, trial % 2 == 0);
    build(*t, false);
    const auto optimum = t->brute_force_optimum();
    if (!optimum) continue;
    // A budget of searches, counted by the solver itself: the stop lands anywhere in the run.
    auto searches = std::make_shared<std::uint64_t>(0);
    const std::uint64_t budget = rng.below(12);
    TreeSolveOptions options;
    options.on_search = [searches](std::uint64_t) { ++*searches; };
    options.stop = stop_when([searches, budget] {
      return *searches >= budget ? StopReason::kBudget : StopReason::kNone;
    });
    const TreeOutcome outcome = solve_tree(t->tree, options);
    if (outcome.status == TreeStatus::kOptimal) {
      ASSERT_NO_FATAL_FAILURE(expect_optimal(*t, outcome, optimum));
      continue;
    }
    ++stopped;
    ASSERT_EQ(outcome.status, TreeStatus::kStopped);
    EXPECT_EQ(outcome.stop_reason, StopReason::kBudget);
    EXPECT_LE(outcome.lower_bound, *optimum);
    if (outcome.best) {
      EXPECT_TRUE(t->holds(t->values_of(*outcome.best)));
      EXPECT_EQ(t->cost(t->values_of(*outcome.best)), outcome.cost);
      EXPECT_GE(outcome.cost, *optimum);
    }
  }
  EXPECT_GT(stopped, 50);
}

// Plans found elsewhere (a local search) seed the searches and may end the run early: the answer
// is still the brute force's optimum, never worse than the best known plan, and a known plan that
// costs nothing is the answer at once, with no search.
TEST(TreeElimination, KnownPlansGiveTheSameOptimum) {
  Rng rng(29);
  int seeded = 0;
  int ended_at_once = 0;
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    auto t = draw_tree(rng, trial);
    const auto solutions = t->all_solutions();
    if (solutions.empty()) continue;
    ++seeded;
    TreeSolveOptions options;
    options.threads = trial % 3 == 0 ? 2 : 1;
    double known_least = std::numeric_limits<double>::infinity();
    for (int k = 1 + static_cast<int>(rng.below(3)); k > 0; --k) {
      options.known_plans.push_back(solutions[rng.index(solutions.size())]);
      known_least = std::min(known_least, t->cost(t->values_of(options.known_plans.back())));
    }
    std::uint64_t searches = 0;
    options.on_search = [&](std::uint64_t) { ++searches; };
    const TreeOutcome outcome = solve_tree(t->tree, options);
    ASSERT_NO_FATAL_FAILURE(expect_optimal(*t, outcome, t->brute_force_optimum()));
    EXPECT_LE(outcome.cost, known_least);
    if (known_least == 0.0) {
      EXPECT_EQ(searches, 0U);
      ++ended_at_once;
    }
  }
  EXPECT_GT(seeded, 150);
  EXPECT_GT(ended_at_once, 20);
}

// Where some plan keeps every link, the search for one finds it before any cluster is
// eliminated (on these small clusters every question is answered in full, so it misses none);
// where none does, the elimination proves the optimum. With no checks allowed, the elimination
// has to do the work itself.
TEST(TreeElimination, APlanKeepingEveryLinkEndsTheRunBeforeAnyElimination) {
  Rng rng(31);
  int kept_all = 0;
  int eliminated_without_the_search = 0;
  int needs_proof = 0;
  for (int trial = 0; trial < 400; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    auto t = draw_tree(rng, trial);
    const auto optimum = t->brute_force_optimum();
    if (!optimum || t->clusters.size() < 2) continue;
    TreeSolveOptions options;
    options.threads = trial % 3 == 0 ? 2 : 1;
    const TreeOutcome outcome = solve_tree(t->tree, options);
    ASSERT_NO_FATAL_FAILURE(expect_optimal(*t, outcome, optimum));
    // Some plan keeps every link exactly when one costs nothing with every cost positive.
    const bool every_link_kept = t->some_solution_keeps_every_link(t->all_solutions());
    if (every_link_kept) {
      ++kept_all;
      EXPECT_EQ(outcome.clusters_eliminated, 0U);
      TreeSolveOptions without = options;
      without.keep_every_link_work = 0;
      const TreeOutcome alone = solve_tree(t->tree, without);
      ASSERT_NO_FATAL_FAILURE(expect_optimal(*t, alone, optimum));
      eliminated_without_the_search += alone.clusters_eliminated > 0 ? 1 : 0;
    } else if (*optimum > 0.0) {
      ++needs_proof;
      EXPECT_GT(outcome.clusters_eliminated, 0U);
    }
  }
  EXPECT_GT(kept_all, 40);
  EXPECT_GT(eliminated_without_the_search, 30);
  EXPECT_GT(needs_proof, 40);
}

// Run alone, from the costliest plan, the search proves nothing: it finds a plan that costs
// nothing or reports its checks spent, and never runs the elimination.
TEST(TreeElimination, TheSearchForAPlanKeepingEveryLinkAloneFindsOneOrStopsWithoutProof) {
  Rng rng(37);
  int found = 0;
  int none_to_find = 0;
  for_each_search_trial(rng, 400, /*costly=*/false, [&](const SearchTrial& drawn) {
    const auto& t = drawn.t;
    const std::vector<Assignment>& solutions = drawn.solutions;
    const Assignment& costliest = drawn.costliest;
    const bool every_link_kept = t->some_solution_keeps_every_link(solutions);
    const TreeSolveOptions options = drawn.keep_every_link_only();
    const TreeOutcome outcome = solve_tree(t->tree, options);
    EXPECT_EQ(outcome.clusters_eliminated, 0U);
    ASSERT_TRUE(outcome.best.has_value());
    EXPECT_TRUE(t->holds(t->values_of(*outcome.best)));
    EXPECT_EQ(outcome.cost, t->cost(t->values_of(*outcome.best)));
    if (outcome.status == TreeStatus::kOptimal) {
      EXPECT_EQ(outcome.cost, 0.0);
      EXPECT_EQ(outcome.lower_bound, 0.0);
      found += t->cost(t->values_of(costliest)) > 0.0 ? 1 : 0;
    } else {
      EXPECT_EQ(outcome.status, TreeStatus::kStopped);
      EXPECT_EQ(outcome.stop_reason, StopReason::kBudget);
      EXPECT_EQ(outcome.lower_bound, 0.0);  // nothing proven
      EXPECT_EQ(outcome.cost, t->cost(t->values_of(costliest)));
      // These domains are small enough for its questions to be complete.
      EXPECT_FALSE(every_link_kept);
      none_to_find += 1;
    }
  });
  EXPECT_GT(found, 40);
  EXPECT_GT(none_to_find, 40);
  TreeSolveOptions without_plan;
  without_plan.keep_every_link_only = true;
  auto t = make_random_tree(rng, false);
  build(*t, false);
  EXPECT_THROW(solve_tree(t->tree, without_plan), Error);
}

// The search for a plan keeping every link says when it ran to its end without finding one, so
// that a caller asks no more from the same plan: then no budget finds one, and no search cut short
// by its budget says so.
TEST(TreeElimination, TheSearchForAPlanKeepingEveryLinkSaysWhenMoreWorkCannotHelp) {
  Rng rng(39);
  int exhausted = 0, cut_short = 0;
  for_each_search_trial(rng, 400, /*costly=*/true, [&](const SearchTrial& drawn) {
    const auto& t = drawn.t;
    TreeSolveOptions options = drawn.keep_every_link_only();
    const TreeOutcome roomy = solve_tree(t->tree, options);
    if (roomy.status == TreeStatus::kOptimal) {
      EXPECT_FALSE(roomy.keep_every_link_exhausted);
    } else {
      // These domains are small enough for the whole search to fit its default budget.
      EXPECT_TRUE(roomy.keep_every_link_exhausted);
      EXPECT_FALSE(t->some_solution_keeps_every_link(drawn.solutions));
      options.keep_every_link_work *= 4;
      EXPECT_NE(solve_tree(t->tree, options).status, TreeStatus::kOptimal);
      ++exhausted;
    }
    const std::uint64_t work = roomy.compatibility_checks + roomy.nodes;
    if (work < 2) return;
    options.keep_every_link_work = work / 2;
    const TreeOutcome cut = solve_tree(t->tree, options);
    if (cut.status == TreeStatus::kOptimal) return;
    EXPECT_FALSE(cut.keep_every_link_exhausted);
    ++cut_short;
  });
  EXPECT_GT(exhausted, 40);
  EXPECT_GT(cut_short, 40);
}

// Asked again and again with a small budget and a memo, the search for a plan keeping every link
// goes on where the last call stopped: it finds the plan a fresh search with room finds, where a
// fresh search with the small budget finds none. A memo from another plan is dropped.
TEST(TreeElimination, TheMemoOfTheSearchForAPlanKeepingEveryLinkLetsItGoOnWhereItStopped) {
  Rng rng(41);
  int found_only_with_the_memo = 0;
  for_each_search_trial(rng, 2000, /*costly=*/true, [&](const SearchTrial& drawn) {
    const auto& t = drawn.t;
    const std::vector<Assignment>& solutions = drawn.solutions;
    const Assignment& costliest = drawn.costliest;
    TreeSolveOptions options = drawn.keep_every_link_only();
    const TreeOutcome roomy = solve_tree(t->tree, options);
    if (roomy.status != TreeStatus::kOptimal) return;
    const std::uint64_t work = roomy.compatibility_checks + roomy.nodes;
    if (work < 8) return;
    // Budgets doubling from an eighth of what the fresh search needed, as the exact planner's
    // probes grow: progress is kept per finished question, so each call must reach past the
    // question where the last one stopped.
    options.keep_every_link_memo = std::make_shared<KeepEveryLinkMemo>();
    std::optional<TreeOutcome> with_memo;
    for (std::uint64_t budget = work / 8; !with_memo; budget *= 2) {
      ASSERT_LE(budget, 2 * work);  // at the fresh search's budget it cannot fail
      options.keep_every_link_work = budget;
      const TreeOutcome outcome = solve_tree(t->tree, options);
      if (outcome.status != TreeStatus::kOptimal) {
        EXPECT_EQ(outcome.stop_reason, StopReason::kBudget);
        continue;
      }
      with_memo = outcome;
      TreeSolveOptions fresh = options;
      fresh.keep_every_link_memo = nullptr;
      found_only_with_the_memo += solve_tree(t->tree, fresh).status == TreeStatus::kOptimal ? 0 : 1;
    }
    EXPECT_EQ(*with_memo->best, *roomy.best);
    EXPECT_EQ(with_memo->cost, 0.0);
    // From another plan the memo's answers do not hold: the search starts afresh, with only the
    // rows kept, which answer some of its checks.
    const auto other = std::find_if(solutions.begin(), solutions.end(), [&](const Assignment& a) {
      return a != costliest && t->cost(t->values_of(a)) > 0.0;
    });
    if (other == solutions.end()) return;
    TreeSolveOptions from_other = options;
    from_other.known_plans = {*other};
    from_other.keep_every_link_work = TreeSolveOptions{}.keep_every_link_work;
    const TreeOutcome continued = solve_tree(t->tree, from_other);
    from_other.keep_every_link_memo = nullptr;
    const TreeOutcome fresh = solve_tree(t->tree, from_other);
    EXPECT_EQ(continued.status, fresh.status);
    EXPECT_EQ(continued.best, fresh.best);
    EXPECT_LE(continued.compatibility_checks, fresh.compatibility_checks);
    EXPECT_EQ(continued.nodes, fresh.nodes);
  });
  EXPECT_GT(found_only_with_the_memo, 15);
}

// The rows the search for a plan keeping every link keeps for its later questions and calls
// answer checks it would otherwise ask again, and change no answer: with room for none, each
// question asks its rows afresh and the search finds the same plan, within the same nodes.
TEST(TreeElimination, TheRowsKeptForLaterQuestionsSaveChecksAndChangeNoAnswer) {
  Rng rng(43);
  int fewer_checks = 0, fewer_across_calls = 0, compared = 0;
  for_each_search_trial(rng, 1000, /*costly=*/true, [&](const SearchTrial& drawn) {
    const auto& t = drawn.t;
    const std::vector<Assignment>& solutions = drawn.solutions;
    const Assignment& costliest = drawn.costliest;
    TreeSolveOptions options = drawn.keep_every_link_only();
    const TreeOutcome kept = solve_tree(t->tree, options);
    TreeSolveOptions without_room = options;
    without_room.keep_every_link_row_bytes = 0;
    const TreeOutcome afresh = solve_tree(t->tree, without_room);
    ASSERT_EQ(kept.status, afresh.status);
    EXPECT_EQ(kept.best, afresh.best);
    EXPECT_EQ(kept.nodes, afresh.nodes);
    EXPECT_LE(kept.compatibility_checks, afresh.compatibility_checks);
    fewer_checks += kept.compatibility_checks < afresh.compatibility_checks ? 1 : 0;
    ++compared;
    // A second call through a memo, from another plan: only the rows carry over, and it asks
    // fewer checks than the same call made alone.
    const auto other = std::find_if(solutions.begin(), solutions.end(), [&](const Assignment& a) {
      return a != costliest && t->cost(t->values_of(a)) > 0.0;
    });
    if (other == solutions.end()) return;
    options.keep_every_link_memo = std::make_shared<KeepEveryLinkMemo>();
    static_cast<void>(solve_tree(t->tree, options));
    options.known_plans = {*other};
    const TreeOutcome second = solve_tree(t->tree, options);
    options.keep_every_link_memo = nullptr;
    const TreeOutcome alone = solve_tree(t->tree, options);
    ASSERT_EQ(second.status, alone.status);
    EXPECT_EQ(second.best, alone.best);
    EXPECT_LE(second.compatibility_checks, alone.compatibility_checks);
    fewer_across_calls += second.compatibility_checks < alone.compatibility_checks ? 1 : 0;
  });
  ASSERT_GT(compared, 100);
  EXPECT_GT(fewer_checks, 20);
  EXPECT_GT(fewer_across_calls, 50);
}

// One question of the search for a plan keeping every link can fill rows by the hundred thousand
// (here, its second pass's proof that no assignment with a struck label exists): the
// search's check budget bounds each question too, within a row, and a spent budget leaves the
// proofs to the elimination rather than stopping the run.
TEST(TreeElimination, TheCheckBudgetOfTheSearchForAPlanKeepingEveryLinkBoundsEachQuestion) {
  constexpr std::size_t kValues = 300;
  Model model;
  std::vector<std::int64_t> own_labels(kValues);
  for (std::size_t v = 0; v < kValues; ++v) own_labels[v] = static_cast<std::int64_t>(v);
  for (int i = 0; i < 3; ++i) model.add_variable(own_labels);
  model.add_variable(std::vector<std::int64_t>{7});  // the child asks for a label no plan has
  // Each value has one support in each other variable: u + v = 0 (mod kValues); the three
  // together leave only (0, 0, 0) and (150, 150, 150).
  const auto sums_to_zero =
      std::make_shared<FunctionOracle>([](VariableId, ValueId u, VariableId, ValueId v) {
        return (u.index() + v.index()) % kValues == 0;
      });
  model.add_hard_constraint(VariableId(0), VariableId(1), sums_to_zero);
  model.add_hard_constraint(VariableId(1), VariableId(2), sums_to_zero);
  model.add_hard_constraint(VariableId(0), VariableId(2), sums_to_zero);
  TreeCsp tree{&model,
               {{VariableId(0), VariableId(1), VariableId(2)}, {VariableId(3)}},
               {std::nullopt, TreeLink{0, VariableId(0), 1.0}},
               nullptr};
  Assignment known(4);
  for (int x = 0; x < 3; ++x) known.assign(VariableId(x), ValueId(0));
  known.assign(VariableId(3), ValueId(0));
  constexpr std::uint64_t kBudget = 1000;
  TreeSolveOptions options;
  options.known_plans = {known};
  options.keep_every_link_work = kBudget;
  options.keep_every_link_only = true;
  const TreeOutcome alone = solve_tree(tree, options);
  EXPECT_EQ(alone.status, TreeStatus::kStopped);
  EXPECT_EQ(alone.stop_reason, StopReason::kBudget);
  EXPECT_LE(alone.compatibility_checks, kBudget + 2 * kValues);
  // Given room, the same search answers every question and finds no plan keeping the link.
  options.keep_every_link_work = 10'000'000;
  const TreeOutcome roomy = solve_tree(tree, options);
  EXPECT_EQ(roomy.status, TreeStatus::kStopped);
  EXPECT_GT(roomy.compatibility_checks, 100 * kBudget);
  // Most of those checks are the second pass's: the first pass's dives ask far fewer.
  options.keep_every_link_thorough = false;
  const TreeOutcome first_pass = solve_tree(tree, options);
  EXPECT_EQ(first_pass.status, TreeStatus::kStopped);
  EXPECT_LT(first_pass.compatibility_checks * 2, roomy.compatibility_checks);
  options.keep_every_link_thorough = true;
  // The dives' share of the work when the second pass follows: with none, the dives ask nothing
  // and the second pass asks what it asked after them; a quarter of a budget the dives alone would
  // spend stops them there, and the second pass still runs on what is left.
  options.keep_every_link_dive_share = 0.0;
  const TreeOutcome second_pass = solve_tree(tree, options);
  EXPECT_EQ(second_pass.status, TreeStatus::kStopped);
  // After the dives the second pass reads the rows they made, unless there is no room to keep
  // rows: then the two passes ask their checks apart.
  EXPECT_LT(roomy.compatibility_checks,
            second_pass.compatibility_checks + first_pass.compatibility_checks);
  {
    TreeSolveOptions without_room = options;
    without_room.keep_every_link_row_bytes = 0;
    const std::uint64_t second_alone = solve_tree(tree, without_room).compatibility_checks;
    without_room.keep_every_link_dive_share = 1.0;
    const std::uint64_t both = solve_tree(tree, without_room).compatibility_checks;
    without_room.keep_every_link_thorough = false;
    const std::uint64_t first_alone = solve_tree(tree, without_room).compatibility_checks;
    EXPECT_EQ(second_alone + first_alone, both);
    EXPECT_GT(both, roomy.compatibility_checks);
  }
  options.keep_every_link_work = first_pass.compatibility_checks + first_pass.nodes;
  options.keep_every_link_dive_share = 1.0;
  const TreeOutcome dives_take_all = solve_tree(tree, options);
  options.keep_every_link_dive_share = 0.25;
  const TreeOutcome dives_take_a_quarter = solve_tree(tree, options);
  // The dives spend it all and the second pass, left nothing, asks nothing.
  EXPECT_EQ(dives_take_all.compatibility_checks, first_pass.compatibility_checks);
  // Stopped at a quarter, the dives leave the second pass the rest, which it asks, within the
  // budget (and the row it was filling).
  EXPECT_GT(dives_take_a_quarter.compatibility_checks, dives_take_all.compatibility_checks);
  EXPECT_LE(dives_take_a_quarter.compatibility_checks, options.keep_every_link_work + 2 * kValues);
  options.keep_every_link_dive_share = 1.0;
  // With the elimination after it, a spent budget ends nothing: the optimum is proven.
  options.keep_every_link_work = kBudget;
  options.keep_every_link_only = false;
  const TreeOutcome proven = solve_tree(tree, options);
  EXPECT_EQ(proven.status, TreeStatus::kOptimal);
  EXPECT_EQ(proven.cost, 1.0);
  EXPECT_EQ(proven.lower_bound, 1.0);
}

// The second pass revises domains of a thousand values and more on the solver's threads, in
// batches: the outcome, the checks and the nodes are those of one thread, also when the budget
// stops it part way.
TEST(TreeElimination, TheSecondPassGivesTheSameAnswerOnEveryThreadCount) {
  constexpr std::size_t kValues = 2048;
  struct SumsToZero final : ConcurrentCompatibility {
    bool consistent(VariableId, ValueId u, VariableId, ValueId v) const override {
      return (u.index() + v.index()) % kValues == 0;
    }
  } sums_to_zero;
  Model model;
  std::vector<std::int64_t> own_labels(kValues);
  for (std::size_t v = 0; v < kValues; ++v) own_labels[v] = static_cast<std::int64_t>(v);
  for (int i = 0; i < 3; ++i) model.add_variable(own_labels);
  model.add_variable(std::vector<std::int64_t>{7});  // the child asks for a label no plan has
  const auto oracle =
      std::make_shared<FunctionOracle>([&](VariableId x, ValueId u, VariableId y, ValueId v) {
        return sums_to_zero.consistent(x, u, y, v);
      });
  model.add_hard_constraint(VariableId(0), VariableId(1), oracle);
  model.add_hard_constraint(VariableId(1), VariableId(2), oracle);
  model.add_hard_constraint(VariableId(0), VariableId(2), oracle);
  TreeCsp tree{&model,
               {{VariableId(0), VariableId(1), VariableId(2)}, {VariableId(3)}},
               {std::nullopt, TreeLink{0, VariableId(0), 1.0}},
               &sums_to_zero};
  Assignment known(4);
  for (int x = 0; x < 3; ++x) known.assign(VariableId(x), ValueId(0));
  known.assign(VariableId(3), ValueId(0));
  TreeSolveOptions options;
  options.known_plans = {known};
  options.keep_every_link_only = true;
  options.keep_every_link_dive_share = 0.0;  // the second pass only
  const auto on_threads = [&](int threads, std::uint64_t work) {
    options.threads = threads;
    options.keep_every_link_work = work;
    return solve_tree(tree, options);
  };
  const TreeOutcome whole = on_threads(1, 100'000'000);
  EXPECT_EQ(whole.status, TreeStatus::kStopped);
  EXPECT_GT(whole.compatibility_checks, 2 * kValues * kValues);  // whole rows, many of them
  for (const std::uint64_t work : {whole.compatibility_checks + whole.nodes, std::uint64_t{20000},
                                   (whole.compatibility_checks + whole.nodes) / 3}) {
    SCOPED_TRACE("work " + std::to_string(work));
    const TreeOutcome one = on_threads(1, work);
    const TreeOutcome two = on_threads(2, work);
    EXPECT_EQ(two.status, one.status);
    EXPECT_EQ(two.stop_reason, one.stop_reason);
    EXPECT_EQ(two.compatibility_checks, one.compatibility_checks);
    EXPECT_EQ(two.nodes, one.nodes);
    EXPECT_EQ(two.best, one.best);
  }
}

TEST(TreeElimination, RefusesAKnownPlanThatBreaksAHardConstraintOrIsIncomplete) {
  Model model;
  model.add_variable(std::vector<std::int64_t>{0, 1});
  model.add_variable(std::vector<std::int64_t>{0, 1});
  model.add_hard_constraint(VariableId(0), VariableId(1),
                            std::make_shared<FunctionOracle>([](VariableId, ValueId u, VariableId,
                                                                ValueId v) { return u != v; }));
  TreeCsp tree{&model, {{VariableId(0), VariableId(1)}}, {std::nullopt}, nullptr};
  TreeSolveOptions options;
  Assignment clash(2);
  clash.assign(VariableId(0), ValueId(1));
  clash.assign(VariableId(1), ValueId(1));
  options.known_plans = {clash};
  EXPECT_THROW(solve_tree(tree, options), Error);
  Assignment partial(2);
  partial.assign(VariableId(0), ValueId(0));
  options.known_plans = {partial};
  EXPECT_THROW(solve_tree(tree, options), Error);
  Assignment fine(2);
  fine.assign(VariableId(0), ValueId(0));
  fine.assign(VariableId(1), ValueId(1));
  options.known_plans = {fine};
  EXPECT_EQ(solve_tree(tree, options).status, TreeStatus::kOptimal);
}

TEST(TreeElimination, RefusesMalformedTrees) {
  Model model;
  model.add_variable(std::vector<std::int64_t>{0, 1});
  model.add_variable(std::vector<std::int64_t>{0});
  TreeCsp tree{&model, {{VariableId(0)}, {VariableId(1)}}, {std::nullopt, std::nullopt}, nullptr};
  tree.links[1] = TreeLink{0, VariableId(1), 1.0};  // the variable is not the parent's
  EXPECT_THROW(solve_tree(tree, {}), Error);
  tree.links[1] = TreeLink{0, VariableId(0), -1.0};
  EXPECT_THROW(solve_tree(tree, {}), Error);
  tree.links[1] = TreeLink{0, VariableId(0), 1.0};
  tree.links[0] = TreeLink{1, VariableId(1), 1.0};  // a cycle
  EXPECT_THROW(solve_tree(tree, {}), Error);
  tree.links[0] = std::nullopt;
  tree.clusters = {{VariableId(0)}};  // variable 1 in no cluster
  tree.links = {std::nullopt};
  EXPECT_THROW(solve_tree(tree, {}), Error);
}

}  // namespace
}  // namespace tenon::csp
