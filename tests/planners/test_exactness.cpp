// The optimal planners against a brute-force minimum computed without any CSP solver.
//
// The brute force: for each operation, every combination of grasp identities (part, grasp) of its
// inputs for which some choice of configurations is pairwise collision-free, found by exhaustive
// search over the configurations with those grasps; then, since every assembly is consumed by at
// most one operation, the fewest regrasps over one such combination per operation by dynamic
// programming over the assembly tree, where a sequential pair needs no regrasp when one input of
// the producer and the consumer's input carry the same grasp identity.

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "planners/budget.h"
#include "planners/small_problems.h"
#include "tenon/csp/enumerate.h"
#include "tenon/domain/robot_collision.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/planner.h"

namespace tenon::planners {
namespace {

using tenon::testing::data_file;
using tenon::testing::loaded;
using tenon::testing::solve_within;

// Solver calls far above what the optimal planners need to finish on the small problems.
constexpr std::uint64_t kFinishCalls = 2000;

using scene::GraspIdentity;
using GraspTuple = std::vector<GraspIdentity>;  // one per input of an operation

// Every grasp tuple of one operation that a collision-free choice of configurations realizes.
std::set<GraspTuple> feasible_tuples(const domain::Domains& domains, OperationId operation,
                                     domain::RobotCollisionQuery& query) {
  const auto& variables = domains.of_operation.at(operation.index());
  const std::size_t k = variables.size();
  // Values of each variable grouped by grasp identity.
  std::vector<std::map<GraspIdentity, std::vector<ValueId>>> by_grasp(k);
  for (std::size_t i = 0; i < k; ++i) {
    const auto& values = domains.variable(variables[i]).values;
    for (std::size_t v = 0; v < values.size(); ++v)
      by_grasp[i][values[v].identity()].push_back(ValueId(v));
  }
  std::set<GraspTuple> result;
  GraspTuple tuple(k);
  std::vector<ValueId> chosen(k);
  // Is there a pairwise collision-free choice of values with the grasps in `tuple`?
  std::function<bool(std::size_t)> realizable = [&](std::size_t i) {
    if (i == k) return true;
    for (const ValueId v : by_grasp[i].at(tuple[i])) {
      bool free = true;
      for (std::size_t j = 0; j < i && free; ++j)
        free = !query.collide(variables[j], chosen[j], variables[i], v);
      if (!free) continue;
      chosen[i] = v;
      if (realizable(i + 1)) return true;
    }
    return false;
  };
  std::function<void(std::size_t)> each_tuple = [&](std::size_t i) {
    if (i == k) {
      if (realizable(0)) result.insert(tuple);
      return;
    }
    for (const auto& [grasp, values] : by_grasp[i]) {
      tuple[i] = grasp;
      each_tuple(i + 1);
    }
  };
  each_tuple(0);
  return result;
}

struct BruteForce {
  std::vector<std::set<GraspTuple>> tuples;  // per operation
  int minimum_regrasps = -1;                 // of the plans of least regrasp cost
  double minimum_cost = -1.0;
};

BruteForce brute_force(const scene::Problem& problem, const domain::Domains& domains) {
  BruteForce out;
  domain::RobotCollisionQuery query(domains, *problem.team.model);
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    out.tuples.push_back(feasible_tuples(domains, OperationId(o), query));
  }
  // Children of each operation: (producer, consumer input) pairs. Each operation produces at most
  // one consumed assembly, so the pairs form a forest and the operations are in producer order.
  struct Child {
    std::size_t producer;
    InputIndex input;
    double regrasp_cost;
  };
  std::vector<std::vector<Child>> children(problem.operations.size());
  std::vector<int> parents(problem.operations.size(), 0);
  for (const auto& pair : problem.sequential_pairs) {
    children[pair.consumer.index()].push_back(
        {pair.producer.index(), pair.consumer_input, pair.regrasp_cost});
    ++parents[pair.producer.index()];
  }
  for (int p : parents)
    EXPECT_LE(p, 1) << "an assembly consumed twice: the dynamic program does not apply";
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  // cost[o][t]: the least (regrasp cost, regrasps) in the subtree of o when o takes its t-th
  // feasible tuple.
  using Cost = std::pair<double, int>;
  std::vector<std::vector<Cost>> cost(problem.operations.size());
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    for (const auto& tuple : out.tuples[o]) {
      Cost total{0.0, 0};
      for (const Child& child : children[o]) {
        Cost best{kInfinity, 0};
        std::size_t t = 0;
        for (const auto& produced : out.tuples[child.producer]) {
          const bool kept = std::find(produced.begin(), produced.end(),
                                      tuple[child.input.index()]) != produced.end();
          const Cost& below = cost[child.producer][t];
          best = std::min(best,
                          kept ? below : Cost{below.first + child.regrasp_cost, below.second + 1});
          ++t;
        }
        total = {total.first + best.first, total.second + best.second};
      }
      cost[o].push_back(total);
    }
  }
  Cost minimum{0.0, 0};
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    if (parents[o] != 0) continue;    // counted in its consumer
    if (cost[o].empty()) return out;  // an operation with no collision-free assignment
    const Cost least = *std::min_element(cost[o].begin(), cost[o].end());
    minimum = {minimum.first + least.first, minimum.second + least.second};
  }
  out.minimum_cost = minimum.first;
  out.minimum_regrasps = minimum.second;
  return out;
}

