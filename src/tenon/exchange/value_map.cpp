#include "tenon/exchange/value_map.h"

#include <nlohmann/json.hpp>

#include <filesystem>

#include "tenon/core/error.h"
#include "tenon/plan/files.h"
#include "tenon/planners/plan_export.h"

namespace tenon::exchange {
namespace {

using Json = nlohmann::json;

constexpr const char* kMapFormat = "tenon value map";

Json configuration_value(const scene::Problem& problem, const domain::Value& value) {
  const auto& q = value.q;
  Json arm = Json::array();
  for (int i = 0; i < q.arm.size; ++i) arm.push_back(q.arm[i]);
  return {{"part", problem.part(value.part).name},
          {"grasp", value.grasp.index()},
          {"base", {q.base.x, q.base.y, q.base.yaw}},
          {"arm", arm},
          {"gripper_opening", q.gripper_opening}};
}

Json transfer_value(const planners::GraspCsp& csp, const planners::TransferSlot& slot,
                    const TransferValue& value) {
  if (value.regrasp) return {{"regrasp", true}};
  const auto& problem = csp.problem();
  const auto& producer = problem.operation(slot.pair.producer);
  const InputIndex input = slot.candidate(value.candidate).producer_input;
  return {{"via_input", problem.assembly(producer.input(input).assembly).name},
          {"part", problem.part(value.grasp.part).name},
          {"grasp", value.grasp.grasp.index()}};
}

Json variable_entry(const planners::GraspCsp& csp, const NetworkVariable& variable) {
  const auto& problem = csp.problem();
  Json values = Json::array();
  Json entry = {{"name", variable.name}, {"domain_size", variable.domain_size}};
  if (variable.is_transfer) {
    const auto& slot = csp.slot(variable.slot);
    entry["kind"] = "transfer";
    entry["producer"] = problem.operation(slot.pair.producer).name;
    entry["consumer"] = problem.operation(slot.pair.consumer).name;
    for (const auto& value : variable.transfer_values) {
      values.push_back(transfer_value(csp, slot, value));
    }
  } else {
    const auto& domain_variable = csp.domains().variable(variable.variable);
    entry["kind"] = "configuration";
    entry["variable"] = domain_variable.name;
    for (const auto& value : domain_variable.values) {
      values.push_back(configuration_value(problem, value));
    }
  }
  entry["values"] = std::move(values);
  return entry;
}

template <typename T>
T field(const Json& node, const char* name, const std::string& file) {
  if (!node.is_object() || !node.contains(name)) {
    throw InputError({file, 0, 0}, std::string("the value map has no '") + name +
                                       "'; give the map that tenon export wrote");
  }
  try {
    return node.at(name).get<T>();
  } catch (const Json::exception&) {
    throw InputError({file, 0, 0},
                     std::string("the value map's '") + name + "' is not what tenon export writes");
  }
}

}  // namespace

std::string value_map_json(const planners::GraspCsp& csp, const CostNetwork& network,
                           Format format) {
  const auto& problem = csp.problem();
  Json map = {{"format", kMapFormat},
              {"version", 1},
              {"network_format", std::string(to_string(format))},
              {"problem", problem.name},
              {"top", network.top}};
  if (!problem.source_file.empty() && std::filesystem::exists(problem.source_file)) {
    map["problem_sha256"] = plan::sha256_of_file(problem.source_file);
  }
  map["discretization"] = {{"base_distance_step", problem.discretization.base_distance_step},
                           {"base_yaw_step", problem.discretization.base_yaw_step},
                           {"grasp_step", problem.discretization.grasp_step}};
  Json variables = Json::array();
  for (const auto& variable : network.variables) variables.push_back(variable_entry(csp, variable));
  map["variables"] = std::move(variables);
  return map.dump(1) + "\n";
}

ValueMap read_value_map(const std::string& text, const std::string& file) {
  Json map;
  try {
    map = Json::parse(text);
  } catch (const Json::exception& e) {
    throw InputError({file, 0, 0}, std::string("the value map is not JSON: ") + e.what());
  }
  if (!map.is_object() || map.value("format", "") != kMapFormat) {
    throw InputError({file, 0, 0},
                     "not a value map (no \"format\": \"tenon value map\"); give the --map file "
                     "that tenon export wrote");
  }
  ValueMap result;
  result.problem_name = field<std::string>(map, "problem", file);
  result.problem_sha256 = map.value("problem_sha256", "");
  const Json discretization = field<Json>(map, "discretization", file);
  result.discretization.base_distance_step =
      field<double>(discretization, "base_distance_step", file);
  result.discretization.base_yaw_step = field<double>(discretization, "base_yaw_step", file);
  result.discretization.grasp_step = field<double>(discretization, "grasp_step", file);
  for (const Json& variable : field<Json>(map, "variables", file)) {
    result.domain_sizes.push_back(field<std::size_t>(variable, "domain_size", file));
    if (field<std::string>(variable, "kind", file) == "configuration") {
      ++result.configuration_variables;
    }
  }
  return result;
}

namespace {

// The configuration variables' values of a solution, after checking that the map fits the
// rebuilt domains.
csp::Assignment configurations_of(const planners::GraspCsp& csp, const ValueMap& map,
                                  const std::vector<std::size_t>& solution,
                                  const std::string& solution_file) {
  const auto& domains = csp.domains();
  if (map.configuration_variables != domains.variables.size() ||
      map.domain_sizes.size() != domains.variables.size() + csp.slots().size()) {
    throw InputError({solution_file, 0, 0}, "the value map has " +
                                                std::to_string(map.configuration_variables) +
                                                " configuration variables, the problem " +
                                                std::to_string(domains.variables.size()) +
                                                "; export again from this problem file");
  }
  csp::Assignment assignment(domains.variables.size());
  for (const auto& variable : domains.variables) {
    if (map.domain_sizes[variable.id.index()] != variable.values.size()) {
      throw InputError({solution_file, 0, 0},
                       "variable " + variable.name + " has " +
                           std::to_string(variable.values.size()) + " values, the map " +
                           std::to_string(map.domain_sizes[variable.id.index()]) +
                           "; the domains changed since the export: export again");
    }
    assignment.assign(variable.id, ValueId(solution.at(variable.id.index())));
  }
  return assignment;
}

}  // namespace

plan::PlanDocument plan_from_solution(const planners::GraspCsp& csp, const ValueMap& map,
                                      const std::vector<std::size_t>& solution,
                                      const std::string& solution_file) {
  csp::Assignment assignment = configurations_of(csp, map, solution, solution_file);
  planners::PlannerResult result;
  result.status = planners::PlannerResult::Status::kPlanFound;
  result.potential_transfers = csp.potential_transfers();
  result.transfers = csp.transfer_count(assignment);
  result.regrasps = result.potential_transfers - result.transfers;
  result.transfer_via = csp.transfers(assignment);
  result.stopped_by = StopReason::kCompleted;  // toulbar2 wrote the solution at its end
  result.best = std::move(assignment);
  const auto& d = map.discretization;
  return planners::make_plan_document(csp, result, "toulbar2", 0,
                                      {{"base_distance_step", std::to_string(d.base_distance_step)},
                                       {"base_yaw_step", std::to_string(d.base_yaw_step)},
                                       {"grasp_step", std::to_string(d.grasp_step)}});
}

}  // namespace tenon::exchange
