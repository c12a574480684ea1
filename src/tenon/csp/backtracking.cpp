#include "tenon/csp/backtracking.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "tenon/csp/search_problem.h"

namespace tenon::csp {
namespace {

constexpr std::int32_t kNotFree = -1;

// Live values of the free variables as sparse sets: a variable's live values are the first
// live_count entries of its slice of `values`, and `position` finds a value's entry. Removing a
// value swaps it behind the live ones, so undoing a removal only restores live_count: the trail
// holds (variable, old count) pairs and nothing else.
class Domains {
 public:
  void add(std::size_t size) {
    offsets_.push_back(values_.size());
    for (std::size_t v = 0; v < size; ++v) {
      position_.push_back(static_cast<std::int32_t>(v));
      values_.push_back(static_cast<std::int32_t>(v));
    }
    live_.push_back(size);
  }

  [[nodiscard]] std::size_t live_count(std::size_t k) const { return live_[k]; }
  [[nodiscard]] bool live(std::size_t k, std::int32_t value) const {
    return static_cast<std::size_t>(position_[offsets_[k] + static_cast<std::size_t>(value)]) <
           live_[k];
  }
  [[nodiscard]] std::int32_t live_value(std::size_t k, std::size_t i) const {
    return values_[offsets_[k] + i];
  }

  // The caller must trail live_count(k) before the first change at a search level.
  void remove(std::size_t k, std::int32_t value) {
    const std::size_t base = offsets_[k];
    const auto at = static_cast<std::size_t>(position_[base + static_cast<std::size_t>(value)]);
    const std::size_t last = live_[k] - 1;
    swap_entries(base, at, last);
    live_[k] = last;
  }

  // Keeps only the live values among `keep` (distinct values), in time linear in keep.size().
  void keep_only(std::size_t k, std::span<const ValueId> keep) {
    const std::size_t base = offsets_[k];
    std::size_t kept = 0;
    for (ValueId v : keep) {
      const auto at = static_cast<std::size_t>(position_[base + v.index()]);
      if (at >= live_[k]) continue;
      swap_entries(base, at, kept);
      ++kept;
    }
    live_[k] = kept;
  }

  void restore(std::size_t k, std::size_t count) { live_[k] = count; }

 private:
  void swap_entries(std::size_t base, std::size_t a, std::size_t b) {
    const std::int32_t va = values_[base + a];
    const std::int32_t vb = values_[base + b];
    values_[base + a] = vb;
    values_[base + b] = va;
    position_[base + static_cast<std::size_t>(vb)] = static_cast<std::int32_t>(a);
    position_[base + static_cast<std::size_t>(va)] = static_cast<std::int32_t>(b);
  }

  std::vector<std::size_t> offsets_;
  std::vector<std::int32_t> values_;
  std::vector<std::int32_t> position_;
  std::vector<std::size_t> live_;
};

enum class Propagation { kOk, kWipeout, kStopped };

class Backtracker {
 public:
  Backtracker(const Model& model, const SearchSpec& spec, Rng& rng, bool prefer_given)
      : model_(model),
        spec_(spec),
        problem_(detail::make_search_problem(model, spec)),
        poller_(spec.stop) {
    const std::size_t n_free = problem_.free.size();
    dense_.assign(model.num_variables(), kNotFree);
    for (std::size_t k = 0; k < n_free; ++k)
      dense_[problem_.free[k].index()] = static_cast<std::int32_t>(k);
    value_.assign(n_free, -1);
    free_degree_.assign(n_free, 0);
    order_offsets_.reserve(n_free);
    for (std::size_t k = 0; k < n_free; ++k) {
      const VariableId x = problem_.free[k];
      const std::size_t size = model.domain_size(x);
      domains_.add(size);
      std::vector<std::int32_t> order(size);
      std::iota(order.begin(), order.end(), 0);
      if (spec.value_order != ValueOrder::kDomain) rng.shuffle(order);
      if (spec.value_order == ValueOrder::kScored) {
        const auto& score = spec.value_scores->at(x.index());
        std::stable_sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
          return score[static_cast<std::size_t>(a)] < score[static_cast<std::size_t>(b)];
        });
      }
      const ValueId given = problem_.given.value(x);
      if (prefer_given && given.valid()) {
        const auto it = std::find(order.begin(), order.end(), given.value());
        std::rotate(order.begin(), it, it + 1);
      }
      order_offsets_.push_back(order_.size());
      order_.insert(order_.end(), order.begin(), order.end());
      for (const detail::Arc& arc : problem_.arcs[x.index()]) {
        if (dense_[arc.other.index()] != kNotFree) ++free_degree_[k];
        if (spec.label_arc_consistency && arc.soft.valid() &&
            dense_[arc.other.index()] != kNotFree) {
          has_free_label_arcs_ = true;
        }
      }
    }
  }

