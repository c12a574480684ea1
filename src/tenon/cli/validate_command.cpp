#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>

#include "tenon/cli/commands.h"
#include "tenon/cli/exit_codes.h"
#include "tenon/cli/parameter_flags.h"
#include "tenon/core/error.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/plan_json.h"
#include "tenon/validate/execution_check.h"
#include "tenon/validate/reachability.h"
#include "tenon/validate/validate.h"

namespace tenon::cli {
namespace {

struct ValidateOptions {
  std::string problem_file;
  std::string plan_file;
  std::string execution_file;  // optional
  bool reachability = false;
  std::shared_ptr<ResolutionFlags> resolution;  // the steps the plan was made at
};

std::string read_text_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read the " + what + " " + path, ErrorKind::kInput);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void print_violations(const std::vector<validate::Violation>& violations) {
  std::cout << "invalid: " << violations.size()
            << (violations.size() == 1 ? " violation\n" : " violations\n");
  for (const auto& v : violations) {
    std::cout << "  [" << v.kind << "]";
    if (!v.operation.empty()) std::cout << " operation " << v.operation;
    if (!v.input.empty()) std::cout << ", input " << v.input;
    std::cout << ": " << v.message << "\n";
  }
}

// A plan names each grasp by its index among the grasps generated at the plan's steps, so a plan
// checked at other steps fails on nearly every grasp. When the steps the plan records differ from
// the ones validated at, the flags that reproduce the plan's; empty when they agree or the plan
// records none.
std::string resolution_hint(const scene::Problem& problem, const plan::PlanDocument& plan) {
  struct Step {
    const char* recorded_name;
    const char* flag;
    double used;
    double to_flag_unit;
  };
  const auto& steps = problem.discretization;
  const Step checked[] = {
      {"base_distance_step", "--base-distance-step", steps.base_distance_step, 1.0},
      {"base_yaw_step", "--base-yaw-step-deg", steps.base_yaw_step, 180.0 / std::numbers::pi},
      {"grasp_step", "--grasp-step", steps.grasp_step, 1.0}};
  std::ostringstream flags;
  for (const Step& step : checked) {
    const auto recorded = plan.options.find(step.recorded_name);
    if (recorded == plan.options.end()) continue;
    // plan writes std::to_string of the value, so the same text means the same step.
    if (recorded->second == std::to_string(step.used)) continue;
    double value = 0.0;
    try {
      value = std::stod(recorded->second);
    } catch (const std::exception&) {
      continue;  // not a number: the plan reader's checks are the place to say so
    }
    flags << " " << step.flag << " " << value * step.to_flag_unit;
  }
  if (flags.str().empty()) return "";
  return "note: the plan was made at other resolution steps than it was checked at; its grasp "
         "indices refer to the grasps generated at its own steps. Check it again with:" +
         flags.str() + "\n";
}

int run_validate(const ValidateOptions& options) {
  const scene::Problem problem =
      io::load_problem(options.problem_file, options.resolution->given());
  const plan::PlanDocument plan = plan::read_plan_file(options.plan_file);
  const auto report = validate::validate_plan(problem, plan);
  if (!report.valid()) {
    print_violations(report.violations);
    std::cout << resolution_hint(problem, plan);
    return status(ExitCode::kInvalidPlan);
  }
  std::cout << "valid: " << plan.operations.size() << " operations, "
            << report.configurations_checked << " configurations and " << report.transfers_checked
            << " transfers checked; " << plan.regrasps
            << (plan.regrasps == 1 ? " regrasp\n" : " regrasps\n");
  if (options.reachability) {
    const auto reachability = validate::check_reachability(problem, plan);
    if (!reachability.reachable()) {
      std::cout << "trapped: " << reachability.trapped.size()
                << (reachability.trapped.size() == 1 ? " robot\n" : " robots\n");
      for (const auto& trapped : reachability.trapped) {
        std::cout << "  [trapped] operation " << trapped.operation << ", input " << trapped.input
                  << " (" << trapped.when << "): " << trapped.reason << "\n";
      }
      return status(ExitCode::kInvalidPlan);
    }
    std::cout << "reachable: " << reachability.configurations_checked
              << " arrivals and departures checked\n";
  }
  if (options.execution_file.empty()) return 0;
  const auto execution = validate::validate_execution(
      problem, plan, read_text_file(options.execution_file, "execution file"));
  if (!execution.valid()) {
    print_violations(execution.violations);
    return status(ExitCode::kInvalidPlan);
  }
  std::cout << "valid execution: " << execution.motions << " path segments, "
            << execution.states_checked << " states checked, makespan " << execution.makespan
            << " s\n";
  return 0;
}

}  // namespace

Command add_validate_command(CLI::App& app) {
  auto options = std::make_shared<ValidateOptions>();
  CLI::App* sub = app.add_subcommand(
      "validate",
      "Check a plan against its problem from first principles (exit 4 with every "
      "violation listed when it is not valid)");
  sub->add_option("problem", options->problem_file, "problem file (YAML)")->required();
  sub->add_option("plan", options->plan_file, "plan file (JSON)")->required();
  sub->add_flag("--reachability", options->reachability,
                "also report every robot trapped on its way to or from its configuration "
                "(docs/execution-format.md, Reachability)");
  sub->add_option("--execution", options->execution_file,
                  "also check this execution file (tenon execute) against the problem and plan");
  // A plan made with --grasp-step names grasps generated at that step.
  options->resolution = std::make_shared<ResolutionFlags>(*sub);
  return {sub, [options] { return run_validate(*options); }};
}

}  // namespace tenon::cli
