#include "tenon/exchange/cost_network.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "tenon/core/error.h"
#include "tenon/core/text.h"

namespace tenon::exchange {
namespace {

// A hard binary function from which pairs are allowed (row-major over the two domains), written
// the shorter way: the forbidden pairs at a default of 0, or the allowed ones at a default of top.
CostFunction hard_binary(std::size_t first, std::size_t second, std::size_t columns,
                         const std::vector<bool>& allowed, Cost top) {
  const auto allowed_count =
      static_cast<std::size_t>(std::count(allowed.begin(), allowed.end(), true));
  const bool list_allowed = allowed_count < allowed.size() - allowed_count;
  CostFunction function{
      .scope = {first, second}, .default_cost = list_allowed ? top : 0, .values = {}, .costs = {}};
  const std::size_t listed = list_allowed ? allowed_count : allowed.size() - allowed_count;
  function.values.reserve(2 * listed);
  function.costs.reserve(listed);
  for (std::size_t cell = 0; cell < allowed.size(); ++cell) {
    if (allowed[cell] != list_allowed) continue;
    function.add({cell / columns, cell % columns}, list_allowed ? 0 : top);
  }
  return function;
}

std::vector<scene::GraspIdentity> identities(const domain::Variable& variable) {
  std::vector<scene::GraspIdentity> result;
  result.reserve(variable.values.size());
  for (const auto& value : variable.values) result.push_back(value.identity());
  return result;
}

// A network variable's name, a letter and an index. Built in place: GCC 12 warns falsely
// (-Wrestrict) on "x" + std::to_string(i).
std::string variable_name(char letter, std::size_t index) {
  std::string name = std::to_string(index);
  name.insert(name.begin(), letter);
  return name;
}

// The transfer variable of a slot: regrasp first, then each candidate with each grasp identity
// that both its variable's and the consumer's domains contain, in order.
NetworkVariable transfer_variable(const planners::GraspCsp& csp, SlotIndex s) {
  const auto& slot = csp.slot(s);
  const auto consumer = identities(csp.domains().variable(slot.consumer_variable));
  const std::set<scene::GraspIdentity> consumed(consumer.begin(), consumer.end());
  NetworkVariable variable{.name = variable_name('t', s.index()), .is_transfer = true, .slot = s};
  variable.transfer_values.push_back({});
  for (std::size_t c = 0; c < slot.candidates.size(); ++c) {
    const auto produced = identities(csp.domains().variable(slot.candidates[c].producer_variable));
    for (const auto& grasp : std::set<scene::GraspIdentity>(produced.begin(), produced.end())) {
      if (consumed.contains(grasp)) {
        variable.transfer_values.push_back({false, CandidateIndex(c), grasp});
      }
    }
  }
  variable.domain_size = variable.transfer_values.size();
  return variable;
}

// Which (transfer value, configuration) pairs agree: a regrasp with any configuration, a transfer
// with those of its grasp; `candidate` empty for the consumer, else only that candidate's
// transfers are tied.
std::vector<bool> transfer_agreement(const NetworkVariable& transfer,
                                     const std::vector<scene::GraspIdentity>& values,
                                     std::optional<CandidateIndex> candidate) {
  std::vector<bool> allowed(transfer.domain_size * values.size());
  for (std::size_t t = 0; t < transfer.domain_size; ++t) {
    const auto& value = transfer.transfer_values[t];
    const bool tied = !value.regrasp && (!candidate || value.candidate == *candidate);
    for (std::size_t u = 0; u < values.size(); ++u) {
      allowed[t * values.size() + u] = !tied || values[u] == value.grasp;
    }
  }
  return allowed;
}

// False when `stop` ended the checks before the last pair.
bool add_collision_functions(planners::GraspCsp& csp, CostNetwork& network,
                             const PairProgress& progress, const StopConditionPtr& stop) {
  auto& query = csp.collision_query();
  const std::uint64_t total = configuration_pairs(csp.domains()).total;
  std::uint64_t checked = 0;
  for (const auto& variables : csp.domains().of_operation) {
    for (std::size_t i = 0; i < variables.size(); ++i) {
      for (std::size_t j = i + 1; j < variables.size(); ++j) {
        const VariableId x = std::min(variables[i], variables[j]);
        const VariableId y = std::max(variables[i], variables[j]);
        const std::size_t rows = csp.domains().variable(x).values.size();
        const std::size_t columns = csp.domains().variable(y).values.size();
        std::vector<bool> allowed(rows * columns, true);
        // Each value posed once per pair of variables, and only when some box overlaps: asking
        // collide_uncached pair by pair posed both robots for every pair past the broad phase.
        std::vector<robot::WorldBodies> posed_y(columns);
        std::vector<char> is_posed_y(columns, 0);
        robot::WorldBodies posed_u;
        for (std::size_t u = 0; u < rows; ++u) {
          bool is_posed_u = false;
          for (std::size_t v = 0; v < columns; ++v) {
            if (!query.robots_overlap(x, ValueId(u), y, ValueId(v))) continue;
            if (!is_posed_u) {
              query.pose_uncached(x, ValueId(u), posed_u);
              is_posed_u = true;
            }
            if (is_posed_y[v] == 0) {
              query.pose_uncached(y, ValueId(v), posed_y[v]);
              is_posed_y[v] = 1;
            }
            allowed[u * columns + v] = !query.bodies_collide(posed_u, posed_y[v]);
          }
          checked += columns;
          if (progress) progress(checked, total);
          if (stop && stop->should_stop()) return false;
        }
        network.functions.push_back(
            hard_binary(x.index(), y.index(), columns, allowed, network.top));
      }
    }
  }
  return true;
}

void add_transfer_functions(const planners::GraspCsp& csp, CostNetwork& network) {
  for (std::size_t s = 0; s < csp.slots().size(); ++s) {
    const auto& slot = csp.slot(SlotIndex(s));
    const std::size_t t = csp.domains().variables.size() + s;
    const NetworkVariable& transfer = network.variables[t];
    CostFunction regrasp{.scope = {t}, .default_cost = 0, .values = {}, .costs = {}};
    regrasp.add({0}, regrasp_cost(csp.problem(), slot.pair));
    network.functions.push_back(std::move(regrasp));
    const auto consumer = identities(csp.domains().variable(slot.consumer_variable));
    network.functions.push_back(hard_binary(t, slot.consumer_variable.index(), consumer.size(),
                                            transfer_agreement(transfer, consumer, std::nullopt),
                                            network.top));
    for (std::size_t c = 0; c < slot.candidates.size(); ++c) {
      const VariableId producer = slot.candidates[c].producer_variable;
      const auto produced = identities(csp.domains().variable(producer));
      network.functions.push_back(
          hard_binary(t, producer.index(), produced.size(),
                      transfer_agreement(transfer, produced, CandidateIndex(c)), network.top));
    }
  }
}

}  // namespace

std::size_t CostNetwork::max_domain_size() const {
  std::size_t largest = 0;
  for (const auto& variable : variables) largest = std::max(largest, variable.domain_size);
  return largest;
}

std::size_t CostNetwork::tuple_count() const {
  std::size_t count = 0;
  for (const auto& function : functions) count += function.tuple_count();
  return count;
}

void CostFunction::add(std::initializer_list<std::size_t> tuple, Cost cost) {
  if (tuple.size() != arity())
    throw Error("a tuple of " + std::to_string(tuple.size()) +
                " values for a cost function of arity " + std::to_string(arity()));
  for (const std::size_t value : tuple) {
    if (value > std::numeric_limits<std::uint32_t>::max()) {
      throw Error("value index " + std::to_string(value) +
                  " is past what a cost network holds (2^32 values per variable)");
    }
    values.push_back(static_cast<std::uint32_t>(value));
  }
  costs.push_back(cost);
}

PairCount configuration_pairs(const domain::Domains& domains) {
  PairCount count;
  for (std::size_t o = 0; o < domains.of_operation.size(); ++o) {
    const auto& variables = domains.of_operation[o];
    std::uint64_t pairs = 0;
    for (std::size_t i = 0; i < variables.size(); ++i) {
      for (std::size_t j = i + 1; j < variables.size(); ++j) {
        pairs += static_cast<std::uint64_t>(domains.variable(variables[i]).values.size()) *
                 domains.variable(variables[j]).values.size();
      }
    }
    count.total += pairs;
    if (pairs > count.largest_operation) {
      count.largest_operation = pairs;
      count.operation_with_most = OperationId(o);
    }
  }
  return count;
}

// toulbar2's costs are whole numbers, so a fractional regrasp cost cannot be written exactly.
Cost regrasp_cost(const scene::Problem& problem, const scene::SequentialPair& pair) {
  const double cost = pair.regrasp_cost;
  if (cost != std::floor(cost) || cost > 1e12) {
    throw Error("the regrasp cost of the pair " + in_quotes(problem.operation(pair.producer).name) +
                    " -> " + in_quotes(problem.operation(pair.consumer).name) + " is " +
                    number_text(cost) +
                    "; toulbar2 takes whole costs, so scale every regrasp_cost of the "
                    "problem to whole numbers before exporting",
                ErrorKind::kInput);
  }
  return static_cast<Cost>(cost);
}

std::optional<CostNetwork> build_cost_network(planners::GraspCsp& csp, const PairProgress& progress,
                                              const StopConditionPtr& stop) {
  const auto& domains = csp.domains();
  if (!domains.complete) throw Error("the domains were not built to the end; nothing to export");
  if (const auto empty = domains.empty_variables(); !empty.empty()) {
    throw Error("variable " + domains.variable(empty.front()).name +
                    " has no collision-free configuration; the problem is infeasible at this "
                    "discretization",
                ErrorKind::kInfeasible);
  }
  CostNetwork network;
  network.name = csp.problem().name;
  for (const auto& variable : domains.variables) {
    network.variables.push_back({.name = variable_name('x', variable.id.index()),
                                 .domain_size = variable.values.size(),
                                 .variable = variable.id});
  }
  for (std::size_t s = 0; s < csp.slots().size(); ++s) {
    network.variables.push_back(transfer_variable(csp, SlotIndex(s)));
    network.top += regrasp_cost(csp.problem(), csp.slot(SlotIndex(s)).pair);
  }
  if (stop && stop->should_stop()) return std::nullopt;
  if (!add_collision_functions(csp, network, progress, stop)) return std::nullopt;
  add_transfer_functions(csp, network);
  return network;
}

}  // namespace tenon::exchange
