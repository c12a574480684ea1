#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/csp/assignment.h"
#include "tenon/csp/model.h"

namespace tenon::csp {
namespace {

std::shared_ptr<ConflictOracle> values_differ() {
  return std::make_shared<FunctionOracle>(
      [](VariableId, ValueId u, VariableId, ValueId v) { return u != v; });
}

TEST(Model, VariablesCarryDomainsAndLabelIndex) {
  Model model;
  const VariableId a = model.add_variable(3);
  const VariableId b = model.add_variable(std::vector<std::int64_t>{7, 2, 7, 5, 2});
  EXPECT_EQ(model.num_variables(), 2u);
  EXPECT_EQ(model.domain_size(a), 3u);
  EXPECT_EQ(model.domain_size(b), 5u);
  EXPECT_EQ(model.label(a, ValueId(2)), 0);
  EXPECT_EQ(model.label(b, ValueId(3)), 5);
  const auto sevens = model.values_with_label(b, 7);
  ASSERT_EQ(sevens.size(), 2u);
  EXPECT_EQ(sevens[0], ValueId(0));
  EXPECT_EQ(sevens[1], ValueId(2));
  EXPECT_TRUE(model.values_with_label(b, 3).empty());
  EXPECT_EQ(model.values_with_label(a, 0).size(), 3u);
}

TEST(Model, ConstraintGraphListsNeighboursBothWays) {
  Model model;
  const VariableId a = model.add_variable(2);
  const VariableId b = model.add_variable(2);
  const VariableId c = model.add_variable(2);
  const HardConstraintId ab = model.add_hard_constraint(a, b, values_differ());
  const HardConstraintId cb = model.add_hard_constraint(c, b, values_differ());
  const SoftConstraintId soft = model.add_soft_constraint(a, c);
  ASSERT_EQ(model.neighbours(b).size(), 2u);
  EXPECT_EQ(model.neighbours(b)[0].variable, a);
  EXPECT_EQ(model.neighbours(b)[0].constraint, ab);
  EXPECT_EQ(model.neighbours(b)[1].variable, c);
  EXPECT_EQ(model.neighbours(b)[1].constraint, cb);
  EXPECT_EQ(model.other_end(cb, b), c);
  EXPECT_EQ(model.other_end(soft, c), a);
  ASSERT_EQ(model.soft_constraints_of(a).size(), 1u);
  EXPECT_TRUE(model.neighbours(a).size() == 1u && model.neighbours(a)[0].variable == b);
}

TEST(Model, OracleIsAlwaysAskedInTheOrderTheConstraintWasAdded) {
  Model model;
  const VariableId a = model.add_variable(3);
  const VariableId b = model.add_variable(4);
  std::vector<std::array<int, 4>> asked;
  const HardConstraintId c = model.add_hard_constraint(
      b, a, std::make_shared<FunctionOracle>([&](VariableId x, ValueId u, VariableId y, ValueId v) {
        asked.push_back({x.value(), u.value(), y.value(), v.value()});
        return u.value() > v.value();
      }));
  EXPECT_TRUE(model.consistent(c, b, ValueId(3), ValueId(1)));
  EXPECT_FALSE(model.consistent(c, a, ValueId(2), ValueId(1)));  // b=1, a=2: 1 > 2 fails
  ASSERT_EQ(asked.size(), 2u);
  EXPECT_EQ(asked[0], (std::array<int, 4>{1, 3, 0, 1}));
  EXPECT_EQ(asked[1], (std::array<int, 4>{1, 1, 0, 2}));
}

TEST(Model, RejectsMalformedConstraints) {
  Model model;
  const VariableId a = model.add_variable(2);
  const VariableId b = model.add_variable(2);
  EXPECT_THROW(model.add_hard_constraint(a, a, values_differ()), Error);
  EXPECT_THROW(model.add_hard_constraint(a, VariableId(5), values_differ()), Error);
  EXPECT_THROW(model.add_hard_constraint(a, VariableId(), values_differ()), Error);
  EXPECT_THROW(model.add_hard_constraint(a, b, nullptr), Error);
  model.add_hard_constraint(a, b, values_differ());
  EXPECT_THROW(model.add_hard_constraint(b, a, values_differ()), Error);
  EXPECT_THROW(model.add_soft_constraint(b, b), Error);
  EXPECT_THROW(model.add_soft_constraint(b, VariableId(2)), Error);
  model.add_soft_constraint(a, b);
  model.add_soft_constraint(b, a);
  EXPECT_EQ(model.num_soft_constraints(), 2u);
}

TEST(Assignment, TracksAssignedValues) {
  Assignment assignment(3);
  EXPECT_EQ(assignment.num_assigned(), 0u);
  EXPECT_FALSE(assignment.assigned(VariableId(1)));
  EXPECT_FALSE(assignment.value(VariableId(1)).valid());
  assignment.assign(VariableId(1), ValueId(4));
  EXPECT_EQ(assignment.value(VariableId(1)), ValueId(4));
  EXPECT_FALSE(assignment.complete());
  assignment.assign(VariableId(0), ValueId(0));
  assignment.assign(VariableId(2), ValueId(0));
  EXPECT_TRUE(assignment.complete());
  assignment.unassign(VariableId(0));
  EXPECT_EQ(assignment.num_assigned(), 2u);
}

TEST(CheckAssignment, ListsBrokenHardAndImposedSoftConstraintsOnly) {
  Model model;
  const VariableId a = model.add_variable(std::vector<std::int64_t>{10, 20});
  const VariableId b = model.add_variable(std::vector<std::int64_t>{20, 10});
  const VariableId c = model.add_variable(std::vector<std::int64_t>{10, 10});
  const HardConstraintId ab = model.add_hard_constraint(a, b, values_differ());
  const HardConstraintId bc = model.add_hard_constraint(b, c, values_differ());
  const SoftConstraintId soft_ab = model.add_soft_constraint(a, b);
  const SoftConstraintId soft_ac = model.add_soft_constraint(a, c);

  Assignment assignment(3);
  assignment.assign(a, ValueId(0));
  assignment.assign(b, ValueId(0));
  // c unassigned: nothing touching it is judged.
  Violations v = check_assignment(model, assignment, std::vector{soft_ab, soft_ac});
  EXPECT_EQ(v.hard, std::vector{ab});
  EXPECT_EQ(v.imposed_soft, std::vector{soft_ab});  // labels 10 and 20

  assignment.assign(c, ValueId(0));
  v = check_assignment(model, assignment, std::vector{soft_ac});
  EXPECT_EQ(v.hard, (std::vector{ab, bc}));
  EXPECT_TRUE(v.imposed_soft.empty());  // 10 == 10
  EXPECT_EQ(unsatisfied_soft_constraints(model, assignment), std::vector{soft_ab});

  assignment.assign(b, ValueId(1));
  assignment.assign(c, ValueId(1));
  v = check_assignment(model, assignment, std::vector{soft_ab, soft_ac});
  EXPECT_EQ(v.hard, std::vector{bc});
  EXPECT_TRUE(v.imposed_soft.empty());
  EXPECT_TRUE(soft_satisfied(model, assignment, soft_ab));
}

TEST(CheckAssignment, RejectsAssignmentsThatDoNotFitTheModel) {
  Model model;
  model.add_variable(2);
  EXPECT_THROW(check_assignment(model, Assignment(2)), Error);
  Assignment out_of_domain(1);
  out_of_domain.assign(VariableId(0), ValueId(2));
  EXPECT_THROW(check_assignment(model, out_of_domain), Error);
  EXPECT_THROW(check_assignment(model, Assignment(1), std::vector{SoftConstraintId(0)}), Error);
}

}  // namespace
}  // namespace tenon::csp
