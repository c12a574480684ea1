#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tenon/core/stop.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/scene/problem.h"

namespace tenon::exchange {

// Costs are whole numbers; a tuple of cost `top` or more is forbidden.
using Cost = std::int64_t;

// One value of a transfer variable: a regrasp, or the transfer through one candidate (an input
// of the producer) with one grasp identity that the consumer's variable then has as well.
struct TransferValue {
  bool regrasp = true;
  CandidateIndex candidate{};
  scene::GraspIdentity grasp{};
};

// A variable of the cost network: one per grasp-CSP variable (its values are the domain's
// configurations, in order), then one per sequential pair (its values TransferValue's).
struct NetworkVariable {
  std::string name;  // x<i> or t<s>: plain names that every format accepts
  std::size_t domain_size = 0;
  bool is_transfer = false;
  VariableId variable{};  // the grasp-CSP variable, when not a transfer
  SlotIndex slot{};       // the sequential pair, when a transfer
  std::vector<TransferValue> transfer_values{};
};

// A cost function in extension: `default_cost` for every tuple not listed. The listed tuples are
// kept flat, a value index per scope variable each, 4 bytes a value: an export lists up to tens
// of millions of pairs, and a vector per tuple took 56 bytes each.
struct CostFunction {
  std::vector<std::size_t> scope;  // network variable indices
  Cost default_cost = 0;
  std::vector<std::uint32_t> values;  // tuple k: values[k * arity() ...], one per scope variable
  std::vector<Cost> costs;            // of each tuple

  [[nodiscard]] std::size_t arity() const { return scope.size(); }
  [[nodiscard]] std::size_t tuple_count() const { return costs.size(); }
  [[nodiscard]] std::span<const std::uint32_t> tuple(std::size_t k) const {
    return std::span<const std::uint32_t>(values).subspan(k * arity(), arity());
  }
  // A value index must be below 2^32 (domains are far smaller; throws Error otherwise).
  void add(std::initializer_list<std::size_t> tuple, Cost cost);
};

// The whole coupled discrete problem as a cost function network (a weighted CSP): for every two
// variables of an operation, the configuration pairs the collision query forbids; for every
// sequential pair, a transfer variable whose value is a regrasp (at the pair's regrasp cost) or a
// transfer, tied by hard binary functions to the consumer's variable and to the candidate's
// variable (both must hold the grasp of the transfer). Its optimum is the fewest regrasps (the
// least total regrasp cost) of a collision-free plan at the domains' discretization.
struct CostNetwork {
  std::string name;
  std::vector<NetworkVariable> variables;
  std::vector<CostFunction> functions;
  Cost top = 1;  // one more than every regrasp together

  [[nodiscard]] std::size_t max_domain_size() const;
  [[nodiscard]] std::size_t tuple_count() const;
};

// What a regrasp between the two operations of a sequential pair costs: 1, for now, the unit of
// the paper's count. The one place to change when pairs get their own costs.
Cost regrasp_cost(const scene::Problem& problem, const scene::SequentialPair& pair);

// The configuration pairs build_cost_network asks the collision query about: for every two
// variables of an operation, the product of their domain sizes.
struct PairCount {
  std::uint64_t total = 0;
  std::uint64_t largest_operation = 0;  // of one operation
  OperationId operation_with_most{};
};
PairCount configuration_pairs(const domain::Domains& domains);

// Told after each value's row of a pair of variables: the configuration pairs checked so far and
// all of them (configuration_pairs().total). Called from the building thread.
using PairProgress = std::function<void(std::uint64_t checked, std::uint64_t total)>;

// Asks the collision query for every pair of values of every two variables of an operation. The
// domains must be complete and every domain non-empty (throws Error otherwise). `stop` (may be
// null) is asked after each value's row; nothing is returned when it ended the checks, so that no
// part of a network can be written as if it were the whole.
std::optional<CostNetwork> build_cost_network(planners::GraspCsp& csp,
                                              const PairProgress& progress = {},
                                              const StopConditionPtr& stop = nullptr);

}  // namespace tenon::exchange