const BruteForce& brute_force_of(const std::string& name) {
  static std::map<std::string, BruteForce> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const auto& p = loaded(data_file(name + ".yaml"));
    it = cache.emplace(name, brute_force(p.problem, p.domains)).first;
  }
  return it->second;
}

class Exactness : public ::testing::TestWithParam<std::string> {
 protected:
  const tenon::testing::LoadedProblem& p() const { return loaded(data_file(GetParam() + ".yaml")); }
};

std::string reproduce(const std::string& problem, const std::string& planner,
                      LocalSearch local_search, std::uint64_t seed) {
  std::ostringstream out;
  out << "tenon plan " << data_file(problem + ".yaml") << " --planner " << planner
      << " --local-search " << to_string(local_search) << " --seed " << seed;
  return out.str();
}

// The brute force's per-operation grasp tuples agree with csp::enumerate_solutions on the grasp
// CSP wherever the operation is small enough to enumerate.
TEST_P(Exactness, BruteForceTuplesAgreeWithEnumerationOfTheGraspCsp) {
  const auto& brute = brute_force_of(GetParam());
  GraspCsp csp(p().problem, p().domains);
  int enumerated = 0;
  for (std::size_t o = 0; o < p().problem.operations.size(); ++o) {
    const auto& variables = csp.operation_variables(OperationId(o));
    double product = 1;
    for (VariableId x : variables) product *= static_cast<double>(csp.model().domain_size(x));
    if (product > 2e6) continue;
    csp::SearchSpec spec;
    spec.free = variables;
    std::set<GraspTuple> tuples;
    for (const auto& solution : csp::enumerate_solutions(csp.model(), spec)) {
      GraspTuple tuple;
      for (VariableId x : variables)
        tuple.push_back(p().domains.variable(x).values.at(solution.value(x).index()).identity());
      tuples.insert(tuple);
    }
    EXPECT_EQ(tuples, brute.tuples[o]) << "operation " << p().problem.operations[o].name;
    ++enumerated;
  }
  EXPECT_GT(enumerated, 0);
}

