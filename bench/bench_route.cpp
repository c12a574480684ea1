// The C++ route of bench/python_overhead.py: reads a problem, builds its domains, plans to a
// target with a seed (a deterministic run) and writes the plan file as `tenon plan` does, then
// prints the seconds of each step as JSON on standard output.
// Usage: bench_route PROBLEM SEED TARGET_REGRASPS THREADS OUT
#include <cstdio>
#include <string>

#include "tenon/core/stop.h"
#include "tenon/domain/domain.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/files.h"
#include "tenon/plan/plan_json.h"
#include "tenon/planners/parameters.h"
#include "tenon/planners/plan_export.h"
#include "tenon/planners/planner.h"

namespace {

struct RouteArguments {
  std::string problem;
  std::uint64_t seed = 1;
  int target_regrasps = 0;
  int threads = 0;
  std::string out;
};

// What `tenon plan` records: every option and the problem's discretization.
std::map<std::string, std::string> recorded(const tenon::planners::RunOptions& run,
                                            const tenon::scene::Problem& problem) {
  auto options = tenon::planners::option_texts(run);
  options["base_distance_step"] = std::to_string(problem.discretization.base_distance_step);
  options["base_yaw_step"] = std::to_string(problem.discretization.base_yaw_step);
  options["grasp_step"] = std::to_string(problem.discretization.grasp_step);
  return options;
}

int route(const RouteArguments& arguments) {
  tenon::Stopwatch clock;
  const auto problem = tenon::io::load_problem(arguments.problem);
  const double load = clock.seconds();
  tenon::domain::DomainOptions domain_options;
  domain_options.threads = arguments.threads;
  const auto domains = tenon::domain::build_domains(problem, domain_options);
  const double built = clock.seconds();
  tenon::planners::RunOptions run;
  run.time_limit = 600.0;  // a net: the target stops the run
  run.target_regrasps = arguments.target_regrasps;
  run.planner_options.seed = arguments.seed;
  auto progress = std::make_shared<tenon::planners::PlannerProgress>();
  tenon::planners::GraspCsp csp(problem, domains);
  auto planner = tenon::planners::make_planner(run.planner);
  const auto result = planner->solve(csp, run.planner_options,
                                     tenon::planners::run_stop(run, progress), nullptr, progress);
  const double planned = clock.seconds();
  if (!result.best) return 5;
  const auto document = tenon::planners::make_plan_document(csp, result, run.planner,
                                                            arguments.seed, recorded(run, problem));
  tenon::plan::write_file_atomically(arguments.out, tenon::plan::to_json(document));
  const double written = clock.seconds();
  std::printf("{\"load\": %.6f, \"domains\": %.6f, \"plan\": %.6f, \"write\": %.6f}\n", load,
              built - load, planned - built, written - planned);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: bench_route PROBLEM SEED TARGET_REGRASPS THREADS OUT\n");
    return 2;
  }
  try {
    return route({argv[1], std::stoull(argv[2]), std::stoi(argv[3]), std::stoi(argv[4]), argv[5]});
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_route: %s\n", error.what());
    return 1;
  }
}
