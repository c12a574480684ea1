#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "tenon/core/ids.h"

namespace tenon::csp {

using HardConstraintId = TypedId<struct HardConstraintTag>;
using SoftConstraintId = TypedId<struct SoftConstraintTag>;

// Answers one hard binary constraint: may value u of x and value v of y be taken together?
// Implementations may be expensive and are expected to memoize, hence non-const. The model always
// asks in the order the constraint was added (x is its first variable), so a memo needs one key
// order only. Not thread-safe unless an implementation says so.
class ConflictOracle {
 public:
  virtual ~ConflictOracle() = default;
  virtual bool consistent(VariableId x, ValueId u, VariableId y, ValueId v) = 0;
};

// An oracle from a callable, for constraints cheap enough to need no memo (e.g. "differ").
class FunctionOracle final : public ConflictOracle {
 public:
  using Function = std::function<bool(VariableId, ValueId, VariableId, ValueId)>;
  explicit FunctionOracle(Function function) : function_(std::move(function)) {}
  bool consistent(VariableId x, ValueId u, VariableId y, ValueId v) override {
    return function_(x, u, y, v);
  }

 private:
  Function function_;
};

struct HardConstraint {
  VariableId first;
  VariableId second;
  std::shared_ptr<ConflictOracle> oracle;
};

// Holds when the labels of the values of its two variables are equal (in the grasp model: both
// configurations carry the same grasp, so no regrasp is needed between them).
struct SoftConstraint {
  VariableId first;
  VariableId second;
};

// One end of a hard constraint as seen from a variable.
struct Neighbour {
  VariableId variable;
  HardConstraintId constraint;
};

// A finite-domain binary CSP. Each variable's domain is the values 0..domain_size-1 (ValueId), each
// value carries an integer label, hard constraints are answered by oracles and soft constraints
// compare labels. Built once, then read by the solvers. Solving calls the oracles, which memoize:
// solve one model from one thread at a time.
class Model {
 public:
  // A variable whose values all carry label 0.
  VariableId add_variable(std::size_t domain_size);
  // A variable with one value per label; the domain size is labels.size().
  VariableId add_variable(std::vector<std::int64_t> labels);

  // Throws Error for a self-loop, an unknown variable, a null oracle or a second hard constraint
  // on the same pair (combine them in one oracle instead).
  HardConstraintId add_hard_constraint(VariableId x, VariableId y,
                                       std::shared_ptr<ConflictOracle> oracle);
  // Throws Error for a self-loop or an unknown variable. Several soft constraints may join one
  // pair.
  SoftConstraintId add_soft_constraint(VariableId x, VariableId y);

  [[nodiscard]] std::size_t num_variables() const { return domain_sizes_.size(); }
  [[nodiscard]] std::size_t domain_size(VariableId x) const;
  [[nodiscard]] std::int64_t label(VariableId x, ValueId v) const;
  // The labels of all of x's values, by value: for scans over a whole domain.
  [[nodiscard]] std::span<const std::int64_t> labels(VariableId x) const;
  // The values of x with the given label, in increasing order.
  [[nodiscard]] std::span<const ValueId> values_with_label(VariableId x, std::int64_t label) const;
  // The labels of x's values, each once, in increasing order.
  [[nodiscard]] std::span<const std::int64_t> distinct_labels(VariableId x) const;

  [[nodiscard]] std::size_t num_hard_constraints() const { return hard_.size(); }
  [[nodiscard]] const HardConstraint& hard_constraint(HardConstraintId c) const;
  [[nodiscard]] std::size_t num_soft_constraints() const { return soft_.size(); }
  [[nodiscard]] const SoftConstraint& soft_constraint(SoftConstraintId c) const;

  // The constraint graph: variables joined by hard constraints, in the order they were added.
  [[nodiscard]] std::span<const Neighbour> neighbours(VariableId x) const;
  [[nodiscard]] std::span<const SoftConstraintId> soft_constraints_of(VariableId x) const;

  // Asks the oracle of hard constraint c whether value u of x (either end of c) is consistent
  // with value v of the other end.
  [[nodiscard]] bool consistent(HardConstraintId c, VariableId x, ValueId u, ValueId v) const;
  // Whether soft constraint c holds for value u of x (either end) and value v of the other end.
  [[nodiscard]] bool labels_match(SoftConstraintId c, VariableId x, ValueId u, ValueId v) const;
  // The other end of a constraint that touches x.
  [[nodiscard]] VariableId other_end(HardConstraintId c, VariableId x) const;
  [[nodiscard]] VariableId other_end(SoftConstraintId c, VariableId x) const;

 private:
  void check_variable(VariableId x, const char* what) const;

  struct LabelIndex {
    std::vector<std::int64_t> sorted_labels;
    std::vector<ValueId> values;  // parallel to sorted_labels
    std::vector<std::int64_t> distinct;
  };

  std::vector<std::size_t> domain_sizes_;
  std::vector<std::vector<std::int64_t>> labels_;
  std::vector<LabelIndex> label_index_;
  std::vector<HardConstraint> hard_;
  std::vector<SoftConstraint> soft_;
  std::vector<std::vector<Neighbour>> neighbours_;
  std::vector<std::vector<SoftConstraintId>> soft_of_;
};

}  // namespace tenon::csp