// The grasp CSP's slots are the sequential pairs, one candidate per producer input, and in a plan
// a slot's transfer is the first candidate whose producer robot holds the grasp identity the
// consumer's robot holds (the brute force's definition of a pair without a regrasp).
TEST_P(Exactness, TransfersAreTheFirstProducerInputsThatKeepTheGrasp) {
  const auto& problem = p().problem;
  const auto& domains = p().domains;
  GraspCsp csp(problem, domains);
  const auto planner = make_planner(kAnytimePlanner);
  const auto result =
      solve_within(*planner, csp, {.seed = 1}, {.budget = {.solver_calls = kFinishCalls}});
  ASSERT_TRUE(result.best.has_value());
  const auto held = [&](VariableId x) {
    return domains.variable(x).values.at(result.best->value(x).index()).identity();
  };
  ASSERT_EQ(csp.slots().size(), problem.sequential_pairs.size());
  ASSERT_EQ(result.transfer_via.size(), problem.sequential_pairs.size());
  for (std::size_t s = 0; s < problem.sequential_pairs.size(); ++s) {
    const auto& pair = problem.sequential_pairs[s];
    const TransferSlot& slot = csp.slot(SlotIndex(s));
    EXPECT_EQ(slot.pair.consumer, pair.consumer);
    EXPECT_EQ(slot.consumer_variable, domains.variable_of(pair.consumer, pair.consumer_input));
    EXPECT_EQ(domains.variable(slot.consumer_variable).input, pair.consumer_input);
    const auto& producer = problem.operation(pair.producer);
    ASSERT_EQ(slot.candidates.size(), producer.inputs.size());
    std::optional<CandidateIndex> keeps;
    for (std::size_t c = 0; c < slot.candidates.size(); ++c) {
      const TransferCandidate& candidate = slot.candidate(CandidateIndex(c));
      EXPECT_EQ(candidate.producer_input, InputIndex(c));
      EXPECT_EQ(candidate.producer_variable, domains.variable_of(pair.producer, InputIndex(c)));
      if (!keeps && held(candidate.producer_variable) == held(slot.consumer_variable)) {
        keeps = CandidateIndex(c);
      }
    }
    EXPECT_EQ(result.transfer_via[s], keeps) << "slot " << s;
  }
}

TEST_P(Exactness, OptimalPlannersFindTheBruteForceMinimum) {
  const int minimum = brute_force_of(GetParam()).minimum_regrasps;
  ASSERT_GE(minimum, 0) << GetParam() << " is infeasible";
  std::cout << "[ figures  ] " << GetParam() << ": brute-force minimum " << minimum << " of "
            << p().problem.sequential_pairs.size() << " potential transfers\n";
  struct Optimal {
    std::string_view planner;
    LocalSearch local_search;
  };
  for (const Optimal& which : {Optimal{kNaivePlanner, LocalSearch::kMinConflicts},
                               Optimal{kAnytimePlanner, LocalSearch::kComplete},
                               Optimal{kAnytimePlanner, LocalSearch::kDecomposed},
                               Optimal{kExactPlanner, LocalSearch::kMinConflicts}}) {
    for (const std::uint64_t seed : {1u, 2u, 3u, 4u}) {
      SCOPED_TRACE(reproduce(GetParam(), std::string(which.planner), which.local_search, seed));
      GraspCsp csp(p().problem, p().domains);
      const auto planner = make_planner(which.planner);
      ASSERT_TRUE(planner->proves_optimality({.local_search = which.local_search}));
      const auto result =
          solve_within(*planner, csp, {.seed = seed, .local_search = which.local_search},
                       {.budget = {.solver_calls = kFinishCalls}});
      std::cout << "[ figures  ] " << GetParam() << " " << which.planner << " "
                << to_string(which.local_search) << " seed " << seed << ": " << result.solver_calls
                << " solver calls\n";
      ASSERT_EQ(result.stopped_by, StopReason::kCompleted);
      ASSERT_TRUE(result.best.has_value());
      EXPECT_TRUE(result.optimal);
      EXPECT_EQ(result.regrasps, minimum);
    }
  }
}

