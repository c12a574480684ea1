#include "tenon/csp/model.h"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "tenon/core/error.h"

namespace tenon::csp {

VariableId Model::add_variable(std::size_t domain_size) {
  return add_variable(std::vector<std::int64_t>(domain_size, 0));
}

VariableId Model::add_variable(std::vector<std::int64_t> labels) {
  const VariableId id(num_variables());
  LabelIndex index;
  std::vector<std::size_t> order(labels.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return labels[a] < labels[b]; });
  index.sorted_labels.reserve(order.size());
  index.values.reserve(order.size());
  for (std::size_t v : order) {
    index.sorted_labels.push_back(labels[v]);
    index.values.emplace_back(v);
    if (index.distinct.empty() || index.distinct.back() != labels[v])
      index.distinct.push_back(labels[v]);
  }
  domain_sizes_.push_back(labels.size());
  labels_.push_back(std::move(labels));
  label_index_.push_back(std::move(index));
  neighbours_.emplace_back();
  soft_of_.emplace_back();
  return id;
}

void Model::check_variable(VariableId x, const char* what) const {
  if (!x.valid() || x.index() >= num_variables()) {
    std::ostringstream message;
    message << what << ": expected a variable id in [0, " << num_variables() << "); got " << x;
    throw Error(message.str());
  }
}

HardConstraintId Model::add_hard_constraint(VariableId x, VariableId y,
                                            std::shared_ptr<ConflictOracle> oracle) {
  check_variable(x, "hard constraint");
  check_variable(y, "hard constraint");
  if (x == y) throw Error("hard constraint: expected two distinct variables; got a self-loop");
  if (!oracle) throw Error("hard constraint: expected an oracle; got null");
  for (const Neighbour& n : neighbours_[x.index()]) {
    if (n.variable == y) {
      std::ostringstream message;
      message << "hard constraint: expected at most one per pair; variables " << x << " and " << y
              << " already have constraint " << n.constraint;
      throw Error(message.str());
    }
  }
  const HardConstraintId id(hard_.size());
  hard_.push_back({x, y, std::move(oracle)});
  neighbours_[x.index()].push_back({y, id});
  neighbours_[y.index()].push_back({x, id});
  return id;
}

SoftConstraintId Model::add_soft_constraint(VariableId x, VariableId y) {
  check_variable(x, "soft constraint");
  check_variable(y, "soft constraint");
  if (x == y) throw Error("soft constraint: expected two distinct variables; got a self-loop");
  const SoftConstraintId id(soft_.size());
  soft_.push_back({x, y});
  soft_of_[x.index()].push_back(id);
  soft_of_[y.index()].push_back(id);
  return id;
}

std::size_t Model::domain_size(VariableId x) const {
  return domain_sizes_.at(x.index());
}

std::int64_t Model::label(VariableId x, ValueId v) const {
  return labels_.at(x.index()).at(v.index());
}

std::span<const std::int64_t> Model::labels(VariableId x) const {
  return labels_.at(x.index());
}

std::span<const ValueId> Model::values_with_label(VariableId x, std::int64_t label) const {
  const LabelIndex& index = label_index_.at(x.index());
  const auto [low, high] =
      std::equal_range(index.sorted_labels.begin(), index.sorted_labels.end(), label);
  const auto first = static_cast<std::size_t>(low - index.sorted_labels.begin());
  const auto count = static_cast<std::size_t>(high - low);
  return std::span<const ValueId>(index.values).subspan(first, count);
}

std::span<const std::int64_t> Model::distinct_labels(VariableId x) const {
  return label_index_.at(x.index()).distinct;
}

const HardConstraint& Model::hard_constraint(HardConstraintId c) const {
  return hard_.at(c.index());
}

const SoftConstraint& Model::soft_constraint(SoftConstraintId c) const {
  return soft_.at(c.index());
}

std::span<const Neighbour> Model::neighbours(VariableId x) const {
  return neighbours_.at(x.index());
}

std::span<const SoftConstraintId> Model::soft_constraints_of(VariableId x) const {
  return soft_of_.at(x.index());
}

bool Model::consistent(HardConstraintId c, VariableId x, ValueId u, ValueId v) const {
  const HardConstraint& constraint = hard_[c.index()];
  if (x == constraint.first) return constraint.oracle->consistent(x, u, constraint.second, v);
  return constraint.oracle->consistent(constraint.first, v, x, u);
}

bool Model::labels_match(SoftConstraintId c, VariableId x, ValueId u, ValueId v) const {
  const VariableId y = other_end(c, x);
  return labels_[x.index()][u.index()] == labels_[y.index()][v.index()];
}

VariableId Model::other_end(HardConstraintId c, VariableId x) const {
  const HardConstraint& constraint = hard_[c.index()];
  return x == constraint.first ? constraint.second : constraint.first;
}

VariableId Model::other_end(SoftConstraintId c, VariableId x) const {
  const SoftConstraint& constraint = soft_[c.index()];
  return x == constraint.first ? constraint.second : constraint.first;
}

}  // namespace tenon::csp
