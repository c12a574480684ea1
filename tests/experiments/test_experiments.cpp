#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/same_problem.h"
#include "tenon/domain/domain.h"
#include "tenon/experiments/bench.h"
#include "tenon/experiments/collision_share.h"
#include "tenon/experiments/instances.h"
#include "tenon/experiments/plots.h"
#include "tenon/io/problem_yaml.h"

namespace tenon::experiments {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string example_path(const std::string& name) {
  return std::string(TENON_SOURCE_DIR) + "/examples/" + name + ".yaml";
}

// Splits one CSV line, honouring quoted fields.
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

TEST(Instances, GenerationIsDeterministic) {
  EXPECT_EQ(generate_problem("stairs", 9), generate_problem("stairs", 9));
  EXPECT_EQ(generate_problem("grid", 3), generate_problem("grid", 3));
  EXPECT_NE(generate_problem("stairs", 4), generate_problem("stairs", 9));
}

// What `tenon generate` writes reads back into the problem the generator built, number for number.
TEST(Instances, WrittenInstancesReadBackIntoTheBuiltProblem) {
  for (const auto& [kind, size] : {std::pair<std::string, int>{"stairs", 4}, {"grid", 2}}) {
    SCOPED_TRACE(instance_name(kind, size));
    const Instance instance = make_instance(kind, size);
    tenon::testing::expect_same_problem(
        instance.problem, io::load_problem_from_string(instance_yaml(instance), "instance.yaml"));
  }
}

TEST(Instances, CheckedInExamplesEqualFreshOutput) {
  for (const auto& [kind, size] : table_one_instances()) {
    const std::string name = instance_name(kind, size);
    SCOPED_TRACE(name);
    EXPECT_EQ(read_file(example_path(name)), generate_problem(kind, size))
        << "regenerate with: tenon generate " << kind << " " << size << " --out examples/" << name
        << ".yaml";
  }
}

// The operation and transfer counts of the paper's Table I: 3 potential transfers per step and 5
// per grid cell, with every part picked once.
TEST(Instances, CountsMatchTableOne) {
  const std::vector<std::pair<std::string, int>> potential{{"stairs-4", 12},  {"stairs-9", 27},
                                                           {"stairs-16", 48}, {"stairs-25", 75},
                                                           {"grid-2x2", 20},  {"grid-3x3", 45}};
  for (const auto& [kind, size] : table_one_instances()) {
    const std::string name = instance_name(kind, size);
    SCOPED_TRACE(name);
    const scene::Problem problem = io::load_problem(example_path(name));
    const InstanceShape shape = kind == "stairs" ? stairs_shape(size) : grid_shape(size);
    EXPECT_EQ(problem.name, name);
    EXPECT_EQ(static_cast<int>(problem.parts.size()), shape.parts);
    EXPECT_EQ(static_cast<int>(problem.operations.size()), shape.parts + shape.assembly_operations);
    EXPECT_EQ(static_cast<int>(problem.sequential_pairs.size()), shape.potential_transfers);
    bool found = false;
    for (const auto& [instance, count] : potential) {
      if (instance == name) {
        EXPECT_EQ(shape.potential_transfers, count);
        found = true;
      }
    }
    EXPECT_TRUE(found);
    const int robots_per_operation = kind == "stairs" ? 3 : 5;
    EXPECT_EQ(problem.team.count, robots_per_operation);
    for (const auto& operation : problem.operations) {
      if (operation.inputs.size() > 1) {
        EXPECT_EQ(static_cast<int>(operation.inputs.size()), robots_per_operation)
            << operation.name;
      }
    }
  }
}

TEST(Instances, RejectsUnknownKindsAndSizes) {
  EXPECT_THROW(generate_problem("pyramid", 3), Error);
  EXPECT_THROW(stairs_instance(0), Error);
  EXPECT_THROW(grid_instance(0), Error);
}

class SmallInstance : public ::testing::TestWithParam<std::string> {};

// Every variable has a non-empty domain, and robots of one operation do collide in a good share of
// configuration pairs: the operations are tight, not spread apart.
TEST_P(SmallInstance, EveryDomainIsNonEmptyAndOperationsAreTight) {
  const scene::Problem problem = io::load_problem(example_path(GetParam()));
  domain::DomainOptions options;
  options.discretization = problem.discretization;
  const domain::Domains domains = domain::build_domains(problem, options);
  ASSERT_TRUE(domains.complete);
  for (const auto& variable : domains.variables) {
    EXPECT_FALSE(variable.values.empty()) << variable.name << ": " << variable.stats.summary();
  }
  const TightnessReport report = measure_tightness(problem, domains, 200, 1);
  ASSERT_FALSE(report.operations.empty());
  EXPECT_GT(report.min_share(), 0.05);
  EXPECT_LT(report.max_share(), 1.0);
  const TightnessReport again = measure_tightness(problem, domains, 200, 1);
  EXPECT_EQ(again.pairs_colliding(), report.pairs_colliding());
}

INSTANTIATE_TEST_SUITE_P(Examples, SmallInstance, ::testing::Values("stairs-4", "grid-2x2"));

// The exact planner's row carries its proof: optimal, with the lower bound at the plan's cost.
TEST(Bench, ExactRunRecordsItsProvenLowerBound) {
  BenchConfig config;
  config.problem_files = {std::string(TENON_SOURCE_DIR) + "/tests/data/small_pair.yaml"};
  config.planners = {std::string(planners::kExactPlanner)};
  config.budget = {.solver_calls = 100000};
  config.time_limit = 3600.0;
  const auto runs = run_bench(config);
  ASSERT_EQ(runs.size(), 1u);
  ASSERT_TRUE(runs[0].plan_valid) << runs[0].violations;
  EXPECT_TRUE(runs[0].optimal);
  EXPECT_EQ(runs[0].final_regrasps, 1);
  EXPECT_EQ(runs[0].lower_bound, 1.0);
  EXPECT_GT(runs[0].all_pairs, 0u);
}

TEST(Bench, ShortRunOnStairsFourValidatesEveryPlanAndWritesEveryColumn) {
  BenchConfig config;
  config.problem_files = {example_path("stairs-4")};
  config.planners = {std::string(planners::kAnytimePlanner)};
  config.seeds = 2;
  // The runs stop on solver calls, the same on any machine; the time limit is a net for a run that
  // has gone wrong, beyond the ctest timeout.
  config.budget = {.solver_calls = 20};  // fewer than a run to its end takes (28)
  config.time_limit = 3600.0;
  config.planner_options.min_conflicts_steps_per_variable = 40;  // recorded in its column
  int status_lines = 0;
  BenchProgress progress{[&status_lines](const std::string&) { ++status_lines; }};
  const auto runs = run_bench(config, progress);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_GT(status_lines, 0);
  // Every pair of configurations of two robots of one operation, counted from the domains.
  const scene::Problem problem = io::load_problem(example_path("stairs-4"));
  domain::DomainOptions options;
  options.discretization = problem.discretization;
  const domain::Domains domains = domain::build_domains(problem, options);
  std::uint64_t all_pairs = 0;
  for (const auto& a : domains.variables) {
    for (const auto& b : domains.variables) {
      if (a.id < b.id && a.operation == b.operation) all_pairs += a.values.size() * b.values.size();
    }
  }
  ASSERT_GT(all_pairs, 0u);
  for (const auto& run : runs) {
    SCOPED_TRACE(run.seed);
    EXPECT_EQ(run.instance, "stairs-4");
    EXPECT_EQ(run.potential_transfers, 12);
    ASSERT_TRUE(run.plan_found);
    EXPECT_TRUE(run.plan_valid) << run.violations;
    EXPECT_GE(run.all_regrasps_seconds, 0.0);
    ASSERT_FALSE(run.improvements.empty());
    EXPECT_EQ(run.improvements.front().regrasps, 12);
    EXPECT_EQ(run.final_regrasps, run.improvements.back().regrasps);
    EXPECT_EQ(run.transfers_solved, 12 - run.final_regrasps);
    EXPECT_GT(run.peak_rss_mib, 0.0);
    EXPECT_GT(run.domain_values, 0u);
    EXPECT_EQ(run.stopped_by, "budget");
    EXPECT_GE(run.solver_calls, 20u);
    EXPECT_EQ(run.all_pairs, all_pairs);
    EXPECT_GT(run.collision_queries, 0u);
    EXPECT_LT(run.collision_queries, all_pairs);
    EXPECT_EQ(run.lower_bound, 0.0);  // min-conflicts proves nothing
    EXPECT_EQ(run.planner_options.seed, run.seed);
  }
  EXPECT_EQ(runs[0].seed + 1, runs[1].seed);

  std::ostringstream csv;
  write_csv(csv, runs);
  std::istringstream lines(csv.str());
  std::string line;
  ASSERT_TRUE(std::getline(lines, line));
  EXPECT_EQ(csv_fields(line), csv_columns());
  int rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(csv_fields(line).size(), csv_columns().size()) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 2);

