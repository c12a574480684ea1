#include "tenon/cli/domain_report.h"

#include <iostream>

namespace tenon::cli {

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

}  // namespace tenon::cli
