#pragma once

#include <cstdint>
#include <string>
#include <vector>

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

// A cost function in extension: `default_cost` for every tuple not listed.
struct CostFunction {
  std::vector<std::size_t> scope;  // network variable indices
  Cost default_cost = 0;
  std::vector<std::vector<std::size_t>> tuples;  // value indices, one per scope variable
  std::vector<Cost> costs;                       // of each tuple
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

// Asks the collision query for every pair of values of every two variables of an operation. The
// domains must be complete and every domain non-empty (throws Error otherwise).
CostNetwork build_cost_network(planners::GraspCsp& csp);

}  // namespace tenon::exchange