  SearchOutcome run() {
    if (poller_.poll()) return finish(SearchStatus::kStopped, poller_.reason());
    if (problem_.free.empty()) {
      return finish(detail::fixed_part_consistent(problem_, stats_) ? SearchStatus::kSolved
                                                                    : SearchStatus::kInfeasible);
    }
    if (spec_.node_budget && *spec_.node_budget == 0) {
      return finish(SearchStatus::kStopped, StopReason::kBudget);
    }
    if (!detail::fixed_part_consistent(problem_, stats_)) return finish(SearchStatus::kInfeasible);
    switch (filter_by_fixed()) {
      case Propagation::kStopped:
        return finish(SearchStatus::kStopped, poller_.reason());
      case Propagation::kWipeout:
        return finish(SearchStatus::kInfeasible);
      case Propagation::kOk:
        break;
    }
    if (enforce_label_support(/*trailing=*/false) == Propagation::kWipeout) {
      return finish(SearchStatus::kInfeasible);
    }
    return search();
  }

 private:
  struct Frame {
    std::size_t k;
    std::size_t next;  // index into the variable's value order
    std::size_t trail_mark;
  };

  SearchOutcome search() {
    std::vector<Frame> stack;
    stack.push_back({select(), 0, trail_.size()});
    while (!stack.empty()) {
      Frame& frame = stack.back();
      const std::size_t k = frame.k;
      undo_to(frame.trail_mark);
      if (value_[k] >= 0) {
        value_[k] = -1;
        --assigned_;
      }
      const std::size_t size = model_.domain_size(problem_.free[k]);
      const std::size_t base = order_offsets_[k];
      std::size_t i = frame.next;
      while (i < size && !domains_.live(k, order_[base + i])) ++i;
      if (i == size) {
        stack.pop_back();
        ++stats_.backtracks;
        continue;
      }
      frame.next = i + 1;
      if (spec_.node_budget && stats_.nodes >= *spec_.node_budget) {
        return finish(SearchStatus::kStopped, StopReason::kBudget);
      }
      ++stats_.nodes;
      if (poller_.tick()) return finish(SearchStatus::kStopped, poller_.reason());
      value_[k] = order_[base + i];
      ++assigned_;
      Propagation result = propagate(k);
      if (result == Propagation::kOk) result = enforce_label_support(/*trailing=*/true);
      if (result == Propagation::kStopped) return finish(SearchStatus::kStopped, poller_.reason());
      if (result == Propagation::kWipeout) continue;
      if (assigned_ == problem_.free.size()) return finish(SearchStatus::kSolved);
      const std::size_t next_k = select();
      stack.push_back({next_k, 0, trail_.size()});
    }
    return finish(SearchStatus::kInfeasible);
  }

  // Minimum remaining values; ties: more constraints to free variables, then lower id.
  std::size_t select() const {
    std::size_t best = problem_.free.size();
    for (std::size_t k = 0; k < problem_.free.size(); ++k) {
      if (value_[k] >= 0) continue;
      if (best == problem_.free.size() || better(k, best)) best = k;
    }
    return best;
  }

  bool better(std::size_t a, std::size_t b) const {
    const std::size_t live_a = domains_.live_count(a);
    const std::size_t live_b = domains_.live_count(b);
    if (live_a != live_b) return live_a < live_b;
    if (free_degree_[a] != free_degree_[b]) return free_degree_[a] > free_degree_[b];
    return problem_.free[a] < problem_.free[b];
  }

