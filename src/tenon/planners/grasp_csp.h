#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "tenon/csp/assignment.h"
#include "tenon/csp/model.h"
#include "tenon/domain/domain.h"
#include "tenon/domain/robot_collision.h"
#include "tenon/scene/problem.h"

namespace tenon::planners {

// One candidate transfer constraint t(o x_a, o' x_aout): keep the grasp on input a of o.
struct TransferCandidate {
  csp::SoftConstraintId constraint;
  InputIndex producer_input;     // a, an input of o
  VariableId producer_variable;  // o x_a
};

// A pair of sequential operations (o produces what o' consumes) and its candidate transfers, of
// which at most one needs to hold to avoid a regrasp.
struct TransferSlot {
  scene::SequentialPair pair;
  VariableId consumer_variable;  // o' x_aout
  std::vector<TransferCandidate> candidates;

  [[nodiscard]] const TransferCandidate& candidate(CandidateIndex c) const {
    return candidates.at(c.index());
  }
};

// Per slot, the candidate transfer that holds, or none: a regrasp.
using TransferVia = std::vector<std::optional<CandidateIndex>>;

// The grasp-planning CSP of Section III as a model on the generic CSP core: a variable per
// (operation, input) with the domain's values; a hard collision constraint between every two
// variables of one operation, answered by the robot-robot collision query; and for every pair of
// sequential operations one soft transfer constraint per input of the producer. A value's label
// is its grasp identity (part, grasp index), so a soft constraint holds when both configurations
// grasp the same part with the same gripper pose on it.
//
// Variable ids are the domains' variable ids. Not thread-safe (the collision query memoizes).
class GraspCsp {
 public:
  GraspCsp(const scene::Problem& problem, const domain::Domains& domains);

  [[nodiscard]] const scene::Problem& problem() const { return problem_; }
  [[nodiscard]] const domain::Domains& domains() const { return domains_; }
  [[nodiscard]] const csp::Model& model() const { return model_; }
  [[nodiscard]] const std::vector<TransferSlot>& slots() const { return slots_; }
  [[nodiscard]] const TransferSlot& slot(SlotIndex s) const { return slots_.at(s.index()); }
  [[nodiscard]] int potential_transfers() const { return static_cast<int>(slots_.size()); }
  [[nodiscard]] const std::vector<VariableId>& operation_variables(OperationId o) const {
    return domains_.of_operation.at(o.index());
  }
  [[nodiscard]] domain::RobotCollisionQuery& collision_query() { return *query_; }

  // For each slot, the first candidate that holds in the assignment, or none.
  [[nodiscard]] TransferVia transfers(const csp::Assignment& assignment) const;
  [[nodiscard]] int transfer_count(const csp::Assignment& assignment) const;
  [[nodiscard]] int regrasps(const csp::Assignment& assignment) const {
    return potential_transfers() - transfer_count(assignment);
  }
  // What a regrasp in the slot's pair costs (its sequential pair's regrasp_cost).
  [[nodiscard]] double regrasp_cost(SlotIndex s) const { return slot(s).pair.regrasp_cost; }
  // The sum of the regrasp costs of the slots whose transfer does not hold: what planners
  // minimize. With every cost 1 it is the number of regrasps.
  [[nodiscard]] double regrasp_cost(const csp::Assignment& assignment) const;
  // Whether every pair's regrasp costs the same: then fewer regrasps is cheaper.
  [[nodiscard]] bool uniform_costs() const;

  static std::int64_t grasp_label(const scene::GraspIdentity& identity);

 private:
  const scene::Problem& problem_;
  const domain::Domains& domains_;
  std::shared_ptr<domain::RobotCollisionQuery> query_;
  csp::Model model_;
  std::vector<TransferSlot> slots_;
};

}  // namespace tenon::planners
