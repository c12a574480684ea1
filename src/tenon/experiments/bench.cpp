#include "tenon/experiments/bench.h"

#include <sys/resource.h>

#include <cmath>
#include <iomanip>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "tenon/core/stop.h"
#include "tenon/domain/domain.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/plan_export.h"
#include "tenon/validate/validate.h"

namespace tenon::experiments {
namespace {

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// Forwards the planner's periodic progress to the bench's status line, at most once a second.
class RunStatus final : public planners::PlannerObserver {
 public:
  RunStatus(const BenchProgress& progress, std::string label)
      : progress_(progress), label_(std::move(label)) {}

  void on_new_best(const plan::TracePoint& point, const csp::Assignment&) override {
    best_ = point.regrasps;
    report(point.seconds, point.transfers_imposed, true);
  }
  void on_progress(int best, int imposed, double seconds) override {
    best_ = best;
    report(seconds, imposed, false);
  }

 private:
  void report(double seconds, int imposed, bool force) {
    if (!progress_.status) return;
    if (!force && seconds - last_ < 1.0) return;
    if (force && seconds - last_ < 0.2) return;
    last_ = seconds;
    std::ostringstream line;
    line << label_ << ": " << std::fixed << std::setprecision(1) << seconds << " s, best "
         << (best_ < 0 ? std::string("none yet") : std::to_string(best_) + " regrasps")
         << ", imposing " << imposed;
    progress_.status(line.str());
  }

  const BenchProgress& progress_;
  std::string label_;
  int best_ = -1;
  double last_ = -1e9;
};

std::string improvements_text(const std::vector<plan::TracePoint>& points) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(3);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i > 0) text << ';';
    text << points[i].seconds << ':' << points[i].regrasps;
  }
  return text.str();
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

// The run's stop: its time limit, and the bench's work budget when it has one.
StopConditionPtr run_stop(double time_limit, const planners::PlannerBudget& budget,
                          std::shared_ptr<const planners::PlannerProgress> progress) {
  if (!budget.solver_calls && !budget.search_nodes) return stop_after(time_limit);
  return stop_any({stop_after(time_limit), planners::stop_on_budget(std::move(progress), budget)});
}

// The validator's verdict on the run's best plan, into the record.
void validate_into(RunRecord& record, const scene::Problem& problem, const planners::GraspCsp& csp,
                   const planners::PlannerResult& result) {
  record.plan_found = true;
  planners::RunOptions run;
  run.planner = record.planner;
  run.time_limit = record.time_limit;
  run.planner_options = record.planner_options;
  const auto document = planners::make_plan_document(csp, result, record.planner, record.seed,
                                                     planners::option_texts(run));
  const auto report = validate::validate_plan(problem, document);
  record.plan_valid = report.valid();
  std::ostringstream findings;
  for (std::size_t i = 0; i < report.violations.size(); ++i) {
    if (i > 0) findings << "; ";
    findings << report.violations[i].kind << ": " << report.violations[i].message;
  }
  record.violations = findings.str();
}

void record_result(RunRecord& record, const planners::PlannerResult& result) {
  record.improvements = result.trace;
  if (!result.trace.empty()) record.all_regrasps_seconds = result.trace.front().seconds;
  record.final_regrasps = result.regrasps;
  record.transfers_solved = result.best ? result.transfers : 0;
  record.potential_transfers = result.potential_transfers;
  if (record.transfers_solved > 0 && !result.trace.empty()) {
    record.seconds_per_transfer = result.trace.back().seconds / record.transfers_solved;
  }
  record.stopped_by = std::string(to_string(result.stopped_by));
  record.optimal = result.optimal;
  record.lower_bound = result.lower_bound.value_or(0.0);
  record.planner_seconds = result.seconds;
  record.solver_calls = result.solver_calls;
}

// The hard constraints' pairs of values: every collision question the model could be asked.
std::uint64_t all_pairs(const csp::Model& model) {
  std::uint64_t pairs = 0;
  for (std::size_t c = 0; c < model.num_hard_constraints(); ++c) {
    const csp::HardConstraint& constraint = model.hard_constraint(csp::HardConstraintId(c));
    pairs += static_cast<std::uint64_t>(model.domain_size(constraint.first)) *
             model.domain_size(constraint.second);
  }
  return pairs;
}