 public:
  // Root propagation only: true when it proves the spec infeasible.
  bool refuted_at_root() {
    if (!detail::fixed_part_consistent(problem_, stats_)) return true;
    if (filter_by_fixed() == Propagation::kWipeout) return true;
    return enforce_label_support(/*trailing=*/false) == Propagation::kWipeout;
  }

 private:
  // Applies the label restrictions and prunes the free variables by the given values of their
  // fixed neighbours, once, for good.
  Propagation filter_by_fixed() {
    for (std::size_t k = 0; k < problem_.free.size(); ++k) {
      const VariableId x = problem_.free[k];
      if (problem_.restricted[x.index()] != 0) domains_.keep_only(k, problem_.allowed[x.index()]);
      if (domains_.live_count(k) == 0) return Propagation::kWipeout;
      for (const detail::Arc& arc : problem_.arcs[x.index()]) {
        if (dense_[arc.other.index()] != kNotFree || !arc.soft.valid()) continue;
        const std::int64_t label = model_.label(arc.other, problem_.given.value(arc.other));
        domains_.keep_only(k, model_.values_with_label(x, label));
        if (domains_.live_count(k) == 0) return Propagation::kWipeout;
      }
      for (const detail::Arc& arc : problem_.arcs[x.index()]) {
        if (dense_[arc.other.index()] != kNotFree || !arc.hard.valid()) continue;
        const Propagation result = filter(k, arc.hard, problem_.given.value(arc.other));
        if (result != Propagation::kOk) return result;
      }
    }
    return Propagation::kOk;
  }

  // Forward checking after assigning free variable k: label pruning first, since it is free and
  // leaves fewer values for the oracles to judge.
  Propagation propagate(std::size_t k) {
    const VariableId x = problem_.free[k];
    const ValueId u(static_cast<std::size_t>(value_[k]));
    const auto& arcs = problem_.arcs[x.index()];
    for (const detail::Arc& arc : arcs) {
      if (!arc.soft.valid()) continue;
      const std::int32_t j = dense_[arc.other.index()];
      if (j == kNotFree || value_[static_cast<std::size_t>(j)] >= 0) continue;
      const auto jk = static_cast<std::size_t>(j);
      trail(jk);
      domains_.keep_only(jk, model_.values_with_label(arc.other, model_.label(x, u)));
      if (domains_.live_count(jk) == 0) return Propagation::kWipeout;
    }
    for (const detail::Arc& arc : arcs) {
      if (!arc.hard.valid()) continue;
      const std::int32_t j = dense_[arc.other.index()];
      if (j == kNotFree || value_[static_cast<std::size_t>(j)] >= 0) continue;
      const auto jk = static_cast<std::size_t>(j);
      trail(jk);
      const Propagation result = filter(jk, arc.hard, u);
      if (result != Propagation::kOk) return result;
    }
    return Propagation::kOk;
  }

  // Arc consistency on the imposed label equalities between unassigned free variables: a value
  // stays live only while some live value of the other end carries its label. Cheap (no oracle
  // calls), and it proves at once what forward checking would find only after trying every value
  // of one end, e.g. two ends that share no grasp at all.
  Propagation enforce_label_support(bool trailing) {
    if (!has_free_label_arcs_) return Propagation::kOk;
    std::vector<std::int64_t> labels;
    bool changed = true;
    while (changed) {
      changed = false;
      for (std::size_t k = 0; k < problem_.free.size(); ++k) {
        if (value_[k] >= 0) continue;
        const VariableId x = problem_.free[k];
        for (const detail::Arc& arc : problem_.arcs[x.index()]) {
          if (!arc.soft.valid()) continue;
          const std::int32_t j = dense_[arc.other.index()];
          if (j == kNotFree || value_[static_cast<std::size_t>(j)] >= 0) continue;
          const auto jk = static_cast<std::size_t>(j);
          labels.clear();
          for (std::size_t i = 0; i < domains_.live_count(jk); ++i) {
            labels.push_back(model_.label(
                arc.other, ValueId(static_cast<std::size_t>(domains_.live_value(jk, i)))));
          }
          std::sort(labels.begin(), labels.end());
          bool trailed = false;
          for (std::size_t i = domains_.live_count(k); i-- > 0;) {
            const std::int32_t v = domains_.live_value(k, i);
            if (std::binary_search(labels.begin(), labels.end(),
                                   model_.label(x, ValueId(static_cast<std::size_t>(v))))) {
              continue;
            }
            if (trailing && !trailed) {
              trail(k);
              trailed = true;
            }
            domains_.remove(k, v);
            changed = true;
          }
          if (domains_.live_count(k) == 0) return Propagation::kWipeout;
        }
      }
    }
    return Propagation::kOk;
  }