  const auto json = nlohmann::json::parse(to_json(runs));
  ASSERT_EQ(json.size(), 2u);
  for (const auto& column : csv_columns()) EXPECT_TRUE(json[0].contains(column)) << column;
  // One column per planner option, typed in the JSON.
  for (const planners::Parameter* parameter : planners::planner_parameters()) {
    EXPECT_NE(std::find(csv_columns().begin(), csv_columns().end(), parameter->name),
              csv_columns().end())
        << parameter->name;
  }
  EXPECT_EQ(json[0]["min_conflicts_steps"], 40);
  EXPECT_EQ(json[0]["min_conflicts_walk"], 0.02);
  EXPECT_EQ(json[0]["label_arc_consistency"], false);
  EXPECT_EQ(json[0]["local_search"], "min-conflicts");
  EXPECT_EQ(json[0]["value_order"], "least-constraining");

  const auto table = table_one(runs);
  ASSERT_EQ(table.size(), 1u);
  EXPECT_EQ(table[0].anytime_runs, 2);
  EXPECT_EQ(table[0].naive_runs, 0);
  EXPECT_EQ(table[0].potential_transfers, 12);
  EXPECT_DOUBLE_EQ(table[0].transfers_solved,
                   (runs[0].transfers_solved + runs[1].transfers_solved) / 2.0);
  std::ostringstream printed;
  print_table_one(printed, table);
  EXPECT_NE(printed.str().find("stairs-4"), std::string::npos);
}