RunRecord run_once(const scene::Problem& problem, const domain::Domains& domains,
                   const std::string& planner_name, std::uint64_t seed, double time_limit,
                   const BenchConfig& config, const BenchProgress& progress,
                   const std::string& label) {
  RunRecord record;
  record.instance = problem.name;
  record.problem_file = problem.source_file;
  record.planner = planner_name;
  record.seed = seed;
  record.time_limit = time_limit;
  record.planner_options = config.planner_options;
  record.planner_options.seed = seed;
  record.domain_values = domains.total_values();

  auto planner = planners::make_planner(planner_name);
  planners::GraspCsp csp(problem, domains);  // fresh per run: no memo carried between runs
  RunStatus status(progress, label);
  auto planner_progress = std::make_shared<planners::PlannerProgress>();
  const planners::PlannerResult result = planner->solve(
      csp, record.planner_options, run_stop(time_limit, config.budget, planner_progress), &status,
      planner_progress);
  record_result(record, result);
  record.collision_queries = csp.collision_query().statistics().queries;
  record.narrow_phase_queries = csp.collision_query().statistics().narrow_phase_queries;
  record.all_pairs = all_pairs(csp.model());
  if (result.best) validate_into(record, problem, csp, result);
  record.peak_rss_mib = peak_rss_mib();
  return record;
}

RunRecord infeasible_record(const scene::Problem& problem, const std::string& file,
                            const std::string& planner, std::uint64_t seed, double time_limit,
                            const BenchConfig& config) {
  RunRecord record;
  record.instance = problem.name;
  record.problem_file = file;
  record.planner = planner;
  record.seed = seed;
  record.time_limit = time_limit;
  record.planner_options = config.planner_options;
  record.planner_options.seed = seed;
  record.stopped_by = "infeasible";
  record.peak_rss_mib = peak_rss_mib();
  return record;
}

void report_finished(const BenchProgress& progress, const std::string& label,
                     const RunRecord& record) {
  if (!progress.status) return;
  std::ostringstream line;
  line << label << ": " << record.transfers_solved << " of " << record.potential_transfers
       << " transfers, stopped by " << record.stopped_by << " after " << std::fixed
       << std::setprecision(1) << record.planner_seconds << " s"
       << (record.plan_found ? (record.plan_valid ? ", plan valid" : ", PLAN INVALID")
                             : ", no plan");
  progress.status(line.str());
}

// A planner parameter's value in a run, as text and as JSON.
std::string option_text(const planners::Parameter& parameter, const RunRecord& record) {
  planners::RunOptions run;
  run.planner_options = record.planner_options;
  return parameter.get(run);
}

nlohmann::json option_json(const planners::Parameter& parameter, const RunRecord& record) {
  const std::string text = option_text(parameter, record);
  switch (parameter.type) {
    case planners::ParameterType::kBool:
      return text == "on";
    case planners::ParameterType::kInteger:
      return std::stoull(text);
    case planners::ParameterType::kReal:
      return std::stod(text);
    case planners::ParameterType::kChoice:
      return text;
  }
  return text;
}

}  // namespace

std::vector<RunRecord> run_bench(const BenchConfig& config, const BenchProgress& progress) {
  std::vector<RunRecord> runs;
  auto seeds_of = [&config](const std::string& planner) {
    return !planners::is_anytime_planner(planner) && config.naive_seeds >= 0 ? config.naive_seeds
                                                                             : config.seeds;
  };
  std::size_t total = 0;
  for (const auto& planner : config.planners) {
    total += config.problem_files.size() * static_cast<std::size_t>(seeds_of(planner));
  }
  std::size_t done = 0;
  for (const auto& file : config.problem_files) {
    const scene::Problem problem = io::load_problem(file, config.resolution);
    if (progress.status) progress.status("building domains of " + problem.name);
    Stopwatch clock;
    domain::DomainOptions domain_options;
    domain_options.threads = config.threads;
    const domain::Domains domains = domain::build_domains(problem, domain_options);
    const double domain_seconds = clock.seconds();
    for (const auto& planner : config.planners) {
      const double limit = !planners::is_anytime_planner(planner) && config.naive_time_limit >= 0
                               ? config.naive_time_limit
                               : config.time_limit;
      for (int i = 0; i < seeds_of(planner); ++i) {
        const std::uint64_t seed = config.first_seed + static_cast<std::uint64_t>(i);
        std::ostringstream label;
        label << "[" << done + 1 << "/" << total << "] " << problem.name << " " << planner
              << " seed " << seed;
        // Nothing to plan when a domain is empty: the instance is infeasible at this resolution.
        RunRecord record =
            domains.empty_variables().empty()
                ? run_once(problem, domains, planner, seed, limit, config, progress, label.str())
                : infeasible_record(problem, file, planner, seed, limit, config);
        record.domain_seconds = domain_seconds;
        ++done;
        report_finished(progress, label.str(), record);
        runs.push_back(std::move(record));
      }
    }
  }
  return runs;
}