  // Removes the live values of free variable k that constraint c forbids next to value u of its
  // other end.
  Propagation filter(std::size_t k, HardConstraintId c, ValueId u) {
    const VariableId x = problem_.free[k];
    // Backwards, so that removing (swapping with the last live entry) skips nothing.
    for (std::size_t i = domains_.live_count(k); i-- > 0;) {
      const std::int32_t v = domains_.live_value(k, i);
      ++stats_.oracle_checks;
      if (!model_.consistent(c, x, ValueId(static_cast<std::size_t>(v)), u)) domains_.remove(k, v);
      if (poller_.tick()) return Propagation::kStopped;
    }
    return domains_.live_count(k) == 0 ? Propagation::kWipeout : Propagation::kOk;
  }

  void trail(std::size_t k) { trail_.push_back({k, domains_.live_count(k)}); }

  void undo_to(std::size_t mark) {
    while (trail_.size() > mark) {
      domains_.restore(trail_.back().first, trail_.back().second);
      trail_.pop_back();
    }
  }

  SearchOutcome finish(SearchStatus status, StopReason reason = StopReason::kNone) {
    Assignment assignment = problem_.given;
    if (status == SearchStatus::kSolved) {
      for (std::size_t k = 0; k < problem_.free.size(); ++k) {
        assignment.assign(problem_.free[k], ValueId(static_cast<std::size_t>(value_[k])));
      }
    }
    return detail::make_outcome(status, reason, std::move(assignment), stats_);
  }

  const Model& model_;
  const SearchSpec& spec_;
  detail::SearchProblem problem_;
  detail::StopPoller poller_;
  SearchStats stats_;
  std::vector<std::int32_t> dense_;  // model variable -> index among the free ones
  std::vector<std::int32_t> value_;  // per free variable; -1 while unassigned
  std::vector<std::size_t> free_degree_;
  std::vector<std::size_t> order_offsets_;
  std::vector<std::int32_t> order_;
  Domains domains_;
  std::vector<std::pair<std::size_t, std::size_t>> trail_;
  std::size_t assigned_ = 0;
  // Label arc consistency was asked for and an imposed soft constraint joins two free variables.
  bool has_free_label_arcs_ = false;
};

// The free variables split into groups that no hard or imposed constraint joins, each in
// increasing id order, groups ordered by their smallest id.
std::vector<std::vector<VariableId>> independent_groups(const Model& model,
                                                        const SearchSpec& spec) {
  const std::size_t n = model.num_variables();
  detail::UnionFind sets(n);
  std::vector<char> is_free(n, 0);
  for (VariableId x : spec.free) {
    if (x.valid() && x.index() < n) is_free[x.index()] = 1;
  }
  auto join = [&](VariableId a, VariableId b) {
    if (!is_free[a.index()] || !is_free[b.index()]) return;
    sets.join(a.index(), b.index());
  };
  for (VariableId x : spec.free) {
    if (!x.valid() || x.index() >= n) continue;
    for (const Neighbour& neighbour : model.neighbours(x)) join(x, neighbour.variable);
  }
  for (SoftConstraintId c : spec.imposed) {
    if (!c.valid() || c.index() >= model.num_soft_constraints()) continue;
    const SoftConstraint& constraint = model.soft_constraint(c);
    join(constraint.first, constraint.second);
  }
  std::vector<VariableId> sorted = spec.free;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::vector<VariableId>> groups;
  std::vector<std::size_t> group_of(n, std::numeric_limits<std::size_t>::max());
  for (VariableId x : sorted) {
    if (!x.valid() || x.index() >= n) continue;
    std::size_t& g = group_of[sets.root(x.index())];
    if (g == std::numeric_limits<std::size_t>::max()) {
      g = groups.size();
      groups.emplace_back();
    }
    groups[g].push_back(x);
  }
  return groups;
}

