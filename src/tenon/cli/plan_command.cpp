#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "tenon/cli/commands.h"
#include "tenon/cli/domain_report.h"
#include "tenon/core/error.h"
#include "tenon/core/stop.h"
#include "tenon/domain/domain.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/files.h"
#include "tenon/plan/plan_json.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/plan_export.h"
#include "tenon/planners/planner.h"

namespace tenon::cli {
namespace {

struct PlanOptions {
  std::string problem_file;
  std::string planner = "anytime";
  double time_limit = 60.0;
  std::uint64_t seed = 1;
  double regrasp_cost = -1.0;
  int target_regrasps = -1;
  std::string local_search = "min-conflicts";
  std::uint64_t min_conflicts_steps = planners::PlannerOptions{}.min_conflicts_steps_per_variable;
  double min_conflicts_walk = planners::PlannerOptions{}.min_conflicts_random_walk;
  bool label_arc_consistency = false;
  std::string value_order = "least-constraining";
  std::string min_conflicts_start = "aligned";
  std::string out;
  bool quiet = false;
  int threads = 0;
};

std::string count(int n, const char* noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

// Raised by SIGINT; the planners poll it through a stop condition.
std::shared_ptr<StopFlag> g_interrupt;  // NOLINT: a signal handler can reach nothing else

extern "C" void on_interrupt(int) {
  if (g_interrupt) g_interrupt->request();
}

// The progress line on stderr: redrawn in place on a terminal, plain lines otherwise.
class ProgressLine final : public planners::PlannerObserver {
 public:
  explicit ProgressLine(bool quiet) : quiet_(quiet), terminal_(isatty(STDERR_FILENO) != 0) {}

  void on_new_best(const plan::TracePoint& point, const csp::Assignment&) override {
    best_ = point.regrasps;
    if (quiet_) return;
    if (terminal_) {
      draw(point.transfers_imposed, point.seconds, true);
    } else {
      std::cerr << "tenon: " << std::fixed << std::setprecision(2) << point.seconds
                << " s: new best plan with " << count(point.regrasps, "regrasp") << " ("
                << count(point.transfers_imposed, "transfer") << " imposed)\n";
    }
  }

  void on_progress(int best, int imposed, double seconds) override {
    best_ = best;
    if (quiet_) return;
    const double interval = terminal_ ? 0.1 : 10.0;
    if (seconds - last_draw_ < interval) return;
    if (terminal_) {
      draw(imposed, seconds, false);
    } else {
      std::cerr << "tenon: " << std::fixed << std::setprecision(1) << seconds << " s: best "
                << describe_best() << ", imposing " << imposed << " transfers\n";
    }
    last_draw_ = seconds;
  }

  void finish() {
    if (!quiet_ && terminal_ && drawn_) std::cerr << "\n";
  }

 private:
  std::string describe_best() const {
    return best_ < 0 ? std::string("no plan yet") : count(best_, "regrasp");
  }
  void draw(int imposed, double seconds, bool force) {
    if (!force && seconds - last_draw_ < 0.1) return;
    std::ostringstream line;
    line << "\r\033[K" << "tenon: best " << describe_best() << " | imposing " << imposed
         << " transfers | " << std::fixed << std::setprecision(1) << seconds << " s";
    std::cerr << line.str() << std::flush;
    drawn_ = true;
    last_draw_ = seconds;
  }

  bool quiet_;
  bool terminal_;
  bool drawn_ = false;
  int best_ = -1;
  double last_draw_ = -1e9;
};

int run_plan(const PlanOptions& options) {
  g_interrupt = std::make_shared<StopFlag>();
  std::signal(SIGINT, on_interrupt);
  const auto interrupt = stop_on_flag(g_interrupt, StopReason::kInterrupt);

  auto planner = planners::make_planner(options.planner);
  planners::PlannerOptions planner_options;
  planner_options.seed = options.seed;
  if (options.local_search == "min-conflicts") {
    planner_options.local_search = planners::LocalSearch::kMinConflicts;
  } else if (options.local_search == "complete") {
    planner_options.local_search = planners::LocalSearch::kComplete;
  } else if (options.local_search == "decomposed") {
    planner_options.local_search = planners::LocalSearch::kDecomposed;
  } else {
    throw Error("--local-search must be min-conflicts, complete or decomposed, not '" +
                    options.local_search + "'",
                ExitCode::kInvalidInput);
  }
  planner_options.min_conflicts_steps_per_variable = options.min_conflicts_steps;
  planner_options.min_conflicts_random_walk = options.min_conflicts_walk;
  planner_options.label_arc_consistency = options.label_arc_consistency;
  planner_options.least_constraining_values = least_constraining(options.value_order);
  planner_options.align_labels = aligned_start(options.min_conflicts_start);

  const scene::Problem problem = io::load_problem(options.problem_file);
  Stopwatch clock;
  domain::DomainOptions domain_options;
  domain_options.threads = options.threads;
  domain_options.stop = interrupt;
  const bool terminal = isatty(STDERR_FILENO) != 0;
  if (!options.quiet) {
    std::cerr << "tenon: building the domains of " << problem.operations.size() << " operations"
              << (terminal ? "" : "\n") << std::flush;
    domain_options.progress = [terminal](std::size_t done, std::size_t total) {
      if (terminal) {
        std::cerr << "\r\033[Ktenon: building domains: " << done << " of " << total
                  << " variables" << (done == total ? "\n" : "") << std::flush;
      }
    };
  }
  const domain::Domains domains = domain::build_domains(problem, domain_options);
  if (!domains.complete) {
    std::cerr << "tenon: interrupted while building domains; no plan written\n";
    return static_cast<int>(ExitCode::kNoPlan);
  }
  if (report_empty_domains(problem, domains)) return static_cast<int>(ExitCode::kInfeasible);
  if (!options.quiet) {
    std::cerr << "tenon: " << domains.total_values() << " configurations in "
              << domains.variables.size() << " variables (" << std::fixed << std::setprecision(1)
              << clock.seconds() << " s); planning with " << planner->name() << "\n";
  }

  auto progress = std::make_shared<planners::PlannerProgress>();
  std::vector<StopConditionPtr> stops{interrupt, stop_after(options.time_limit)};
  if (options.target_regrasps >= 0) stops.push_back(planners::stop_on_target(progress, options.target_regrasps));
  if (options.regrasp_cost >= 0) stops.push_back(planners::stop_on_regrasp_cost(progress, options.regrasp_cost));

  planners::GraspCsp csp(problem, domains);
  ProgressLine line(options.quiet);
  const planners::PlannerResult result =
      planner->solve(csp, planner_options, stop_any(stops), &line, progress);
  line.finish();
  std::signal(SIGINT, SIG_DFL);

  if (result.status == planners::PlannerResult::Status::kInfeasible) {
    std::cerr << "tenon: infeasible: " << result.infeasible_reason
              << ". Refine the discretization or give the operation more room.\n";
    return static_cast<int>(ExitCode::kInfeasible);
  }
  if (!result.best) {
    std::cerr << "tenon: stopped (" << to_string(result.stopped_by)
              << ") before any plan was found; no plan written\n";
    return static_cast<int>(ExitCode::kNoPlan);
  }
  std::map<std::string, std::string> recorded{
      {"planner", options.planner},
      {"time_limit", std::to_string(options.time_limit)},
      {"seed", std::to_string(options.seed)},
      {"regrasp_cost", options.regrasp_cost >= 0 ? std::to_string(options.regrasp_cost) : "off"},
      {"target_regrasps", options.target_regrasps >= 0 ? std::to_string(options.target_regrasps) : "off"},
      {"local_search", options.local_search},
      {"min_conflicts_steps", std::to_string(options.min_conflicts_steps)},
      {"min_conflicts_walk", std::to_string(options.min_conflicts_walk)},
      {"label_arc_consistency", options.label_arc_consistency ? "on" : "off"},
      {"value_order", options.value_order},
      {"min_conflicts_start", options.min_conflicts_start},
      {"base_distance_step", std::to_string(problem.discretization.base_distance_step)},
      {"base_yaw_step", std::to_string(problem.discretization.base_yaw_step)},
      {"grasp_step", std::to_string(problem.discretization.grasp_step)}};
  const auto document =
      planners::make_plan_document(csp, result, options.planner, options.seed, recorded);
  const std::string json = plan::to_json(document);
  if (options.out.empty() || options.out == "-") {
    std::cout << json;
  } else {
    plan::write_file_atomically(options.out, json);
  }
  if (!options.quiet) {
    std::cerr << "tenon: " << count(result.regrasps, "regrasp") << ", " << result.transfers
              << " of " << count(result.potential_transfers, "transfer") << (result.optimal ? " (optimal)" : "")
              << "; stopped by " << to_string(result.stopped_by) << " after " << std::fixed
              << std::setprecision(2) << result.seconds << " s";
    if (!options.out.empty() && options.out != "-") std::cerr << "; plan written to " << options.out;
    std::cerr << "\n";
  }
  return 0;
}

}  // namespace

Command add_plan_command(CLI::App& app) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan", "Plan robot configurations and grasps for every operation, with as few regrasps as "
              "the planner finds; Ctrl-C stops and keeps the best plan");
  sub->add_option("problem", options->problem_file, "problem file (YAML)")->required();
  sub->add_option("--planner", options->planner, "anytime (Algorithm 1) or naive (the baseline)")
      ->check(CLI::IsMember({"anytime", "naive"}))
      ->capture_default_str();
  sub->add_option("--time-limit", options->time_limit, "seconds of planning at most (building the domains comes first and is not counted)")
      ->check(positive_number())
      ->capture_default_str();
  sub->add_option("--seed", options->seed, "seed of every random choice")
      ->check(non_negative_number())
      ->capture_default_str();
  sub->add_option("--regrasp-cost", options->regrasp_cost,
                  "seconds one regrasp takes to execute: stop when time without improvement "
                  "exceeds the cost of the remaining regrasps")
      ->check(non_negative_number());
  sub->add_option("--target-regrasps", options->target_regrasps,
                  "stop once a plan has at most this many regrasps")
      ->check(non_negative_number());
  sub->add_option("--local-search", options->local_search,
                  "anytime's local search: min-conflicts (the paper's), complete (backtracking; "
                  "optimal) or decomposed (operation by operation along the transfers; optimal)")
      ->check(CLI::IsMember({"min-conflicts", "complete", "decomposed"}))
      ->capture_default_str();
  sub->add_option("--min-conflicts-steps", options->min_conflicts_steps,
                  "min-conflicts repair steps per free variable of a neighbourhood")
      ->check(positive_number())
      ->capture_default_str();
  sub->add_option("--min-conflicts-walk", options->min_conflicts_walk,
                  "probability of a random-walk step in min-conflicts (0: the paper's plain "
                  "algorithm, which can stay in a local minimum for the whole run)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub->add_flag("--label-arc-consistency", options->label_arc_consistency,
                "backtracking (naive, complete local search) also keeps the imposed transfer "
                "constraints arc consistent on grasp labels; off is the paper's forward checking");
  add_value_order_option(*sub, options->value_order);
  add_min_conflicts_start_option(*sub, options->min_conflicts_start);
  sub->add_option("--out", options->out, "plan file to write (JSON); standard output if omitted");
  sub->add_flag("--quiet", options->quiet, "no progress line");
  sub->add_option("--threads", options->threads, "threads for building domains (0: all cores)")
      ->check(non_negative_number());
  return {sub, [options] { return run_plan(*options); }};
}

}  // namespace tenon::cli