std::vector<std::string> csv_columns() {
  std::vector<std::string> columns{"instance",
                                   "planner",
                                   "seed",
                                   "time_limit_s",
                                   "domain_build_s",
                                   "domain_values",
                                   "all_regrasps_s",
                                   "improvements",
                                   "final_regrasps",
                                   "transfers_solved",
                                   "potential_transfers",
                                   "mean_s_per_transfer",
                                   "stopped_by",
                                   "optimal",
                                   "lower_bound",
                                   "planner_s",
                                   "solver_calls",
                                   "collision_queries",
                                   "narrow_phase_queries",
                                   "all_pairs",
                                   "peak_rss_mib_so_far",
                                   "plan_found",
                                   "plan_valid",
                                   "violations"};
  for (const planners::Parameter* parameter : planners::planner_parameters()) {
    columns.push_back(parameter->name);
  }
  return columns;
}

void write_csv(std::ostream& out, const std::vector<RunRecord>& runs) {
  const auto columns = csv_columns();
  for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << "\n";
  for (const auto& r : runs) {
    std::ostringstream row;
    row << std::setprecision(6);
    row << csv_field(r.instance) << ',' << r.planner << ',' << r.seed << ',' << r.time_limit << ','
        << r.domain_seconds << ',' << r.domain_values << ',' << r.all_regrasps_seconds << ','
        << csv_field(improvements_text(r.improvements)) << ',' << r.final_regrasps << ','
        << r.transfers_solved << ',' << r.potential_transfers << ',' << r.seconds_per_transfer
        << ',' << r.stopped_by << ',' << (r.optimal ? "true" : "false") << ',' << r.lower_bound
        << ',' << r.planner_seconds << ',' << r.solver_calls << ',' << r.collision_queries << ','
        << r.narrow_phase_queries << ',' << r.all_pairs << ',' << r.peak_rss_mib << ','
        << (r.plan_found ? "true" : "false") << ',' << (r.plan_valid ? "true" : "false") << ','
        << csv_field(r.violations);
    for (const planners::Parameter* parameter : planners::planner_parameters()) {
      row << ',' << csv_field(option_text(*parameter, r));
    }
    out << row.str() << "\n";
  }
}

namespace {

nlohmann::json run_json(const RunRecord& r) {
  nlohmann::json improvements = nlohmann::json::array();
  for (const auto& p : r.improvements) {
    improvements.push_back({{"seconds", p.seconds},
                            {"regrasps", p.regrasps},
                            {"transfers_imposed", p.transfers_imposed}});
  }
  nlohmann::json row{{"instance", r.instance},
                     {"problem_file", r.problem_file},
                     {"planner", r.planner},
                     {"seed", r.seed},
                     {"time_limit_s", r.time_limit},
                     {"domain_build_s", r.domain_seconds},
                     {"domain_values", r.domain_values},
                     {"all_regrasps_s", r.all_regrasps_seconds},
                     {"improvements", improvements},
                     {"final_regrasps", r.final_regrasps},
                     {"transfers_solved", r.transfers_solved},
                     {"potential_transfers", r.potential_transfers},
                     {"mean_s_per_transfer", r.seconds_per_transfer},
                     {"stopped_by", r.stopped_by},
                     {"optimal", r.optimal},
                     {"lower_bound", r.lower_bound},
                     {"planner_s", r.planner_seconds},
                     {"solver_calls", r.solver_calls},
                     {"collision_queries", r.collision_queries},
                     {"narrow_phase_queries", r.narrow_phase_queries},
                     {"all_pairs", r.all_pairs},
                     {"peak_rss_mib_so_far", r.peak_rss_mib},
                     {"plan_found", r.plan_found},
                     {"plan_valid", r.plan_valid},
                     {"violations", r.violations}};
  for (const planners::Parameter* parameter : planners::planner_parameters()) {
    row[parameter->name] = option_json(*parameter, r);
  }
  return row;
}

}  // namespace

