// The exported cost network against the grasp CSP: its forbidden pairs are the collision query's,
// its cost of a plan is the plan's regrasps, and toulbar2's optimum on it is the naive planner's.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <memory>

#include "exchange/toulbar2_run.h"
#include "planners/budget.h"
#include "planners/small_problems.h"
#include "tenon/core/error.h"
#include "tenon/exchange/cost_network.h"
#include "tenon/exchange/toulbar2.h"
#include "tenon/exchange/value_map.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/registry.h"
#include "tenon/validate/validate.h"

namespace tenon::exchange {
namespace {

using tenon::testing::data_file;
using tenon::testing::loaded;

// The cost of a full assignment of the network's variables.
Cost network_cost(const CostNetwork& network, const std::vector<std::size_t>& values) {
  Cost total = 0;
  for (const auto& function : network.functions) {
    Cost cost = function.default_cost;
    for (std::size_t k = 0; k < function.tuple_count(); ++k) {
      const auto listed = function.tuple(k);
      bool same = true;
      for (std::size_t i = 0; i < function.arity(); ++i) {
        same = same && listed[i] == values[function.scope[i]];
      }
      if (same) cost = function.costs[k];
    }
    total += cost;
  }
  return total;
}

// The cheapest cost over the transfer variables for the configurations of `assignment`: each
// transfer variable is tried on its own value by value (they share no function).
Cost cheapest_completion(const CostNetwork& network, const csp::Assignment& assignment) {
  std::vector<std::size_t> values(network.variables.size(), 0);
  for (std::size_t x = 0; x < assignment.size(); ++x) {
    values[x] = assignment.value(VariableId(x)).index();
  }
  for (std::size_t t = assignment.size(); t < network.variables.size(); ++t) {
    Cost best = std::numeric_limits<Cost>::max();
    std::size_t best_value = 0;
    for (std::size_t value = 0; value < network.variables[t].domain_size; ++value) {
      values[t] = value;
      if (const Cost cost = network_cost(network, values); cost < best) {
        best = cost;
        best_value = value;
      }
    }
    values[t] = best_value;
  }
  return network_cost(network, values);
}

planners::PlannerResult naive_optimum(planners::GraspCsp& csp) {
  const auto planner = planners::make_planner("naive");
  const auto result = tenon::testing::solve_within(*planner, csp, {}, {});
  EXPECT_TRUE(result.optimal);
  return result;
}

TEST(CostNetwork, ForbidsExactlyThePairsTheCollisionQueryReports) {
  const auto& p = loaded(data_file("small_pair.yaml"));
  planners::GraspCsp csp(p.problem, p.domains);
  const CostNetwork network = build_cost_network(csp).value();
  domain::RobotCollisionQuery query(p.domains, *p.problem.team.model);
  int forbidden = 0, checked = 0;
  for (const auto& variables : p.domains.of_operation) {
    if (variables.size() < 2) continue;
    const auto x = variables[0], y = variables[1];
    for (std::size_t u = 0; u < p.domains.variable(x).values.size(); ++u) {
      for (std::size_t v = 0; v < p.domains.variable(y).values.size(); ++v) {
        std::vector<std::size_t> values(network.variables.size(), 0);
        values[x.index()] = u;
        values[y.index()] = v;
        const bool collide = query.collide(x, ValueId(u), y, ValueId(v));
        // Transfer variables at "regrasp" cost the same whatever the configurations.
        EXPECT_EQ(network_cost(network, values) >= network.top, collide) << u << " " << v;
        forbidden += collide;
        ++checked;
      }
    }
  }
  EXPECT_GT(forbidden, 0);
  EXPECT_LT(forbidden, checked);
}

// A stop ends the checks within one value's row and leaves no network to write: one asked from
// the start stops them before any row, one asked after a few rows before the last.
TEST(CostNetwork, AStopEndsTheChecksAndReturnsNoNetwork) {
  const auto& p = loaded(data_file("small_chain.yaml"));
  planners::GraspCsp csp(p.problem, p.domains);
  const std::uint64_t total = configuration_pairs(p.domains).total;
  ASSERT_GT(total, 0U);
  std::uint64_t rows_seen = 0, last_checked = 0;
  const auto count_rows = [&](std::uint64_t checked, std::uint64_t) {
    ++rows_seen;
    last_checked = checked;
  };
  auto flag = std::make_shared<StopFlag>();
  flag->request();
  EXPECT_FALSE(build_cost_network(csp, count_rows, stop_on_flag(flag)).has_value());
  EXPECT_EQ(rows_seen, 0U);

  int asked = 0;
  const auto after_three_rows =
      stop_when([&asked] { return ++asked > 3 ? StopReason::kInterrupt : StopReason::kNone; });
  EXPECT_FALSE(build_cost_network(csp, count_rows, after_three_rows).has_value());
  EXPECT_EQ(rows_seen, 3U) << "the checks went on past the stop, or stopped before it";
  EXPECT_LT(last_checked, total);

  rows_seen = 0;
  const auto whole =
      build_cost_network(csp, count_rows, stop_on_flag(std::make_shared<StopFlag>()));
  ASSERT_TRUE(whole.has_value());
  EXPECT_EQ(last_checked, total);
  EXPECT_EQ(whole->tuple_count(), build_cost_network(csp).value().tuple_count());
}

TEST(CostNetwork, PricesEveryPlanAtItsRegraspsAndTopIsAboveThemAll) {
  for (const auto& name : tenon::testing::small_problem_names()) {
    SCOPED_TRACE(name);
    const auto& p = loaded(data_file(name + ".yaml"));
    planners::GraspCsp csp(p.problem, p.domains);
    const CostNetwork network = build_cost_network(csp).value();
    EXPECT_EQ(network.top, static_cast<Cost>(csp.slots().size()) + 1);
    const auto result = naive_optimum(csp);
    ASSERT_TRUE(result.best);
    EXPECT_EQ(cheapest_completion(network, *result.best), result.regrasps);
  }
}

class Toulbar2CrossCheck : public ::testing::TestWithParam<Format> {};

// Exports, solves with toulbar2, reads the solution back and validates the plan.
void expect_toulbar2_agrees(const scene::Problem& problem, const domain::Domains& domains,
                            int expected_regrasps, Format format) {
  planners::GraspCsp csp(problem, domains);
  const CostNetwork network = build_cost_network(csp).value();
  tenon::testing::TempFolder folder;
  const std::string file = folder.file(std::string("network.") + std::string(to_string(format)));
  const std::string solution_file = folder.file("solution.txt");
  std::ofstream(file) << to_text(network, format);
  const auto outcome = tenon::testing::run_toulbar2(file, solution_file, folder);
  ASSERT_TRUE(outcome.optimum) << "toulbar2 printed no optimum:\n" << outcome.output;
  EXPECT_EQ(*outcome.optimum, expected_regrasps);
  const ValueMap map = read_value_map(value_map_json(csp, network, format), "map");
  const auto solution =
      read_solution(tenon::testing::slurp(solution_file), solution_file, map.domain_sizes);
  EXPECT_EQ(network_cost(network, solution), *outcome.optimum);
  const auto document = plan_from_solution(csp, map, solution, solution_file);
  EXPECT_EQ(document.regrasps, expected_regrasps);
  const auto report = validate::validate_plan(problem, document);
  EXPECT_TRUE(report.valid()) << report.violations.size() << " violations, the first: "
                              << (report.valid() ? "" : report.violations.front().message);
}

TEST_P(Toulbar2CrossCheck, OptimumIsTheNaivePlannersOnTheSmallProblems) {
  TENON_SKIP_WITHOUT_TOULBAR2();
  for (const auto& name : tenon::testing::small_problem_names()) {
    SCOPED_TRACE(name);
    const auto& p = loaded(data_file(name + ".yaml"));
    planners::GraspCsp csp(p.problem, p.domains);
    const auto result = naive_optimum(csp);
    expect_toulbar2_agrees(p.problem, p.domains, result.regrasps, GetParam());
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, Toulbar2CrossCheck,
                         ::testing::Values(Format::kWcsp, Format::kCfn),
                         [](const auto& info) { return std::string(to_string(info.param)); });

// The chair at a resolution toulbar2 takes in seconds; anytime with the decomposed local search
// proves its optimum there.
TEST(CoarseChair, Toulbar2sOptimumIsTheOneAnytimeProves) {
  TENON_SKIP_WITHOUT_TOULBAR2();
  const scene::ResolutionOverride coarse{.base_distance_step = 0.12,
                                         .base_yaw_step = 60.0 * kPi / 180.0};
  const auto problem =
      io::load_problem(std::string(TENON_SOURCE_DIR) + "/examples/chair.yaml", coarse);
  const auto domains = domain::build_domains(problem, {});
  planners::GraspCsp csp(problem, domains);
  planners::PlannerOptions options;
  options.local_search = planners::LocalSearch::kDecomposed;
  const auto planner = planners::make_planner("anytime");
  const auto result = tenon::testing::solve_within(*planner, csp, options, {});
  ASSERT_TRUE(result.optimal);
  expect_toulbar2_agrees(problem, domains, result.regrasps, Format::kWcsp);
}

TEST(Solution, RefusesTextThatIsNotOneIndexPerVariable) {
  const std::vector<std::size_t> sizes{3, 2};
  EXPECT_EQ(read_solution("2 1\n", "s", sizes), (std::vector<std::size_t>{2, 1}));
  EXPECT_THROW((void)read_solution("", "s", sizes), InputError);
  EXPECT_THROW((void)read_solution("1", "s", sizes), InputError);
  EXPECT_THROW((void)read_solution("1 1 1", "s", sizes), InputError);
  EXPECT_THROW((void)read_solution("1 x", "s", sizes), InputError);
  EXPECT_THROW((void)read_solution("3 0", "s", sizes), InputError);
  EXPECT_THROW((void)read_solution("-1 0", "s", sizes), InputError);
}

TEST(ValueMap, RecordsTheDiscretizationAndEveryDomainSize) {
  const auto& p = loaded(data_file("small_chain.yaml"));
  planners::GraspCsp csp(p.problem, p.domains);
  const CostNetwork network = build_cost_network(csp).value();
  const ValueMap map = read_value_map(value_map_json(csp, network, Format::kWcsp), "map");
  EXPECT_EQ(map.problem_name, p.problem.name);
  EXPECT_EQ(map.discretization.base_yaw_step, p.problem.discretization.base_yaw_step);
  EXPECT_EQ(map.discretization.grasp_step, p.problem.discretization.grasp_step);
  EXPECT_EQ(map.configuration_variables, p.domains.variables.size());
  ASSERT_EQ(map.domain_sizes.size(), network.variables.size());
  for (std::size_t i = 0; i < network.variables.size(); ++i) {
    EXPECT_EQ(map.domain_sizes[i], network.variables[i].domain_size);
  }
  EXPECT_THROW((void)read_value_map("{}", "map"), InputError);
  EXPECT_THROW((void)read_value_map("not json", "map"), InputError);
}

}  // namespace
}  // namespace tenon::exchange