RunRecord synthetic_run(std::uint64_t seed, std::vector<plan::TracePoint> trace,
                        std::string_view planner = planners::kAnytimePlanner) {
  RunRecord run;
  run.instance = "chair";
  run.planner = std::string(planner);
  run.seed = seed;
  run.potential_transfers = 10;
  run.final_regrasps = trace.back().regrasps;
  run.transfers_solved = 10 - run.final_regrasps;
  run.improvements = std::move(trace);
  return run;
}

TEST(Plots, RegraspSeriesSplitRunsByFinalRegraspsWithMeanAndDeviation) {
  const std::vector<RunRecord> runs{
      synthetic_run(1, {{1.0, 10, 0}, {2.0, 2, 8}, {4.0, 1, 9}}),
      synthetic_run(2, {{3.0, 10, 0}, {4.0, 2, 8}, {6.0, 1, 9}}),
      synthetic_run(3, {{2.0, 10, 0}, {5.0, 2, 8}}),
  };
  const auto series = regrasp_series(runs, "chair");
  ASSERT_EQ(series.size(), 2u);
  EXPECT_EQ(series[0].final_regrasps, 1);
  EXPECT_EQ(series[0].runs, 2);
  EXPECT_EQ(series[1].final_regrasps, 2);
  // Levels 10 down to 1; a level skipped by a run counts at the time it jumped past it.
  ASSERT_EQ(series[0].levels.size(), 10u);
  EXPECT_EQ(series[0].levels.front().regrasps, 10);
  EXPECT_DOUBLE_EQ(series[0].levels.front().mean_seconds, 2.0);
  EXPECT_DOUBLE_EQ(series[0].levels.front().stddev_seconds, 1.0);
  EXPECT_DOUBLE_EQ(series[0].levels.back().mean_seconds, 5.0);
  EXPECT_DOUBLE_EQ(series[0].levels[5].mean_seconds, 3.0);  // 5 regrasps: reached with 2
  EXPECT_DOUBLE_EQ(series[1].levels.back().mean_seconds, 5.0);
  EXPECT_DOUBLE_EQ(series[1].levels.back().stddev_seconds, 0.0);
}

// Table I's naive column holds the planners that are not anytime, as the registry declares them.
TEST(Bench, TableOneSplitsRunsByWhetherThePlannerIsAnytime) {
  RunRecord naive = synthetic_run(1, {{3.0, 1, 9}}, planners::kNaivePlanner);
  naive.stopped_by = "completed";
  naive.plan_found = true;
  naive.planner_seconds = 3.0;
  const auto table = table_one({synthetic_run(1, {{1.0, 10, 0}, {2.0, 1, 9}}), naive});
  ASSERT_EQ(table.size(), 1u);
  EXPECT_EQ(table[0].anytime_runs, 1);
  EXPECT_EQ(table[0].naive_runs, 1);
  EXPECT_EQ(table[0].naive_finished, 1);
  EXPECT_DOUBLE_EQ(table[0].naive_seconds, 3.0);
  // Fig. 5 is drawn from the anytime runs only.
  const auto series =
      regrasp_series({synthetic_run(1, {{1.0, 10, 0}, {2.0, 1, 9}}), naive}, "chair");
  ASSERT_EQ(series.size(), 1u);
  EXPECT_EQ(series[0].runs, 1);
}

}  // namespace
}  // namespace tenon::experiments
