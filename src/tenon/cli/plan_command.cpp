#include <unistd.h>

#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "tenon/cli/commands.h"
#include "tenon/cli/domain_report.h"
#include "tenon/cli/exit_codes.h"
#include "tenon/cli/parameter_flags.h"
#include "tenon/cli/signals.h"
#include "tenon/core/error.h"
#include "tenon/core/stop.h"
#include "tenon/domain/domain.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/files.h"
#include "tenon/plan/plan_json.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/parameters.h"
#include "tenon/planners/plan_export.h"
#include "tenon/planners/planner.h"
#include "tenon/validate/reachability.h"

namespace tenon::cli {
namespace {

struct PlanOptions {
  std::string problem_file;
  std::string options_from;  // a plan file whose recorded options are the defaults
  std::string out;
  bool quiet = false;
  bool reachability = false;
  int threads = 0;
  std::shared_ptr<ParameterFlags> flags;  // every run and planner parameter
  std::shared_ptr<ResolutionFlags> resolution;
};

std::string count(int n, const char* noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

// A cost in its shortest text: "3", "2.5".
std::string number_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// ", regrasp cost 2.5" when the costs are not all 1, and ", lower bound 2" when stopped with one.
std::string cost_text(const planners::PlannerResult& result) {
  std::string text;
  if (result.regrasp_cost != static_cast<double>(result.regrasps)) {
    text += ", regrasp cost " + number_text(result.regrasp_cost);
  }
  if (result.lower_bound && !result.optimal) {
    text += ", lower bound " + number_text(*result.lower_bound);
  }
  return text;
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

  void on_lower_bound(double bound, double seconds) override {
    bound_ = bound;
    if (quiet_) return;
    if (terminal_) {
      draw(imposed_, seconds, true);
    } else {
      std::cerr << "tenon: " << std::fixed << std::setprecision(2) << seconds
                << " s: proven lower bound " << number_text(bound) << "\n";
    }
  }

  void finish() {
    if (!quiet_ && terminal_ && drawn_) std::cerr << "\n";
  }

 private:
  std::string describe_best() const {
    std::string text = best_ < 0 ? std::string("no plan yet") : count(best_, "regrasp");
    if (bound_) text += " (lower bound " + number_text(*bound_) + ")";
    return text;
  }
  void draw(int imposed, double seconds, bool force) {
    imposed_ = imposed;
    if (!force && seconds - last_draw_ < 0.1) return;
    std::ostringstream line;
    line << "\r\033[K"
         << "tenon: best " << describe_best() << " | imposing " << imposed << " transfers | "
         << std::fixed << std::setprecision(1) << seconds << " s";
    std::cerr << line.str() << std::flush;
    drawn_ = true;
    last_draw_ = seconds;
  }

  bool quiet_;
  bool terminal_;
  bool drawn_ = false;
  int best_ = -1;
  int imposed_ = 0;
  std::optional<double> bound_;
  double last_draw_ = -1e9;
};

// The run the command line asks for: the defaults, then the options recorded in
// --options-from, then the flags given.
planners::RunOptions run_options(const PlanOptions& options) {
  planners::RunOptions run;
  if (!options.options_from.empty()) {
    planners::apply_option_texts(run, plan::read_plan_file(options.options_from).options,
                                 options.options_from);
  }
  planners::apply_option_texts(run, options.flags->given(), "the command line");
  return run;
}

// Every option of the run as the plan file records it, with the problem's discretization.
std::map<std::string, std::string> recorded_options(const planners::RunOptions& run,
                                                    const scene::Problem& problem) {
  auto recorded = planners::option_texts(run);
  recorded["base_distance_step"] = std::to_string(problem.discretization.base_distance_step);
  recorded["base_yaw_step"] = std::to_string(problem.discretization.base_yaw_step);
  recorded["grasp_step"] = std::to_string(problem.discretization.grasp_step);
  return recorded;
}

// Writes the plan to --out (atomically) or standard output.
void write_plan(const PlanOptions& options, const planners::RunOptions& run,
                const planners::GraspCsp& csp, const planners::PlannerResult& result) {
  const auto document = planners::make_plan_document(
      csp, result, run.planner, run.planner_options.seed, recorded_options(run, csp.problem()));
  const std::string json = plan::to_json(document);
  if (options.out.empty() || options.out == "-") {
    std::cout << json;
  } else {
    plan::write_file_atomically(options.out, json);
  }
}

// The outcome: an exit code and a message, and the plan file when there is a plan.
int finish(const PlanOptions& options, const planners::RunOptions& run,
           const planners::GraspCsp& csp, const planners::PlannerResult& result) {
  if (result.status == planners::PlannerResult::Status::kInfeasible) {
    std::cerr << "tenon: infeasible: " << result.infeasible_reason
              << ". Refine the discretization or give the operation more room.\n";
    return status(ExitCode::kInfeasible);
  }
  if (!result.best) {
    std::cerr << "tenon: stopped (" << to_string(result.stopped_by)
              << ") before any plan was found; no plan written\n";
    return status(ExitCode::kNoPlan);
  }
  write_plan(options, run, csp, result);
  if (!options.quiet) {
    std::cerr << "tenon: " << count(result.regrasps, "regrasp") << ", " << result.transfers
              << " of " << count(result.potential_transfers, "transfer") << cost_text(result)
              << (result.optimal ? " (optimal)" : "") << "; stopped by "
              << to_string(result.stopped_by) << " after " << std::fixed << std::setprecision(2)
              << result.seconds << " s";
    if (!options.out.empty() && options.out != "-")
      std::cerr << "; plan written to " << options.out;
    std::cerr << "\n";
  }
  return 0;
}

// Strikes a trapped robot's configuration from its variable's domain (once, though it may be
// trapped both ways); false when that leaves the domain empty.
bool strike(domain::Domains& domains, const scene::Problem& problem, const plan::PlanDocument& plan,
            const validate::TrappedRobot& trapped) {
  const auto operation = problem.find_operation(trapped.operation);
  if (!operation) return true;
  for (const auto& planned : plan.operations) {
    if (planned.name != trapped.operation) continue;
    for (std::size_t i = 0; i < planned.inputs.size(); ++i) {
      if (planned.inputs[i].assembly != trapped.input) continue;
      auto& variable = domains.variables[domains.variable_of(*operation, InputIndex(i)).index()];
      const auto& q = planned.inputs[i].q;
      for (std::size_t v = 0; v < variable.values.size(); ++v) {
        const auto& value = variable.values[v].q;
        bool same = value.base.x == q.base.x && value.base.y == q.base.y &&
                    value.base.yaw == q.base.yaw && value.arm.size == q.arm.size;
        for (int j = 0; same && j < q.arm.size; ++j) same = value.arm[j] == q.arm[j];
        if (!same) continue;
        variable.values.erase(variable.values.begin() + static_cast<std::ptrdiff_t>(v));
        variable.robot_aabbs.erase(variable.robot_aabbs.begin() + static_cast<std::ptrdiff_t>(v));
        break;
      }
      return !variable.values.empty();
    }
  }
  return true;
}

// --reachability: plan, check the plan's reachability (validate/reachability.h), strike every
// trapped configuration from its domain, and plan again, until a plan has no trapped robot.
int plan_reachable(const PlanOptions& options, const planners::RunOptions& run,
                   planners::Planner& planner, const scene::Problem& problem,
                   domain::Domains domains) {
  planners::PlannerOptions planner_options = run.planner_options;
  planner_options.threads = options.threads;
  const auto interrupt = interrupt_stop();
  validate::ReachabilityCache proven;  // what every round's check found, by operation
  for (int round = 1, struck = 0;; ++round) {
    auto progress = std::make_shared<planners::PlannerProgress>();
    planners::GraspCsp csp(problem, domains);
    ProgressLine line(options.quiet);
    const planners::PlannerResult result = planner.solve(
        csp, planner_options, planners::run_stop(run, progress, {interrupt}), &line, progress);
    line.finish();
    if (!result.best) return finish(options, run, csp, result);
    const auto plan = planners::make_plan_document(
        csp, result, run.planner, run.planner_options.seed, recorded_options(run, csp.problem()));
    const auto report = validate::check_reachability(problem, plan, {}, &proven);
    if (!options.quiet) {
      std::cerr << "tenon: reachability: round " << round << ": "
                << count(report.configurations_checked, "arrival or departure check") << ", "
                << count(report.operations_cached, "operation") << " known from earlier "
                << "rounds\n";
    }
    if (report.reachable()) {
      if (!options.quiet) {
        std::cerr << "tenon: reachability: no trapped robot after " << count(round, "round") << ", "
                  << count(struck, "configuration") << " struck\n";
      }
      return finish(options, run, csp, result);
    }
    std::set<std::pair<std::string, std::string>> seen;
    for (const auto& trapped : report.trapped) {
      if (!seen.insert({trapped.operation, trapped.input}).second) continue;
      if (!options.quiet) {
        std::cerr << "tenon: reachability: round " << round << ": trapped in operation "
                  << trapped.operation << ", input " << trapped.input << " (" << trapped.when
                  << "); striking the configuration\n";
      }
      ++struck;
      if (!strike(domains, problem, plan, trapped)) {
        std::cerr << "tenon: infeasible: every configuration of input " << trapped.input
                  << " of operation " << trapped.operation
                  << " that a plan used traps its robot, and none is left\n";
        return status(ExitCode::kInfeasible);
      }
    }
  }
}

int run_plan(const PlanOptions& options) {
  // main has installed the handlers already; a plan command run in-process has not.
  const auto interrupt = interrupt_stop();
  // Before any work: a plan that cannot be written is found out now, not after planning.
  if (!options.out.empty() && options.out != "-") {
    plan::check_output_file(options.out, {options.problem_file, options.options_from});
  }

  const planners::RunOptions run = run_options(options);
  auto planner = planners::make_planner(run.planner);
  const scene::Problem problem =
      io::load_problem(options.problem_file, options.resolution->given());
  Stopwatch clock;
  const domain::Domains domains =
      build_domains_telling(problem, options.threads, options.quiet, interrupt);
  if (!domains.complete) {
    std::cerr << "tenon: interrupted while building domains; no plan written\n";
    return status(ExitCode::kNoPlan);
  }
  if (report_empty_domains(problem, domains)) return status(ExitCode::kInfeasible);
  if (!options.quiet) {
    std::cerr << "tenon: " << domains.total_values() << " configurations in "
              << domains.variables.size() << " variables (" << std::fixed << std::setprecision(1)
              << clock.seconds() << " s); planning with " << planner->name() << "\n";
  }

  if (options.reachability) return plan_reachable(options, run, *planner, problem, domains);
  auto progress = std::make_shared<planners::PlannerProgress>();
  planners::GraspCsp csp(problem, domains);
  ProgressLine line(options.quiet);
  planners::PlannerOptions planner_options = run.planner_options;
  planner_options.threads = options.threads;
  const planners::PlannerResult result = planner->solve(
      csp, planner_options, planners::run_stop(run, progress, {interrupt}), &line, progress);
  line.finish();
  return finish(options, run, csp, result);
}

}  // namespace

Command add_plan_command(CLI::App& app) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan",
      "Plan robot configurations and grasps for every operation, with as few regrasps as "
      "the planner finds; Ctrl-C or SIGTERM stops and keeps the best plan");
  sub->add_option("problem", options->problem_file, "problem file (YAML)")->required();
  options->flags = std::make_shared<ParameterFlags>(*sub, all_parameters());
  options->resolution = std::make_shared<ResolutionFlags>(*sub);
  sub->add_option("--options-from", options->options_from,
                  "plan file whose recorded options this run takes, except those given here; "
                  "with the same problem file it repeats the run")
      ->check(CLI::ExistingFile);
  sub->add_option("--out", options->out, "plan file to write (JSON); standard output if omitted");
  sub->add_flag("--quiet", options->quiet, "no progress line");
  sub->add_flag("--reachability", options->reachability,
                "return only a plan without trapped robots: check each plan found for robots "
                "trapped on their way in or out (docs/execution-format.md), strike their "
                "configurations and plan again");
  sub->add_option("--threads", options->threads,
                  "threads for building domains (0: all cores) and for the exact planner's "
                  "searches (0: all cores); the plan does not depend on it")
      ->check(non_negative_number());
  return {sub, [options] { return run_plan(*options); }};
}

}  // namespace tenon::cli
