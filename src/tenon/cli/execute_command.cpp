#include <cstdio>
#include <iostream>
#include <memory>

#include "tenon/cli/commands.h"
#include "tenon/cli/exit_codes.h"
#include "tenon/cli/parameter_flags.h"
#include "tenon/core/error.h"
#include "tenon/core/text.h"
#include "tenon/execution/execute.h"
#include "tenon/execution/execution_json.h"
#include "tenon/execution/hand_off_timing.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/files.h"
#include "tenon/plan/plan_json.h"
#include "tenon/validate/validate.h"

namespace tenon::cli {
namespace {

struct ExecuteOptions {
  std::string problem_file;
  std::string plan_file;
  std::string out_file;
  std::uint64_t seed = 1;
  std::size_t iterations = execution::MotionOptions{}.iterations;
  std::shared_ptr<ResolutionFlags> resolution;  // the steps the plan was made at
};

std::string seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", seconds);
  return text;
}

int run_execute(const ExecuteOptions& options) {
  plan::check_output_file(options.out_file, {options.problem_file, options.plan_file});
  const scene::Problem problem =
      io::load_problem(options.problem_file, options.resolution->given());
  const plan::PlanDocument plan = plan::read_plan_file(options.plan_file);
  const auto report = validate::validate_plan(problem, plan);
  if (!report.valid()) {
    throw Error("the plan " + options.plan_file + " is not a valid plan of " +
                    options.problem_file + " (" + std::to_string(report.violations.size()) +
                    " violations); see `tenon validate`",
                ErrorKind::kInput);
  }
  execution::ExecutionOptions execute;
  execute.seed = options.seed;
  execute.motion.iterations = options.iterations;
  execution::ExecutionDocument document = execution::plan_execution(problem, plan, execute);
  document.plan_sha256 = plan::sha256_of_file(options.plan_file);
  plan::write_file_atomically(options.out_file, execution::to_json_text(document));
  const int unplanned = document.unplanned();
  std::cerr << "tenon: " << document.motions.size() << " motions of " << document.robots.size()
            << " robots, makespan " << document.makespan << " s; " << unplanned
            << " not planned; execution written to " << options.out_file << "\n";
  const auto hand_offs = execution::hand_off_timings(document);
  for (const auto& hand_off : hand_offs) {
    std::cerr << "  hand-off of " << hand_off.assembly << " after " << hand_off.producer
              << ": robot " << hand_off.giver << " to robot " << hand_off.receiver << ", "
              << seconds_text(hand_off.seconds()) << " s\n";
  }
  if (!hand_offs.empty()) {
    std::cerr << "tenon: hand-offs: " << hand_offs.size() << ", "
              << seconds_text(execution::mean_hand_off_seconds(hand_offs))
              << " s each on average (what tenon plan --regrasp-cost takes)\n";
  }
  for (const auto& motion : document.motions) {
    if (motion.planned) continue;
    std::cerr << "  robot " << motion.robot << " " << motion.purpose << " for operation "
              << motion.operation << ", input " << motion.input << ": " << motion.reason << "\n";
  }
  return status(unplanned == 0 ? ExitCode::kSuccess : ExitCode::kInfeasible);
}

}  // namespace

Command add_execute_command(CLI::App& app) {
  auto options = std::make_shared<ExecuteOptions>();
  CLI::App* sub = app.add_subcommand(
      "execute",
      "Assign the robots to a plan and plan their motions (exit 3 when the team is too small or "
      "a motion cannot be planned; the file then lists why)");
  sub->add_option("problem", options->problem_file, "problem file (YAML)")->required();
  sub->add_option("plan", options->plan_file, "plan file (JSON), valid for the problem")
      ->required();
  sub->add_option("--out", options->out_file, "execution file to write (JSON)")->required();
  sub->add_option("--seed", options->seed, "seed of the motion planner")->capture_default_str();
  sub->add_option("--motion-iterations", options->iterations,
                  "RRT-Connect iterations per motion before it counts as not found")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  options->resolution = std::make_shared<ResolutionFlags>(*sub);
  return {sub, [options] { return run_execute(*options); }};
}

}  // namespace tenon::cli
