#include "tenon/cli/domain_report.h"

#include "tenon/cli/commands.h"

#include <unistd.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace tenon::cli {

domain::Domains build_domains_telling(const scene::Problem& problem, int threads, bool quiet,
                                      const StopConditionPtr& stop) {
  domain::DomainOptions domain_options;
  domain_options.threads = threads;
  domain_options.stop = stop;
  const bool terminal = isatty(STDERR_FILENO) != 0;
  if (!quiet) {
    std::cerr << "tenon: building the domains of " << problem.operations.size() << " operations"
              << (terminal ? "" : "\n") << std::flush;
    domain_options.progress = [terminal](std::size_t done, std::size_t total) {
      if (terminal) {
        std::cerr << "\r\033[Ktenon: building domains: " << done << " of " << total << " variables"
                  << (done == total ? "\n" : "") << std::flush;
      }
    };
  }
  return domain::build_domains(problem, domain_options);
}

bool report_empty_domains(const scene::Problem& problem, const domain::Domains& domains) {
  const auto empty = domains.empty_variables();
  for (const VariableId id : empty) {
    const auto& variable = domains.variable(id);
    std::cerr << "tenon: infeasible: operation " << problem.operation(variable.operation).name
              << ", input " << problem.assembly(variable.assembly).name << ": "
              << variable.stats.summary()
              << ". Move the operation closer to where the robots can stand, clear the obstacles "
                 "around it, or refine the discretization.\n";
  }
  return !empty.empty();
}

void print_mesh_grasps(const scene::Problem& problem, std::ostream& out) {
  for (const scene::Part& part : problem.parts) {
    if (part.mesh_grasp_stats.contacts == 0) continue;
    out << "part " << part.name << ": " << part.grasps.size() << " grasps generated; on its meshes "
        << part.mesh_grasp_stats.summary() << "\n";
  }
}

namespace {

CLI::Validator number_check(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        double value = 0.0;
        std::size_t used = 0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != text.size() || !std::isfinite(value)) return "'" + text + "' is not a number";
        if (value < 0.0 || (!allow_zero && value == 0.0)) {
          return "must be " + std::string(allow_zero ? "zero or more" : "more than zero") +
                 ", not " + text;
        }
        return {};
      },
      allow_zero ? "NUMBER >= 0" : "NUMBER > 0");
}

}  // namespace

CLI::Validator positive_number() {
  return number_check(false);
}

CLI::Validator non_negative_number() {
  return number_check(true);
}

}  // namespace tenon::cli
