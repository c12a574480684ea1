#include <iomanip>
#include <iostream>
#include <memory>

#include "tenon/cli/commands.h"
#include "tenon/cli/exit_codes.h"
#include "tenon/core/error.h"
#include "tenon/core/stop.h"
#include "tenon/domain/domain.h"
#include "tenon/experiments/collision_share.h"
#include "tenon/experiments/instances.h"
#include "tenon/plan/files.h"

namespace tenon::cli {
namespace {

struct GenerateOptions {
  std::string kind;
  int size = 0;
  std::string out;
  bool report = false;
  std::uint64_t samples = 2000;
  int threads = 0;
};

// Builds the instance's domains and prints how tight each operation is.
int report_instance(const GenerateOptions& options, const scene::Problem& problem) {
  const std::string name = experiments::instance_name(options.kind, options.size);
  Stopwatch clock;
  domain::DomainOptions domain_options;
  domain_options.threads = options.threads;
  const domain::Domains domains = domain::build_domains(problem, domain_options);
  const double build_seconds = clock.seconds();
  const auto report = experiments::measure_tightness(problem, domains, options.samples, 1);

  std::ostream& out = std::cerr;
  out << std::fixed;
  out << "instance " << name << ": " << problem.operations.size() << " operations, "
      << problem.sequential_pairs.size() << " potential transfers, " << domains.variables.size()
      << " variables, " << domains.total_values() << " values (domains built in "
      << std::setprecision(1) << build_seconds << " s)\n";
  std::size_t smallest = SIZE_MAX;
  for (const auto& variable : domains.variables)
    smallest = std::min(smallest, variable.values.size());
  out << "  smallest domain: " << smallest << " values\n";
  for (const auto& op : report.operations) {
    out << "  " << std::left << std::setw(12) << op.operation << std::right << " " << op.variables
        << " robots: " << std::setprecision(1) << std::setw(5) << 100.0 * op.share() << " % of "
        << op.pairs_sampled << " sampled configuration pairs collide\n";
  }
  out << "  robot-robot collision share within operations: " << std::setprecision(1)
      << 100.0 * report.share() << " % (operations from " << 100.0 * report.min_share() << " % to "
      << 100.0 * report.max_share() << " %)\n";
  for (const VariableId id : domains.empty_variables()) {
    const auto& variable = domains.variable(id);
    out << "  empty domain: operation " << problem.operation(variable.operation).name << ", input "
        << problem.assembly(variable.assembly).name << ": " << variable.stats.summary() << "\n";
  }
  return domains.empty_variables().empty() ? 0 : status(ExitCode::kInfeasible);
}

int run_generate(const GenerateOptions& options) {
  if (!options.out.empty() && options.out != "-") plan::check_output_file(options.out);
  const experiments::Instance instance = experiments::make_instance(options.kind, options.size);
  const std::string text = experiments::instance_yaml(instance);
  if (options.out.empty() || options.out == "-") {
    std::cout << text;
  } else {
    plan::write_file_atomically(options.out, text);
  }
  return options.report ? report_instance(options, instance.problem) : 0;
}

}  // namespace

Command add_generate_command(CLI::App& app) {
  auto options = std::make_shared<GenerateOptions>();
  CLI::App* sub = app.add_subcommand(
      "generate",
      "Write a scalability instance of the paper (Stairs-N, Grid-NxN) as a problem file");
  sub->add_option("kind", options->kind, "stairs or grid")
      ->required()
      ->check(CLI::IsMember({"stairs", "grid"}));
  sub->add_option("size", options->size,
                  "steps of the staircase, or cells along a side of the grid")
      ->required()
      ->check(CLI::PositiveNumber);
  sub->add_option("--out", options->out, "problem file to write; standard output if omitted");
  sub->add_flag("--report", options->report,
                "build the domains and print, on standard error, domain sizes and the share of "
                "robot-robot configuration pairs that collide within each operation");
  sub->add_option("--samples", options->samples,
                  "value pairs sampled per pair of variables for --report")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--threads", options->threads, "threads for building domains (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  return {sub, [options] { return run_generate(*options); }};
}

}  // namespace tenon::cli
