// The library used directly: load a problem, build its domains, plan, and print the result.
// Built as build/example_plan_chair; run it from the repository root.

#include <cstdio>
#include <string>

#include "tenon/domain/domain.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/planners/planner.h"

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : "examples/chair.yaml";
  try {
    const tenon::scene::Problem problem = tenon::io::load_problem(path);
    tenon::domain::DomainOptions domain_options;
    const auto domains = tenon::domain::build_domains(problem, domain_options);
    tenon::planners::GraspCsp csp(problem, domains);
    auto planner = tenon::planners::make_planner("anytime");
    const auto result = planner->solve(csp, {.seed = 7}, tenon::stop_after(30.0));
    if (!result.best) {
      std::printf("no plan (%s)\n", result.infeasible_reason.c_str());
      return 3;
    }
    std::printf("%s: %d regrasps, %d of %d transfers after %.2f s\n", problem.name.c_str(),
                result.regrasps, result.transfers, result.potential_transfers, result.seconds);
    for (const auto& point : result.trace) {
      std::printf("  %.3f s: %d regrasps\n", point.seconds, point.regrasps);
    }
    return 0;
  } catch (const tenon::Error& e) {
    // The kind says what went wrong: bad input, an infeasible problem, I/O, ...
    std::fprintf(stderr, "%s error: %s\n", std::string(tenon::to_string(e.kind())).c_str(),
                 e.what());
    return e.kind() == tenon::ErrorKind::kInput ? 2 : 1;
  }
}
