#include "tenon/planners/grasp_csp.h"

#include <algorithm>

#include "tenon/csp/assignment.h"

namespace tenon::planners {
namespace {

// Hard collision constraints ask the shared, memoized robot-robot query.
class RobotCollisionOracle final : public csp::ConflictOracle {
 public:
  explicit RobotCollisionOracle(std::shared_ptr<domain::RobotCollisionQuery> query)
      : query_(std::move(query)) {}
  bool consistent(VariableId x, ValueId u, VariableId y, ValueId v) override {
    return !query_->collide(x, u, y, v);
  }

 private:
  std::shared_ptr<domain::RobotCollisionQuery> query_;
};

}  // namespace

std::int64_t GraspCsp::grasp_label(const scene::GraspIdentity& identity) {
  // The arm (fixed-base robots only) above the part; -1, every mobile robot, leaves the label as
  // it was before arms existed.
  const auto arm = static_cast<std::int64_t>(identity.arm + 1);
  return (arm << 48) + (static_cast<std::int64_t>(identity.part.value()) << 32) +
         static_cast<std::uint32_t>(identity.grasp.value());
}

GraspCsp::GraspCsp(const scene::Problem& problem, const domain::Domains& domains)
    : problem_(problem),
      domains_(domains),
      query_(std::make_shared<domain::RobotCollisionQuery>(domains, *problem.team.model)) {
  for (const auto& variable : domains.variables) {
    std::vector<std::int64_t> labels;
    labels.reserve(variable.values.size());
    for (const auto& value : variable.values) labels.push_back(grasp_label(value.identity()));
    const VariableId id = model_.add_variable(std::move(labels));
    if (id != variable.id) throw Error("grasp CSP: variable ids out of step with the domains");
  }
  auto oracle = std::make_shared<RobotCollisionOracle>(query_);
  for (const auto& variables : domains.of_operation) {
    for (std::size_t i = 0; i < variables.size(); ++i) {
      for (std::size_t j = i + 1; j < variables.size(); ++j) {
        model_.add_hard_constraint(variables[i], variables[j], oracle);
      }
    }
  }
  for (const auto& pair : problem.sequential_pairs) {
    TransferSlot slot;
    slot.pair = pair;
    slot.consumer_variable = domains.variable_of(pair.consumer, pair.consumer_input);
    const auto& producer_variables = domains.of_operation.at(pair.producer.index());
    for (std::size_t a = 0; a < producer_variables.size(); ++a) {
      TransferCandidate candidate;
      candidate.producer_input = InputIndex(a);
      candidate.producer_variable = producer_variables[a];
      candidate.constraint =
          model_.add_soft_constraint(producer_variables[a], slot.consumer_variable);
      slot.candidates.push_back(candidate);
    }
    slots_.push_back(std::move(slot));
  }
}

TransferVia GraspCsp::transfers(const csp::Assignment& assignment) const {
  TransferVia result(slots_.size());
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    for (std::size_t c = 0; c < slots_[s].candidates.size(); ++c) {
      if (csp::soft_satisfied(model_, assignment, slots_[s].candidates[c].constraint)) {
        result[s] = CandidateIndex(c);
        break;
      }
    }
  }
  return result;
}

double GraspCsp::regrasp_cost(const csp::Assignment& assignment) const {
  const TransferVia via = transfers(assignment);
  double cost = 0.0;
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    if (!via[s]) cost += slots_[s].pair.regrasp_cost;
  }
  return cost;
}

bool GraspCsp::uniform_costs() const {
  return std::all_of(slots_.begin(), slots_.end(), [&](const TransferSlot& slot) {
    return slot.pair.regrasp_cost == slots_.front().pair.regrasp_cost;
  });
}

int GraspCsp::transfer_count(const csp::Assignment& assignment) const {
  int count = 0;
  for (const auto& via : transfers(assignment)) count += via.has_value();
  return count;
}

}  // namespace tenon::planners
