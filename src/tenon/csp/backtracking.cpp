#include "tenon/csp/backtracking.h"

#include <algorithm>
#include <cstdint>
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
    for (std::size_t k = 0; k < n_free; ++k) dense_[problem_.free[k].index()] = static_cast<std::int32_t>(k);
    value_.assign(n_free, -1);
    free_degree_.assign(n_free, 0);
    order_offsets_.reserve(n_free);
    for (std::size_t k = 0; k < n_free; ++k) {
      const VariableId x = problem_.free[k];
      const std::size_t size = model.domain_size(x);
      domains_.add(size);
      std::vector<std::int32_t> order(size);
      std::iota(order.begin(), order.end(), 0);
      if (spec.value_order == ValueOrder::kShuffled) rng.shuffle(order);
      const ValueId given = problem_.given.value(x);
      if (prefer_given && given.valid()) {
        const auto it = std::find(order.begin(), order.end(), given.value());
        std::rotate(order.begin(), it, it + 1);
      }
      order_offsets_.push_back(order_.size());
      order_.insert(order_.end(), order.begin(), order.end());
      for (const detail::Arc& arc : problem_.arcs[x.index()]) {
        if (dense_[arc.other.index()] != kNotFree) ++free_degree_[k];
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
      case Propagation::kStopped: return finish(SearchStatus::kStopped, poller_.reason());
      case Propagation::kWipeout: return finish(SearchStatus::kInfeasible);
      case Propagation::kOk: break;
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
      const Propagation result = propagate(k);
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

  // Prunes the free variables by the given values of their fixed neighbours, once, for good.
  Propagation filter_by_fixed() {
    for (std::size_t k = 0; k < problem_.free.size(); ++k) {
      const VariableId x = problem_.free[k];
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
};

}  // namespace

SearchOutcome backtracking(const Model& model, const SearchSpec& spec, Rng& rng) {
  return Backtracker(model, spec, rng, /*prefer_given=*/false).run();
}

SearchOutcome complete_local_search(const Model& model, const SearchSpec& spec, Rng& rng) {
  return Backtracker(model, spec, rng, /*prefer_given=*/true).run();
}

}  // namespace tenon::csp
