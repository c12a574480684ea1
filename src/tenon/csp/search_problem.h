#pragma once

// Shared by the solvers; not part of the public interface.

#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <span>
#include <vector>

#include "tenon/core/stop.h"
#include "tenon/csp/search.h"

namespace tenon::csp::detail {

// A constraint seen from one of its free ends; exactly one of hard and soft is valid.
struct Arc {
  VariableId other;
  HardConstraintId hard;
  SoftConstraintId soft;
};

// The part of a model one solver call works on: the free variables and, for each of them, the
// arcs to present variables (free, or fixed with a given value).
struct SearchProblem {
  const Model* model = nullptr;
  std::vector<VariableId> free;
  std::vector<char> is_free;           // per model variable
  Assignment given;                    // resized to the model; fixed variables hold their values
  std::vector<std::vector<Arc>> arcs;  // per model variable; empty for non-free ones
  std::vector<SoftConstraintId> imposed;
  // Per model variable: whether a label restriction applies, and the values it allows.
  std::vector<std::vector<ValueId>> allowed;
  std::vector<char> restricted;

  [[nodiscard]] bool present(VariableId x) const {
    return is_free[x.index()] != 0 || given.assigned(x);
  }
};

// Validates the spec (throws Error on misuse) and builds the problem.
SearchProblem make_search_problem(const Model& model, const SearchSpec& spec);

// Polls a stop condition once every kInterval ticks, so hot loops can tick on every unit of work.
class StopPoller {
 public:
  static constexpr std::uint32_t kInterval = 64;

  explicit StopPoller(const StopConditionPtr& stop) : stop_(stop.get()) {}
  bool tick() {
    if (++ticks_ < kInterval) return false;
    ticks_ = 0;
    return poll();
  }
  bool poll() {
    if (stop_ != nullptr && reason_ == StopReason::kNone) reason_ = stop_->check();
    return reason_ != StopReason::kNone;
  }
  [[nodiscard]] StopReason reason() const { return reason_; }

 private:
  const StopCondition* stop_;
  std::uint32_t ticks_ = 0;
  StopReason reason_ = StopReason::kNone;
};

// Whether the constraints between fixed variables hold; counts the oracle calls.
bool fixed_part_consistent(const SearchProblem& problem, SearchStats& stats);

// Disjoint sets over 0, ..., n-1 (path halving, no ranks: the solvers' sets are small).
class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), std::size_t{0});
  }
  std::size_t root(std::size_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void join(std::size_t a, std::size_t b) { parent_[root(a)] = root(b); }

 private:
  std::vector<std::size_t> parent_;
};

// The free variables grouped by the arcs between free variables that `joins` accepts: groups in
// increasing order of their smallest id, each in increasing id order.
struct FreeGroups {
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<std::vector<VariableId>> members;
  std::vector<std::size_t> group_of;  // per model variable; kNone when not free
};
FreeGroups group_free(const SearchProblem& problem, const std::function<bool(const Arc&)>& joins);

// The classes of free variables that imposed constraints make share one label, with the labels a
// class can still take: those every member has (among the values a restriction allows, if one
// applies) and that every fixed neighbour tied to a member by an imposed constraint holds. An
// empty class proves the spec unsolvable; this is arc consistency on the imposed equalities.
struct LabelClasses {
  FreeGroups classes;
  std::vector<std::vector<std::int64_t>> labels;  // per class, sorted
  std::vector<char> pinned;                       // per class: a fixed neighbour holds its label
};
LabelClasses label_classes(const SearchProblem& problem);

// The labels in both sorted lists, sorted.
std::vector<std::int64_t> common_labels(std::span<const std::int64_t> a,
                                        std::span<const std::int64_t> b);

SearchOutcome make_outcome(SearchStatus status, StopReason reason, Assignment assignment,
                           const SearchStats& stats);

}  // namespace tenon::csp::detail
