#include "tenon/csp/assignment.h"

#include <algorithm>
#include <sstream>

#include "tenon/core/error.h"

namespace tenon::csp {

std::size_t Assignment::num_assigned() const {
  return static_cast<std::size_t>(
      std::count_if(values_.begin(), values_.end(), [](ValueId v) { return v.valid(); }));
}

void check_fits(const Model& model, const Assignment& assignment) {
  if (assignment.size() != model.num_variables()) {
    std::ostringstream message;
    message << "assignment: expected " << model.num_variables() << " entries; got "
            << assignment.size();
    throw Error(message.str());
  }
  for (std::size_t i = 0; i < assignment.size(); ++i) {
    const VariableId x(i);
    const ValueId v = assignment.value(x);
    if (v.valid() && v.index() >= model.domain_size(x)) {
      std::ostringstream message;
      message << "assignment: expected a value of variable " << x << " in [0, "
              << model.domain_size(x) << "); got " << v;
      throw Error(message.str());
    }
  }
}

Violations check_assignment(const Model& model, const Assignment& assignment,
                            std::span<const SoftConstraintId> imposed) {
  check_fits(model, assignment);
  Violations violations;
  for (std::size_t i = 0; i < model.num_hard_constraints(); ++i) {
    const HardConstraintId c(i);
    const HardConstraint& constraint = model.hard_constraint(c);
    const ValueId u = assignment.value(constraint.first);
    const ValueId v = assignment.value(constraint.second);
    if (u.valid() && v.valid() && !model.consistent(c, constraint.first, u, v)) {
      violations.hard.push_back(c);
    }
  }
  for (SoftConstraintId c : imposed) {
    if (!c.valid() || c.index() >= model.num_soft_constraints()) {
      std::ostringstream message;
      message << "imposed soft constraint: expected an id in [0, " << model.num_soft_constraints()
              << "); got " << c;
      throw Error(message.str());
    }
    const SoftConstraint& constraint = model.soft_constraint(c);
    if (assignment.assigned(constraint.first) && assignment.assigned(constraint.second) &&
        !soft_satisfied(model, assignment, c)) {
      violations.imposed_soft.push_back(c);
    }
  }
  return violations;
}

bool soft_satisfied(const Model& model, const Assignment& assignment, SoftConstraintId c) {
  const SoftConstraint& constraint = model.soft_constraint(c);
  const ValueId u = assignment.value(constraint.first);
  const ValueId v = assignment.value(constraint.second);
  return u.valid() && v.valid() && model.labels_match(c, constraint.first, u, v);
}

std::vector<SoftConstraintId> unsatisfied_soft_constraints(const Model& model,
                                                           const Assignment& assignment) {
  std::vector<SoftConstraintId> unsatisfied;
  for (std::size_t i = 0; i < model.num_soft_constraints(); ++i) {
    const SoftConstraintId c(i);
    if (!soft_satisfied(model, assignment, c)) unsatisfied.push_back(c);
  }
  return unsatisfied;
}

}  // namespace tenon::csp
