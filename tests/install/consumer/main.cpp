// Uses the installed library through its public headers: reads a problem, generates Stairs-1,
// plans it and validates the plan. Prints one line per step; exits 1 on anything unexpected.
#include <iostream>

#include "tenon/core/version.h"
#include "tenon/domain/domain.h"
#include "tenon/experiments/instances.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/plan_export.h"
#include "tenon/planners/planner.h"
#include "tenon/validate/validate.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer PROBLEM_FILE\n";
    return 2;
  }
  std::cout << "tenon " << tenon::kVersion << "\n";
  const tenon::scene::Problem read = tenon::io::load_problem(argv[1]);
  std::cout << read.name << ": " << read.operations.size() << " operations\n";

  const tenon::scene::Problem stairs = tenon::experiments::make_instance("stairs", 1).problem;
  const auto domains = tenon::domain::build_domains(stairs, {});
  tenon::planners::GraspCsp csp(stairs, domains);
  auto planner = tenon::planners::make_planner("anytime");
  const auto result = planner->solve(csp, {.seed = 1}, tenon::stop_after(600.0));
  if (!result.best) return 1;
  const auto plan = tenon::planners::make_plan_document(csp, result, "anytime", 1, {});
  const auto report = tenon::validate::validate_plan(stairs, plan);
  std::cout << stairs.name << ": " << result.regrasps << " regrasps, "
            << (report.valid() ? "valid" : "invalid") << "\n";
  return report.valid() ? 0 : 1;
}
