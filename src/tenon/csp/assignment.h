#pragma once

#include <span>
#include <vector>

#include "tenon/core/ids.h"
#include "tenon/csp/model.h"

namespace tenon::csp {

// A value (or none) for each variable of a model.
class Assignment {
 public:
  Assignment() = default;
  // All num_variables variables unassigned.
  explicit Assignment(std::size_t num_variables) : values_(num_variables) {}

  [[nodiscard]] std::size_t size() const { return values_.size(); }
  // The value of x; an invalid ValueId when x is unassigned.
  [[nodiscard]] ValueId value(VariableId x) const { return values_.at(x.index()); }
  [[nodiscard]] bool assigned(VariableId x) const { return values_.at(x.index()).valid(); }
  void assign(VariableId x, ValueId v) { values_.at(x.index()) = v; }
  void unassign(VariableId x) { values_.at(x.index()) = ValueId(); }
  [[nodiscard]] std::size_t num_assigned() const;
  [[nodiscard]] bool complete() const { return num_assigned() == size(); }

  friend bool operator==(const Assignment&, const Assignment&) = default;

 private:
  std::vector<ValueId> values_;
};

// The constraints an assignment breaks. A constraint with an unassigned end is not reported: the
// checker judges partial assignments by what they do assign.
struct Violations {
  std::vector<HardConstraintId> hard;
  std::vector<SoftConstraintId> imposed_soft;

  [[nodiscard]] bool none() const { return hard.empty() && imposed_soft.empty(); }
};

// Checks every hard constraint and the imposed soft constraints. Throws Error when the assignment
// does not fit the model (wrong size, value out of a domain).
Violations check_assignment(const Model& model, const Assignment& assignment,
                            std::span<const SoftConstraintId> imposed = {});

// Whether soft constraint c holds: both ends assigned and their labels equal.
bool soft_satisfied(const Model& model, const Assignment& assignment, SoftConstraintId c);

// The soft constraints that do not hold (in the grasp model: the regrasps the plan needs).
std::vector<SoftConstraintId> unsatisfied_soft_constraints(const Model& model,
                                                           const Assignment& assignment);

// Throws Error unless the assignment has one entry per variable and each value lies in its domain.
void check_fits(const Model& model, const Assignment& assignment);

}  // namespace tenon::csp