// Groups of free variables that no constraint joins are solved one after another: chronological
// backtracking over all of them at once would undo work in one group because of a failure in
// another, which costs the product of their search trees instead of the sum.
SearchOutcome solve_groups_apart(const Model& model, const SearchSpec& spec, Rng& rng,
                                 bool prefer_given) {
  const auto groups = independent_groups(model, spec);
  if (groups.size() <= 1) return Backtracker(model, spec, rng, prefer_given).run();

  const Assignment given = spec.given.size() == 0 ? Assignment(model.num_variables()) : spec.given;
  check_fits(model, given);
  SearchOutcome combined;
  combined.status = SearchStatus::kSolved;
  combined.stop_reason = StopReason::kCompleted;
  combined.assignment = given;
  for (const auto& group : groups) {
    SearchSpec part = spec;
    part.free = group;
    // The other groups' free variables are absent from this part, not fixed at given values
    // (which need not be consistent).
    part.given = given;
    for (VariableId x : spec.free) part.given.unassign(x);
    for (VariableId x : group) {
      if (given.assigned(x)) part.given.assign(x, given.value(x));
    }
    std::erase_if(part.label_restrictions, [&](const LabelRestriction& restriction) {
      return std::find(group.begin(), group.end(), restriction.variable) == group.end();
    });
    if (spec.node_budget) {
      part.node_budget = *spec.node_budget - std::min(*spec.node_budget, combined.stats.nodes);
    }
    const SearchOutcome outcome = Backtracker(model, part, rng, prefer_given).run();
    combined.stats.nodes += outcome.stats.nodes;
    combined.stats.backtracks += outcome.stats.backtracks;
    combined.stats.oracle_checks += outcome.stats.oracle_checks;
    if (!outcome.solved()) {
      combined.status = outcome.status;
      combined.stop_reason = outcome.stop_reason;
      combined.assignment = given;
      return combined;
    }
    for (VariableId x : group) combined.assignment.assign(x, outcome.assignment.value(x));
  }
  return combined;
}

}  // namespace

SearchOutcome backtracking(const Model& model, const SearchSpec& spec, Rng& rng) {
  return solve_groups_apart(model, spec, rng, /*prefer_given=*/false);
}

// Imposed constraints demand equal labels, so arc consistency over them leaves each free variable
// of a class (free variables joined by imposed constraints) the labels that every member has, that
// the label restrictions allow and that fixed neighbours hold; it wipes out exactly when that set
// is empty. So this refutes exactly the specs that have no solution once the hard constraints are
// dropped. Computed on label sets, without the domains, since min-conflicts asks it before every
// local search.
bool refuted_by_labels(const Model& model, const SearchSpec& spec) {
  const detail::SearchProblem problem = detail::make_search_problem(model, spec);
  for (SoftConstraintId c : problem.imposed) {
    const SoftConstraint& constraint = model.soft_constraint(c);
    const auto fixed = [&](VariableId x) {
      return problem.is_free[x.index()] == 0 && problem.given.assigned(x);
    };
    if (fixed(constraint.first) && fixed(constraint.second) &&
        !model.labels_match(c, constraint.first, problem.given.value(constraint.first),
                            problem.given.value(constraint.second))) {
      return true;
    }
  }
  const detail::LabelClasses classes = detail::label_classes(problem);
  return std::any_of(classes.labels.begin(), classes.labels.end(),
                     [](const auto& labels) { return labels.empty(); });
}

bool refuted_by_propagation(const Model& model, const SearchSpec& spec, bool labels_only) {
  if (labels_only) return refuted_by_labels(model, spec);
  SearchSpec propagated = spec;
  propagated.label_arc_consistency = true;
  propagated.value_order = ValueOrder::kDomain;
  Rng unused(0);
  return Backtracker(model, propagated, unused, /*prefer_given=*/false).refuted_at_root();
}

SearchOutcome complete_local_search(const Model& model, const SearchSpec& spec, Rng& rng) {
  return solve_groups_apart(model, spec, rng, /*prefer_given=*/true);
}

}  // namespace tenon::csp
