#include <iostream>
#include <memory>

#include "tenon/cli/commands.h"
#include "tenon/cli/exit_codes.h"
#include "tenon/cli/parameter_flags.h"
#include "tenon/core/error.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/plan_json.h"
#include "tenon/validate/validate.h"

namespace tenon::cli {
namespace {

struct ValidateOptions {
  std::string problem_file;
  std::string plan_file;
  std::shared_ptr<ResolutionFlags> resolution;  // the steps the plan was made at
};

int run_validate(const ValidateOptions& options) {
  const scene::Problem problem =
      io::load_problem(options.problem_file, options.resolution->given());
  const plan::PlanDocument plan = plan::read_plan_file(options.plan_file);
  const auto report = validate::validate_plan(problem, plan);
  if (report.valid()) {
    std::cout << "valid: " << plan.operations.size() << " operations, "
              << report.configurations_checked << " configurations and " << report.transfers_checked
              << " transfers checked; " << plan.regrasps
              << (plan.regrasps == 1 ? " regrasp\n" : " regrasps\n");
    return 0;
  }
  std::cout << "invalid: " << report.violations.size()
            << (report.violations.size() == 1 ? " violation\n" : " violations\n");
  for (const auto& v : report.violations) {
    std::cout << "  [" << v.kind << "]";
    if (!v.operation.empty()) std::cout << " operation " << v.operation;
    if (!v.input.empty()) std::cout << ", input " << v.input;
    std::cout << ": " << v.message << "\n";
  }
  return status(ExitCode::kInvalidPlan);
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
  // A plan made with --grasp-step names grasps generated at that step.
  options->resolution = std::make_shared<ResolutionFlags>(*sub);
  return {sub, [options] { return run_validate(*options); }};
}

}  // namespace tenon::cli