TEST_P(Exactness, MinConflictsNeverBeatsTheMinimum) {
  const int minimum = brute_force_of(GetParam()).minimum_regrasps;
  ASSERT_GE(minimum, 0);
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE(
        reproduce(GetParam(), std::string(kAnytimePlanner), LocalSearch::kMinConflicts, seed));
    GraspCsp csp(p().problem, p().domains);
    const auto planner = make_planner(kAnytimePlanner);
    const auto result =
        solve_within(*planner, csp, {.seed = seed, .local_search = LocalSearch::kMinConflicts},
                     {.budget = {.solver_calls = kFinishCalls}});
    std::cout << "[ figures  ] " << GetParam() << " " << kAnytimePlanner << " min-conflicts seed "
              << seed << ": " << result.solver_calls << " solver calls, stopped by "
              << to_string(result.stopped_by) << "\n";
    ASSERT_TRUE(result.best.has_value());
    EXPECT_GE(result.regrasps, minimum);
    for (const auto& point : result.trace) EXPECT_GE(point.regrasps, minimum);
    if (result.optimal) {
      EXPECT_EQ(result.regrasps, minimum);
    }
  }
}

// With unequal regrasp costs: the exact and naive planners find the brute force's least cost,
// anytime with min-conflicts never goes below it, and every planner reports the cost.
class WeightedExactness : public Exactness {};

TEST_P(WeightedExactness, PlannersMinimizeTheRegraspCost) {
  const double minimum = brute_force_of(GetParam()).minimum_cost;
  ASSERT_GE(minimum, 0.0) << GetParam() << " is infeasible";
  std::cout << "[ figures  ] " << GetParam() << ": brute-force least regrasp cost " << minimum
            << "\n";
  for (const std::string_view name : {kExactPlanner, kNaivePlanner, kAnytimePlanner}) {
    for (const std::uint64_t seed : {1u, 2u}) {
      SCOPED_TRACE(reproduce(GetParam(), std::string(name), LocalSearch::kMinConflicts, seed));
      GraspCsp csp(p().problem, p().domains);
      const auto planner = make_planner(name);
      const auto result =
          solve_within(*planner, csp, {.seed = seed}, {.budget = {.solver_calls = kFinishCalls}});
      ASSERT_TRUE(result.best.has_value());
      EXPECT_EQ(result.regrasp_cost, csp.regrasp_cost(*result.best));
      EXPECT_GE(result.regrasp_cost, minimum);
      if (name != kAnytimePlanner) {
        EXPECT_EQ(result.stopped_by, StopReason::kCompleted);
        EXPECT_TRUE(result.optimal);
        EXPECT_EQ(result.regrasp_cost, minimum);
      }
      if (result.optimal) {
        EXPECT_EQ(result.regrasp_cost, minimum);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(WeightedProblems, WeightedExactness,
                         ::testing::Values("small_tight_weighted", "small_chain_weighted"),
                         [](const auto& info) { return info.param; });

INSTANTIATE_TEST_SUITE_P(SmallProblems, Exactness,
                         ::testing::ValuesIn(tenon::testing::small_problem_names()),
                         [](const auto& info) { return info.param; });

// The tight problem is tight: every sequential pair shares grasps, so no regrasp is forced by the
// grasps alone, yet robot-robot collisions in the bundle operation force one.
TEST(SmallTight, CollisionsBetweenRobotsForceTheRegrasp) {
  const auto& p = loaded(data_file("small_tight.yaml"));
  for (const auto& pair : p.problem.sequential_pairs) {
    const auto& consumer =
        p.domains.variable(p.domains.variable_of(pair.consumer, pair.consumer_input));
    std::set<GraspIdentity> consumed;
    for (const auto& value : consumer.values) consumed.insert(value.identity());
    std::size_t shared = 0;
    for (VariableId x : p.domains.of_operation[pair.producer.index()]) {
      for (const auto& value : p.domains.variable(x).values)
        shared += consumed.count(value.identity());
    }
    EXPECT_GT(shared, 0u) << p.problem.operation(pair.producer).name;
  }
  EXPECT_EQ(brute_force_of("small_tight").minimum_regrasps, 1);
}

}  // namespace
}  // namespace tenon::planners
