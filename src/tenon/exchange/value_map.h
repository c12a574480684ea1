#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "tenon/exchange/cost_network.h"
#include "tenon/exchange/toulbar2.h"
#include "tenon/plan/plan_document.h"
#include "tenon/planners/grasp_csp.h"

namespace tenon::exchange {

// What turns a solution of an exported network back into a plan: the problem it came from, the
// discretization its domains were built at, and every network variable with, by value index,
// the configuration and grasp (or for a transfer variable, the regrasp or the transfer) it stands
// for. Written as JSON next to the exported file (docs/exchange.md).
struct ValueMap {
  std::string problem_name;
  std::string problem_sha256;  // empty when the problem had no file
  scene::Discretization discretization;
  std::vector<std::size_t> domain_sizes;    // of every network variable, in order
  std::size_t configuration_variables = 0;  // the first ones; the transfer variables follow
};

std::string value_map_json(const planners::GraspCsp& csp, const CostNetwork& network,
                           Format format);
// Throws InputError naming `file` for text that is not a value map.
ValueMap read_value_map(const std::string& text, const std::string& file);

// The plan a solution stands for, on the grasp CSP rebuilt from the map's problem and
// discretization. Throws InputError naming `solution_file` when the map does not fit the rebuilt
// domains or the solution does not fit the map.
plan::PlanDocument plan_from_solution(const planners::GraspCsp& csp, const ValueMap& map,
                                      const std::vector<std::size_t>& solution,
                                      const std::string& solution_file);

}  // namespace tenon::exchange
