#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "tenon/planners/parameters.h"
#include "tenon/planners/planner.h"

namespace tenon::experiments {

// What to run: every planner on every instance for `seeds` seeds, one run after another in this
// process. Domains are built once per instance and shared by all its runs; each run gets a fresh
// GraspCsp, so the collision memo and the solver state never carry over from one run to the next.
//
// The naive_ settings apply to the planners that are not anytime (PlannerInfo::anytime false,
// such as naive): they run to their one answer, so they get their own seeds and time limit.
struct BenchConfig {
  std::vector<std::string> problem_files;
  std::vector<std::string> planners{std::string(planners::default_planner().name)};
  int seeds = 1;
  int naive_seeds = -1;  // runs per problem of a planner that is not anytime; < 0: seeds
  std::uint64_t first_seed = 1;
  double time_limit = 60.0;        // s per run
  double naive_time_limit = -1.0;  // s per run of a planner that is not anytime; < 0: time_limit
  planners::PlannerOptions planner_options;  // seed is overwritten per run
  // Work each run may do besides its time limit, counted by the planner: with a budget that ends
  // every run first, the runs are the same on any machine. Empty: time limits only.
  planners::PlannerBudget budget;
  int threads = 0;                         // for building domains
  scene::ResolutionOverride resolution{};  // steps in place of the problem files'
};

// One run. Times are seconds since the planner started (domain building excluded, reported apart).
struct RunRecord {
  std::string instance;
  std::string problem_file;
  std::string planner;
  std::uint64_t seed = 0;
  double time_limit = 0.0;
  planners::PlannerOptions planner_options;  // of the run, seed included; one column each
  double domain_seconds = 0.0;               // building the instance's domains, once per instance
  std::size_t domain_values = 0;
  double all_regrasps_seconds = -1.0;          // the first plan; < 0 when none was found
  std::vector<plan::TracePoint> improvements;  // every new best plan, the first included
  int final_regrasps = -1;
  int transfers_solved = 0;
  int potential_transfers = 0;
  // Time of the last improvement over the transfers it solved; < 0 when none was solved.
  double seconds_per_transfer = -1.0;
  std::string stopped_by;
  bool optimal = false;
  double lower_bound = 0.0;  // proven: no plan costs less (0 unless the planner proves more)
  double planner_seconds = 0.0;
  std::uint64_t solver_calls = 0;
  std::uint64_t collision_queries = 0;
  std::uint64_t narrow_phase_queries = 0;
  // Every pair of configurations of two robots of one operation: what checking all of them costs.
  std::uint64_t all_pairs = 0;
  // Peak resident memory of this process after the run (getrusage ru_maxrss). Runs share the
  // process, so this is the high-water mark of every run so far, not of this run alone.
  double peak_rss_mib = 0.0;
  bool plan_found = false;
  bool plan_valid = false;
  std::string violations;  // the validator's findings, "kind: message; ..." ("" when valid)
};

// Told of every finished run and, periodically, of the one running; on the runner's thread.
struct BenchProgress {
  std::function<void(const std::string& line)> status;  // may be empty
};

std::vector<RunRecord> run_bench(const BenchConfig& config, const BenchProgress& progress = {});

// Column names of the CSV, in order: the run's figures, then one per planner parameter
// (planners::planner_parameters(), named as the plan file records them).
std::vector<std::string> csv_columns();
void write_csv(std::ostream& out, const std::vector<RunRecord>& runs);
std::string to_json(const std::vector<RunRecord>& runs);

// Table I of the paper: per instance, the anytime planner's average transfers solved of potential
// and average time per transfer solution, and the naive planner's mean planning time ("—" unless
// every naive run finished within its limit). "anytime" and "naive" stand for every planner that
// is anytime and every one that is not (PlannerInfo::anytime).
struct TableRow {
  std::string instance;
  int anytime_runs = 0;
  double transfers_solved = 0.0;
  int potential_transfers = 0;
  double seconds_per_transfer = -1.0;
  double all_regrasps_seconds = -1.0;
  int naive_runs = 0;
  int naive_finished = 0;
  double naive_seconds = -1.0;  // mean over runs, when every naive run finished
  int invalid_plans = 0;
};
std::vector<TableRow> table_one(const std::vector<RunRecord>& runs);
void print_table_one(std::ostream& out, const std::vector<TableRow>& rows);

}  // namespace tenon::experiments
