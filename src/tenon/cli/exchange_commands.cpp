#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "tenon/cli/commands.h"
#include "tenon/cli/domain_report.h"
#include "tenon/cli/exit_codes.h"
#include "tenon/cli/parameter_flags.h"
#include "tenon/core/error.h"
#include "tenon/domain/domain.h"
#include "tenon/exchange/cost_network.h"
#include "tenon/exchange/toulbar2.h"
#include "tenon/exchange/value_map.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/files.h"
#include "tenon/plan/plan_json.h"
#include "tenon/planners/grasp_csp.h"

namespace tenon::cli {
namespace {

struct ExportOptions {
  std::string problem_file;
  std::string format = "wcsp";
  std::string out;
  std::string map;  // default: out + ".map.json"
  int threads = 0;
  std::shared_ptr<ResolutionFlags> resolution;
};

struct ImportOptions {
  std::string problem_file;
  std::string solution_file;
  std::string map;
  std::string out;
  int threads = 0;
};

std::string map_file_of(const ExportOptions& options) {
  return options.map.empty() ? options.out + ".map.json" : options.map;
}

std::string read_text(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError({path, 0, 0}, "cannot read the " + what + " " + path +
                                       ": it does not exist or is not a readable file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

domain::Domains domains_of(const scene::Problem& problem, int threads) {
  domain::DomainOptions options;
  options.threads = threads;
  return domain::build_domains(problem, options);
}

int run_export(const ExportOptions& options) {
  const auto format = exchange::format_named(options.format);
  const std::string map_file = map_file_of(options);
  plan::check_output_file(options.out, {options.problem_file});
  plan::check_output_file(map_file, {options.problem_file, options.out});
  const scene::Problem problem =
      io::load_problem(options.problem_file, options.resolution->given());
  const domain::Domains domains = domains_of(problem, options.threads);
  if (report_empty_domains(problem, domains)) return status(ExitCode::kInfeasible);
  planners::GraspCsp csp(problem, domains);
  const exchange::CostNetwork network = exchange::build_cost_network(csp);
  plan::write_file_atomically(options.out, exchange::to_text(network, *format));
  plan::write_file_atomically(map_file, exchange::value_map_json(csp, network, *format));
  std::cerr << "tenon: " << network.variables.size() << " variables (" << domains.variables.size()
            << " configurations, " << csp.slots().size() << " transfers), "
            << network.functions.size() << " cost functions, " << network.tuple_count()
            << " tuples written to " << options.out << "; value map in " << map_file << "\n";
  return 0;
}

// The problem as exported: the map's discretization in place of the file's.
scene::Problem problem_of_map(const ImportOptions& options, const exchange::ValueMap& map) {
  const scene::ResolutionOverride resolution{
      .base_distance_step = map.discretization.base_distance_step,
      .base_yaw_step = map.discretization.base_yaw_step,
      .grasp_step = map.discretization.grasp_step};
  scene::Problem problem = io::load_problem(options.problem_file, resolution);
  if (!map.problem_sha256.empty() &&
      plan::sha256_of_file(options.problem_file) != map.problem_sha256) {
    // A map beside the wrong network is the likelier slip than an edited file: say which.
    if (!map.problem_name.empty() && map.problem_name != problem.name) {
      throw InputError({options.map, 0, 0},
                       "the value map was exported from problem '" + map.problem_name +
                           "', not from '" + problem.name + "' of " + options.problem_file +
                           "; give the map written beside the network of this problem");
    }
    throw InputError({options.map, 0, 0}, "the value map was exported from another version of " +
                                              options.problem_file +
                                              " (its sha256 differs); export again from this file");
  }
  return problem;
}

int run_import(const ImportOptions& options) {
  plan::check_output_file(options.out, {options.problem_file, options.solution_file, options.map});
  const exchange::ValueMap map =
      exchange::read_value_map(read_text(options.map, "value map"), options.map);
  const auto solution = exchange::read_solution(read_text(options.solution_file, "solution file"),
                                                options.solution_file, map.domain_sizes);
  const scene::Problem problem = problem_of_map(options, map);
  const domain::Domains domains = domains_of(problem, options.threads);
  planners::GraspCsp csp(problem, domains);
  const plan::PlanDocument document =
      exchange::plan_from_solution(csp, map, solution, options.solution_file);
  plan::write_file_atomically(options.out, plan::to_json(document));
  std::cerr << "tenon: " << document.regrasps << " regrasps, " << document.transfers << " of "
            << document.potential_transfers << " transfers; plan written to " << options.out
            << "\n";
  return 0;
}

}  // namespace

Command add_export_command(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "Write the whole discrete problem (domains, forbidden configuration pairs, transfer costs) "
      "as a cost function network in toulbar2's wcsp or cfn format, with a value map");
  sub->add_option("problem", options->problem_file, "problem file (YAML)")->required();
  sub->add_option("--format", options->format, "wcsp or cfn")
      ->check(CLI::IsMember({"wcsp", "cfn"}))
      ->default_str("wcsp");
  sub->add_option("--out", options->out, "the network file to write")->required();
  sub->add_option("--map", options->map,
                  "the value map to write (JSON: every variable's values as configurations and "
                  "grasps); OUT.map.json if omitted");
  options->resolution = std::make_shared<ResolutionFlags>(*sub);
  sub->add_option("--threads", options->threads, "threads for building domains (0: all cores)")
      ->check(non_negative_number());
  return {sub, [options] { return run_export(*options); }};
}

Command add_import_solution_command(CLI::App& app) {
  auto options = std::make_shared<ImportOptions>();
  CLI::App* sub = app.add_subcommand(
      "import-solution",
      "Turn a toulbar2 solution (toulbar2 FILE -w=SOLUTION) of an exported network into a plan "
      "file that tenon validate checks");
  sub->add_option("problem", options->problem_file, "problem file (YAML) that was exported")
      ->required();
  sub->add_option("solution", options->solution_file, "solution file toulbar2 wrote")->required();
  sub->add_option("--map", options->map, "the value map tenon export wrote")->required();
  sub->add_option("--out", options->out, "plan file to write (JSON)")->required();
  sub->add_option("--threads", options->threads, "threads for building domains (0: all cores)")
      ->check(non_negative_number());
  return {sub, [options] { return run_import(*options); }};
}

}  // namespace tenon::cli