std::string to_json(const std::vector<RunRecord>& runs) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : runs) rows.push_back(run_json(r));
  return rows.dump(2) + "\n";
}

std::vector<TableRow> table_one(const std::vector<RunRecord>& runs) {
  std::vector<TableRow> rows;
  std::map<std::string, std::size_t> index;
  std::map<std::string, double> per_transfer_sum, per_transfer_count, all_regrasps_sum,
      all_regrasps_count, naive_sum;
  for (const auto& r : runs) {
    auto [it, fresh] = index.try_emplace(r.instance, rows.size());
    if (fresh) rows.push_back({.instance = r.instance});
    TableRow& row = rows[it->second];
    row.potential_transfers = std::max(row.potential_transfers, r.potential_transfers);
    if (r.plan_found && !r.plan_valid) ++row.invalid_plans;
    if (!planners::is_anytime_planner(r.planner)) {
      ++row.naive_runs;
      if (r.stopped_by == "completed" && r.plan_found) {
        ++row.naive_finished;
        naive_sum[r.instance] += r.planner_seconds;
      }
    } else {
      ++row.anytime_runs;
      row.transfers_solved += r.transfers_solved;
      if (r.seconds_per_transfer >= 0) {
        per_transfer_sum[r.instance] += r.seconds_per_transfer;
        per_transfer_count[r.instance] += 1;
      }
      if (r.all_regrasps_seconds >= 0) {
        all_regrasps_sum[r.instance] += r.all_regrasps_seconds;
        all_regrasps_count[r.instance] += 1;
      }
    }
  }
  for (auto& row : rows) {
    if (row.anytime_runs > 0) row.transfers_solved /= row.anytime_runs;
    if (per_transfer_count[row.instance] > 0) {
      row.seconds_per_transfer = per_transfer_sum[row.instance] / per_transfer_count[row.instance];
    }
    if (all_regrasps_count[row.instance] > 0) {
      row.all_regrasps_seconds = all_regrasps_sum[row.instance] / all_regrasps_count[row.instance];
    }
    if (row.naive_runs > 0 && row.naive_finished == row.naive_runs) {
      row.naive_seconds = naive_sum[row.instance] / row.naive_runs;
    }
  }
  return rows;
}

void print_table_one(std::ostream& out, const std::vector<TableRow>& rows) {
  out << std::left << std::setw(12) << "Problem" << std::right << std::setw(22)
      << "Avg. transfers solved" << std::setw(22) << "Avg. s per transfer" << std::setw(18)
      << "Naive planning s" << std::setw(18) << "All-regrasps s" << std::setw(7) << "Runs"
      << "\n";
  for (const auto& row : rows) {
    std::ostringstream solved, per_transfer, naive, first;
    solved << std::fixed << std::setprecision(1) << row.transfers_solved << " of "
           << row.potential_transfers;
    if (row.anytime_runs == 0) solved.str("");
    if (row.seconds_per_transfer >= 0) {
      per_transfer << std::fixed << std::setprecision(2) << row.seconds_per_transfer;
    } else {
      per_transfer << "—";
    }
    if (row.naive_runs == 0) {
      naive << "";
    } else if (row.naive_seconds >= 0) {
      naive << std::fixed << std::setprecision(1) << row.naive_seconds;
    } else {
      naive << "—";
    }
    if (row.all_regrasps_seconds >= 0) {
      first << std::fixed << std::setprecision(2) << row.all_regrasps_seconds;
    } else {
      first << "—";
    }
    // "—" is one column wide but three bytes; pad by hand so the columns line up.
    auto pad = [](const std::string& text, int width) {
      int visible = 0;
      for (unsigned char c : text) visible += (c & 0xC0) != 0x80;
      return std::string(static_cast<std::size_t>(std::max(0, width - visible)), ' ') + text;
    };
    out << std::left << std::setw(12) << row.instance << std::right << pad(solved.str(), 22)
        << pad(per_transfer.str(), 22) << pad(naive.str(), 18) << pad(first.str(), 18)
        << std::setw(7) << row.anytime_runs + row.naive_runs;
    if (row.invalid_plans > 0) out << "  (" << row.invalid_plans << " invalid plans)";
    out << "\n";
  }
}

}  // namespace tenon::experiments
