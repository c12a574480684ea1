// The planner registry and the parameter descriptions: names, capabilities, the text form of
// every value, budgets, the front door's refusal of incomplete domains, and docs/options.md.

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "planners/budget.h"
#include "planners/small_problems.h"
#include "tenon/core/error.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/parameters.h"
#include "tenon/planners/planner.h"

namespace tenon::planners {
namespace {

using tenon::testing::data_file;
using tenon::testing::loaded;
using tenon::testing::solve_within;

TEST(Registry, ListsEachPlannerOnceWithTheDefaultFirst) {
  std::set<std::string> names;
  for (const PlannerInfo& info : planner_registry()) {
    EXPECT_TRUE(names.insert(std::string(info.name)).second) << info.name << " listed twice";
    EXPECT_FALSE(info.help.empty()) << info.name;
    ASSERT_TRUE(info.make) << info.name;
    const auto planner = info.make();
    EXPECT_EQ(planner->name(), info.name);
    EXPECT_EQ(&planner->info(), &info);
    EXPECT_EQ(make_planner(info.name)->name(), info.name);
  }
  EXPECT_EQ(default_planner().name, kAnytimePlanner);
  EXPECT_EQ(planner_names(), (std::vector<std::string>{"anytime", "naive", "exact"}));
}

TEST(Registry, UnknownPlannerIsInvalidInputNamingTheChoices) {
  EXPECT_EQ(find_planner("simulated-annealing"), nullptr);
  EXPECT_FALSE(is_anytime_planner("simulated-annealing"));
  try {
    (void)make_planner("simulated-annealing");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find("choose anytime, naive or exact"), std::string::npos)
        << e.what();
  }
}

TEST(Registry, CapabilitiesFollowTheOptions) {
  const PlannerInfo& anytime = planner_info(kAnytimePlanner);
  const PlannerInfo& naive = planner_info(kNaivePlanner);
  EXPECT_TRUE(anytime.anytime);
  EXPECT_TRUE(is_anytime_planner(kAnytimePlanner));
  EXPECT_FALSE(naive.anytime);
  EXPECT_FALSE(anytime.proves_optimality({.local_search = LocalSearch::kMinConflicts}));
  EXPECT_TRUE(anytime.proves_optimality({.local_search = LocalSearch::kComplete}));
  EXPECT_TRUE(anytime.proves_optimality({.local_search = LocalSearch::kDecomposed}));
  EXPECT_TRUE(naive.proves_optimality({}));
}

TEST(Registry, EveryParameterAPlannerReadsIsDescribedAndEveryDescribedOneIsRead) {
  std::set<std::string> read;
  for (const PlannerInfo& info : planner_registry()) {
    for (const std::string_view name : info.parameters) {
      const Parameter* parameter = find_parameter(name);
      ASSERT_NE(parameter, nullptr) << info.name << " reads undescribed " << name;
      EXPECT_FALSE(parameter->run_level) << name;
      read.insert(std::string(name));
    }
  }
  for (const Parameter* parameter : planner_parameters()) {
    EXPECT_EQ(read.count(parameter->name), 1u) << parameter->name << " is read by no planner";
  }
}

TEST(Parameters, NamesAreUniqueAndFlagsAreTheNamesWithDashes) {
  std::set<std::string> names;
  for (const Parameter& parameter : parameters()) {
    EXPECT_TRUE(names.insert(parameter.name).second) << parameter.name;
    EXPECT_FALSE(parameter.help.empty()) << parameter.name;
    std::string flag = "--" + parameter.name;
    std::replace(flag.begin(), flag.end(), '_', '-');
    EXPECT_EQ(parameter.flag(), flag);
  }
  // The flags `tenon plan` had before the registry, and the three it added.
  for (const char* flag :
       {"--planner", "--time-limit", "--seed", "--regrasp-cost", "--target-regrasps",
        "--local-search", "--min-conflicts-steps", "--min-conflicts-walk",
        "--label-arc-consistency", "--value-order", "--min-conflicts-start", "--restart-nodes",
        "--max-reroutes", "--min-conflicts-passes"}) {
    bool found = false;
    for (const Parameter& parameter : parameters()) found = found || parameter.flag() == flag;
    EXPECT_TRUE(found) << flag;
  }
}

TEST(Parameters, DefaultsAreThoseOfTheOptionStructs) {
  const auto texts = option_texts(RunOptions{});
  const std::map<std::string, std::string> expected{{"planner", "anytime"},
                                                    {"time_limit", "60.000000"},
                                                    {"seed", "1"},
                                                    {"regrasp_cost", "off"},
                                                    {"target_regrasps", "off"},
                                                    {"local_search", "min-conflicts"},
                                                    {"min_conflicts_steps", "50"},
                                                    {"min_conflicts_walk", "0.020000"},
                                                    {"label_arc_consistency", "off"},
                                                    {"value_order", "least-constraining"},
                                                    {"min_conflicts_start", "aligned"},
                                                    {"restart_nodes", "32"},
                                                    {"max_reroutes", "2"},
                                                    {"min_conflicts_passes", "16"},
                                                    {"warm_start_passes", "2"},
                                                    {"warm_start_patience", "0"}};
  EXPECT_EQ(texts, expected);
  for (const Parameter& parameter : parameters()) {
    EXPECT_EQ(parameter.check(parameter.default_text()), "") << parameter.name;
  }
}

TEST(Parameters, EveryOptionSurvivesTheRoundTripThroughItsText) {
  RunOptions changed;
  changed.planner = std::string(kNaivePlanner);
  changed.time_limit = 12.5;
  changed.regrasp_cost = 0.1;  // not exact in six decimals' reading: 0.100000 reads back the same
  changed.target_regrasps = 3;
  changed.planner_options = {.seed = 99,
                             .local_search = LocalSearch::kDecomposed,
                             .min_conflicts_steps_per_variable = 7,
                             .min_conflicts_random_walk = 1e-7,  // below six decimals
                             .min_conflicts_passes = 2,
                             .label_arc_consistency = true,
                             .restart_nodes = 0,
                             .least_constraining_values = false,
                             .max_reroutes = 5,
                             .align_labels = false};
  const auto texts = option_texts(changed);
  EXPECT_EQ(texts.at("min_conflicts_walk"), "1e-07");
  RunOptions read;
  apply_option_texts(read, texts, "test");
  EXPECT_EQ(option_texts(read), texts);
  EXPECT_EQ(read.planner, changed.planner);
  EXPECT_EQ(read.time_limit, changed.time_limit);
  EXPECT_EQ(read.regrasp_cost, changed.regrasp_cost);
  EXPECT_EQ(read.target_regrasps, changed.target_regrasps);
  EXPECT_EQ(read.planner_options.min_conflicts_random_walk, 1e-7);
  EXPECT_EQ(read.planner_options.local_search, LocalSearch::kDecomposed);
  EXPECT_FALSE(read.planner_options.least_constraining_values);
  EXPECT_FALSE(read.planner_options.align_labels);
  EXPECT_TRUE(read.planner_options.label_arc_consistency);
  EXPECT_EQ(read.planner_options.max_reroutes, 5u);
  // Back to "off" and the defaults.
  apply_option_texts(read, option_texts(RunOptions{}), "test");
  EXPECT_EQ(option_texts(read), option_texts(RunOptions{}));
}

TEST(Parameters, ChecksRefuseValuesOutOfRangeWithAPlainMessage) {
  const auto check = [](const char* name, const char* text) {
    return find_parameter(name)->check(text);
  };
  EXPECT_EQ(check("time_limit", "0"), "must be more than zero, not 0");
  EXPECT_EQ(check("min_conflicts_steps", "0"), "must be more than zero, not 0");
  EXPECT_EQ(check("min_conflicts_passes", "0"), "must be more than zero, not 0");
  EXPECT_EQ(check("regrasp_cost", "-1"), "must be zero or more, not -1");
  EXPECT_EQ(check("min_conflicts_walk", "1.5"), "must be at most 1, not 1.5");
  EXPECT_NE(check("seed", "-1"), "");
  EXPECT_NE(check("min_conflicts_steps", "2.5"), "");
  EXPECT_NE(check("time_limit", "soon"), "");
  EXPECT_NE(check("local_search", "tabu"), "");
  EXPECT_NE(check("label_arc_consistency", "yes"), "");
  EXPECT_EQ(check("restart_nodes", "0"), "");
  EXPECT_EQ(check("regrasp_cost", "off"), "");
  EXPECT_EQ(check("target_regrasps", "off"), "");
  EXPECT_NE(check("seed", "off"), "");
  EXPECT_THROW(apply_option_texts(*std::make_unique<RunOptions>(), {{"local_search", "tabu"}}, "f"),
               Error);
  RunOptions untouched;
  apply_option_texts(untouched, {{"base_yaw_step", "0.1"}}, "f");  // not a parameter: left out
  EXPECT_EQ(option_texts(untouched), option_texts(RunOptions{}));
}

TEST(Parameters, RealsKeepTheirSixDecimalTextWhereItIsExact) {
  EXPECT_EQ(real_text(60.0), "60.000000");
  EXPECT_EQ(real_text(0.02), "0.020000");
  EXPECT_EQ(real_text(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(std::stod(real_text(1e-9)), 1e-9);
}

// The table in docs/options.md is the registry's; regenerate it from the failure message.
TEST(Parameters, DocsOptionsTableIsTheRegistrys) {
  std::ifstream in(std::string(TENON_SOURCE_DIR) + "/docs/options.md");
  ASSERT_TRUE(in) << "docs/options.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const std::string begin = "<!-- options table: generated from the registry -->\n";
  const std::string end = "<!-- end of options table -->";
  const auto from = doc.find(begin);
  const auto to = doc.find(end);
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  const std::string table = doc.substr(from + begin.size(), to - from - begin.size());
  EXPECT_EQ(table, options_table_markdown())
      << "docs/options.md disagrees with the registry; the table should read:\n"
      << options_table_markdown();
}

// The resolution overrides have their own table in docs/options.md, made the same way.
TEST(Parameters, DocsResolutionTableIsTheRegistrys) {
  std::ifstream in(std::string(TENON_SOURCE_DIR) + "/docs/options.md");
  ASSERT_TRUE(in) << "docs/options.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const std::string begin = "<!-- resolution table: generated from the registry -->\n";
  const auto from = doc.find(begin);
  const auto to = doc.find("<!-- end of resolution table -->");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(doc.substr(from + begin.size(), to - from - begin.size()), resolution_table_markdown())
      << "docs/options.md disagrees with the registry; the table should read:\n"
      << resolution_table_markdown();
}

TEST(Parameters, ResolutionOverridesReadTheirUnitsAndRefuseBadSteps) {
  const auto resolution = resolution_override(
      {{"base_distance_step", "0.1"}, {"base_yaw_step_deg", "45"}, {"grasp_step", "off"}}, "f");
  EXPECT_EQ(resolution.base_distance_step, 0.1);
  EXPECT_DOUBLE_EQ(*resolution.base_yaw_step, kPi / 4);
  EXPECT_FALSE(resolution.grasp_step);
  EXPECT_TRUE(resolution_override({}, "f").empty());
  EXPECT_THROW((void)resolution_override({{"grasp_step", "0"}}, "f"), Error);
  EXPECT_THROW((void)resolution_override({{"base_yaw_step_deg", "wide"}}, "f"), Error);
  // Not run options: a plan file's recorded discretization does not turn into an override.
  RunOptions untouched;
  apply_option_texts(untouched, {{"base_distance_step", "0.1"}}, "f");
  EXPECT_TRUE(untouched.resolution.empty());
}

// A planner run stops on its budget at the same point whatever the machine: the same trace and
// the same count of solver calls, which is the budget (or one more: the call that saw it spent).
TEST(Budget, ARunStopsOnItsSolverCallBudgetTheSameWayEachTime) {
  const auto& p = loaded(data_file("small_tight.yaml"));  // each planner needs two calls or more
  for (const PlannerInfo& info : planner_registry()) {
    SCOPED_TRACE(info.name);
    GraspCsp first_csp(p.problem, p.domains);
    GraspCsp second_csp(p.problem, p.domains);
    const auto planner = info.make();
    const tenon::testing::BudgetedRun run{.budget = {.solver_calls = 1}};
    const auto first = solve_within(*planner, first_csp, {.seed = 5}, run);
    const auto second = solve_within(*planner, second_csp, {.seed = 5}, run);
    EXPECT_EQ(first.stopped_by, StopReason::kBudget);
    EXPECT_GE(first.solver_calls, 1u);
    EXPECT_LE(first.solver_calls, 2u);
    EXPECT_FALSE(first.optimal);
    EXPECT_EQ(first.solver_calls, second.solver_calls);
    EXPECT_EQ(first.trace.size(), second.trace.size());
    EXPECT_EQ(first.best.has_value(), second.best.has_value());
    if (first.best && second.best) {
      EXPECT_TRUE(*first.best == *second.best);
    }
    // With room to spare, the same run goes to its end.
    GraspCsp third_csp(p.problem, p.domains);
    const auto whole =
        solve_within(*planner, third_csp, {.seed = 5}, {.budget = {.solver_calls = 1000}});
    EXPECT_EQ(whole.stopped_by, StopReason::kCompleted);
    EXPECT_TRUE(whole.best.has_value());
    EXPECT_GE(whole.trace.size(), first.trace.size());
  }
}

// A complete local search cut short by the run's budget has proved nothing: whatever the point
// at which the budget stops it, the run does not claim optimality (small_tight needs a regrasp).
TEST(Budget, ARunStoppedByItsBudgetNeverClaimsOptimality) {
  const auto& p = loaded(data_file("small_tight.yaml"));
  const auto planner = make_planner(kAnytimePlanner);
  for (const LocalSearch local_search : {LocalSearch::kComplete, LocalSearch::kDecomposed}) {
    SCOPED_TRACE(std::string(to_string(local_search)));
    GraspCsp whole_csp(p.problem, p.domains);
    const PlannerOptions options{.seed = 2, .local_search = local_search};
    const auto whole =
        solve_within(*planner, whole_csp, options, {.budget = {.solver_calls = 1000}});
    ASSERT_EQ(whole.stopped_by, StopReason::kCompleted);
    ASSERT_TRUE(whole.optimal);
    for (std::uint64_t calls = 1; calls < whole.solver_calls; ++calls) {
      SCOPED_TRACE("budget " + std::to_string(calls));
      GraspCsp csp(p.problem, p.domains);
      const auto cut = solve_within(*planner, csp, options, {.budget = {.solver_calls = calls}});
      EXPECT_EQ(cut.stopped_by, StopReason::kBudget);
      EXPECT_FALSE(cut.optimal);
    }
  }
}

TEST(Budget, SearchNodesAreCountedAndStopARun) {
  const auto& p = loaded(data_file("small_chain.yaml"));
  GraspCsp csp(p.problem, p.domains);
  const auto planner = make_planner(kAnytimePlanner);
  const auto result = solve_within(*planner, csp, {.seed = 1}, {.budget = {.search_nodes = 1}});
  EXPECT_EQ(result.stopped_by, StopReason::kBudget);
  EXPECT_FALSE(result.best.has_value());
  EXPECT_LE(result.solver_calls, 2u);  // the first call used nodes; the next saw them spent
}

// Planner::solve refuses domains whose building was stopped: a plan on them could miss values,
// so no planner may claim anything about it (least of all `optimal`).
TEST(FrontDoor, RefusesIncompleteDomains) {
  const auto& p = loaded(data_file("small_pair.yaml"));
  auto flag = std::make_shared<StopFlag>();
  flag->request();
  domain::DomainOptions options;
  options.discretization = p.problem.discretization;
  options.stop = stop_on_flag(flag);
  const domain::Domains stopped = domain::build_domains(p.problem, options);
  ASSERT_FALSE(stopped.complete);
  GraspCsp csp(p.problem, stopped);
  for (const PlannerInfo& info : planner_registry()) {
    SCOPED_TRACE(info.name);
    try {
      (void)info.make()->solve(csp, {}, stop_never());
      FAIL() << "planned on incomplete domains";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("incomplete"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace tenon::planners
