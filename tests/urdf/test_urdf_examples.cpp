// The examples with robots read from URDF files: they load, plan to their documented optimum and
// validate.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "planners/budget.h"
#include "planners/small_problems.h"
#include "tenon/planners/plan_export.h"
#include "tenon/planners/registry.h"
#include "tenon/validate/validate.h"

namespace tenon {
namespace {

const std::string kExamples = std::string(TENON_SOURCE_DIR) + "/examples/";

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The file from `tenon: 1` on, without its robots block (the lines from `robots:` up to the next
// top-level key).
std::string without_robots(const std::string& text) {
  std::istringstream in(text.substr(text.find("tenon: 1")));
  std::ostringstream out;
  bool in_robots = false;
  for (std::string line; std::getline(in, line);) {
    const bool top_level = !line.empty() && line[0] != ' ' && line[0] != '#';
    if (top_level) in_robots = line.rfind("robots:", 0) == 0;
    if (!in_robots) out << line << "\n";
  }
  return out.str();
}

TEST(ChairUrdf, DiffersFromTheChairInItsRobotsOnly) {
  EXPECT_EQ(without_robots(text_of(kExamples + "chair-urdf.yaml")),
            without_robots(text_of(kExamples + "chair.yaml")));
}

// Exact planning proves the optimum: one regrasp, as with the built-in youBot.
planners::PlannerResult exact_optimum(const testing::LoadedProblem& p) {
  planners::GraspCsp csp(p.problem, p.domains);
  return testing::solve_within(*planners::make_planner(planners::kExactPlanner), csp,
                               {.threads = 2}, {.budget = {.solver_calls = 100'000'000}});
}

TEST(ChairUrdf, ReachesTheChairsOptimumAndValidates) {
  const testing::LoadedProblem& p = testing::loaded(kExamples + "chair-urdf.yaml");
  ASSERT_EQ(p.problem.team.model->name(), "urdf:youbot");
  const planners::PlannerResult result = exact_optimum(p);
  ASSERT_TRUE(result.best.has_value());
  EXPECT_TRUE(result.optimal);
  EXPECT_EQ(result.regrasps, 1);
  std::printf("[ figures  ] chair with the youBot URDF, exact: %d regrasps, optimal %d\n",
              result.regrasps, result.optimal ? 1 : 0);
  planners::GraspCsp csp(p.problem, p.domains);
  const auto document =
      planners::make_plan_document(csp, result, std::string(planners::kExactPlanner), 1, {});
  EXPECT_TRUE(validate::validate_plan(p.problem, document).valid());
}

}  // namespace
}  // namespace tenon
