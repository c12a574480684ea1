// The chair of examples/chair.yaml: its known structure (one sequential pair with no shared grasp,
// so at least one regrasp), the anytime planner reaching that minimum, and the naive baseline
// proving it.

#include <gtest/gtest.h>

#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "planners/budget.h"
#include "planners/small_problems.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/plan_export.h"
#include "tenon/planners/planner.h"
#include "tenon/validate/validate.h"

namespace tenon::planners {
namespace {

const std::string kChair = std::string(TENON_SOURCE_DIR) + "/examples/chair.yaml";

const tenon::testing::LoadedProblem& chair() {
  return tenon::testing::loaded(kChair);
}

using tenon::testing::solve_within;

// The backtracking calls the naive planner with label arc consistency needs on the chair: one per
// combination of transfers it drops, far fewer than this.
constexpr std::uint64_t kNaiveChairCalls = 5000;

using GraspSet = std::set<scene::GraspIdentity>;

GraspSet grasps_of(const domain::Variable& variable) {
  GraspSet seen;
  for (const auto& value : variable.values) seen.insert(value.identity());
  return seen;
}

// Sequential pairs whose consumer input shares no grasp identity with any producer input: each
// needs a regrasp in every plan.
std::vector<std::string> pairs_without_shared_grasps() {
  const auto& p = chair();
  std::vector<std::string> names;
  for (const auto& pair : p.problem.sequential_pairs) {
    const GraspSet consumed =
        grasps_of(p.domains.variable(p.domains.variable_of(pair.consumer, pair.consumer_input)));
    std::size_t shared = 0;
    for (VariableId x : p.domains.of_operation[pair.producer.index()]) {
      for (const auto& grasp : grasps_of(p.domains.variable(x))) shared += consumed.count(grasp);
    }
    if (shared == 0) {
      names.push_back(p.problem.operation(pair.producer).name + " -> " +
                      p.problem.operation(pair.consumer).name);
    }
  }
  return names;
}

std::string describe(const std::vector<validate::Violation>& violations) {
  std::ostringstream out;
  for (const auto& v : violations)
    out << "[" << v.kind << "] " << v.operation << " " << v.input << ": " << v.message << "\n";
  return out.str();
}

TEST(Chair, ExactlyOnePairSharesNoGraspSoOneRegraspIsTheLowerBound) {
  const auto& p = chair();
  ASSERT_TRUE(p.domains.empty_variables().empty());
  EXPECT_EQ(p.problem.operations.size(), 11u);
  EXPECT_EQ(p.problem.sequential_pairs.size(), 10u);
  EXPECT_EQ(pairs_without_shared_grasps(), std::vector<std::string>{"pick_side_a -> attach_back"});
}

// The anytime planner with its defaults reaches the one-regrasp minimum within this many solver
// calls for the seeds below; the budget makes the run the same on any machine.
constexpr std::uint64_t kChairCalls = 1000;

TEST(Chair, AnytimeReachesTheOneRegraspMinimumAndThePlanValidates) {
  const auto& p = chair();
  GraspCsp csp(p.problem, p.domains);
  const std::uint64_t seed = 1;
  SCOPED_TRACE("tenon plan " + kChair + " --target-regrasps 1 --seed " + std::to_string(seed));
  const auto planner = make_planner(kAnytimePlanner);
  const auto result = solve_within(*planner, csp, {.seed = seed},
                                   {.budget = {.solver_calls = kChairCalls}, .target_regrasps = 1});
  ASSERT_TRUE(result.best.has_value());
  std::cout << "[ figures  ] chair anytime (min-conflicts): " << result.regrasps
            << " regrasps after " << result.seconds << " s, stopped by "
            << to_string(result.stopped_by) << ", " << result.trace.size() << " trace points, "
            << result.solver_calls << " solver calls\n";
  EXPECT_EQ(result.stopped_by, StopReason::kTarget);
  EXPECT_EQ(result.regrasps, 1);  // the lower bound of the structure test
  const auto document = make_plan_document(csp, result, std::string(kAnytimePlanner), seed, {});
  const auto report = validate::validate_plan(p.problem, document);
  EXPECT_TRUE(report.valid()) << describe(report.violations);
  EXPECT_EQ(report.configurations_checked, 18);
  EXPECT_EQ(report.transfers_checked, result.transfers);
}

// The minimum is one regrasp: the structure gives the lower bound and anytime reaches it. The
// naive baseline agrees: with label arc consistency it runs to its end on the chair and proves
// that minimum. (With the paper's plain forward checking it does not finish in any time a test
// can wait for; docs/results.md.)
TEST(Chair, NaiveWithLabelArcConsistencyProvesTheMinimumAnytimeReaches) {
  const auto& p = chair();
  ASSERT_EQ(pairs_without_shared_grasps().size(), 1u);  // lower bound: one regrasp
  int minimum = -1;
  {
    GraspCsp csp(p.problem, p.domains);
    const auto planner = make_planner(kAnytimePlanner);
    const auto result =
        solve_within(*planner, csp, {.seed = 2},
                     {.budget = {.solver_calls = kChairCalls}, .target_regrasps = 1});
    ASSERT_TRUE(result.best.has_value());
    ASSERT_EQ(result.regrasps, 1) << "anytime (seed 2) did not reach the lower bound";
    EXPECT_TRUE(validate::validate_plan(
                    p.problem, make_plan_document(csp, result, std::string(kAnytimePlanner), 2, {}))
                    .valid());
    minimum = result.regrasps;
  }
  GraspCsp csp(p.problem, p.domains);
  const auto planner = make_planner(kNaivePlanner);
  const auto naive = solve_within(*planner, csp, {.seed = 1, .label_arc_consistency = true},
                                  {.budget = {.solver_calls = kNaiveChairCalls}});
  std::cout << "[ figures  ] chair naive with label arc consistency: "
            << (naive.best ? std::to_string(naive.regrasps) + " regrasps" : std::string("no plan"))
            << ", stopped by " << to_string(naive.stopped_by) << " after " << naive.seconds
            << " s, " << naive.solver_calls << " backtracking calls\n";
  ASSERT_EQ(naive.stopped_by, StopReason::kCompleted);
  ASSERT_TRUE(naive.best.has_value());
  EXPECT_TRUE(naive.optimal);
  EXPECT_EQ(naive.regrasps, minimum);
  const auto report = validate::validate_plan(
      p.problem, make_plan_document(csp, naive, std::string(kNaivePlanner), 1, {}));
  EXPECT_TRUE(report.valid()) << describe(report.violations);
}

}  // namespace
}  // namespace tenon::planners
