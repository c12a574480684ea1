#include "tenon/csp/min_conflicts.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/csp/search_problem.h"

namespace tenon::csp {
namespace {

constexpr std::int32_t kNotFree = -1;

// A constraint between a free variable and a present one (free or fixed).
struct Link {
  VariableId first;  // free
  VariableId second;
  HardConstraintId hard;
  SoftConstraintId soft;
};

// A link seen from one of its free ends.
struct Incidence {
  std::size_t link;
  VariableId other;
  HardConstraintId hard;
  SoftConstraintId soft;
};

class MinConflicts {
 public:
  MinConflicts(const Model& model, const SearchSpec& spec, Rng& rng, MinConflictsOptions options)
      : model_(model),
        spec_(spec),
        options_(options),
        rng_(rng),
        problem_(detail::make_search_problem(model, spec)),
        poller_(spec.stop),
        current_(problem_.given) {
    const std::size_t n_free = problem_.free.size();
    dense_.assign(model.num_variables(), kNotFree);
    for (std::size_t k = 0; k < n_free; ++k)
      dense_[problem_.free[k].index()] = static_cast<std::int32_t>(k);
    incidences_.resize(n_free);
    for (std::size_t k = 0; k < n_free; ++k) {
      const VariableId x = problem_.free[k];
      for (const detail::Arc& arc : problem_.arcs[x.index()]) {
        // A link between two free variables appears in both arc lists; keep it once.
        if (dense_[arc.other.index()] != kNotFree && arc.other < x) continue;
        links_.push_back({x, arc.other, arc.hard, arc.soft});
      }
    }
    for (std::size_t i = 0; i < links_.size(); ++i) {
      const Link& link = links_[i];
      incidences_[dense_index(link.first)].push_back({i, link.second, link.hard, link.soft});
      if (dense_[link.second.index()] != kNotFree) {
        incidences_[dense_index(link.second)].push_back({i, link.first, link.hard, link.soft});
      }
    }
    // Label comparisons are free and oracle calls are not: count the cheap conflicts first so
    // that a value already worse than the best is dropped before any oracle call.
    for (auto& list : incidences_) {
      std::stable_partition(list.begin(), list.end(),
                            [](const Incidence& i) { return i.soft.valid(); });
    }
    conflicts_.assign(n_free, 0);
    conflicted_position_.assign(n_free, kNotFree);
  }

  SearchOutcome run() {
    if (poller_.poll()) return finish(SearchStatus::kStopped, poller_.reason(), problem_.given);
    if (!detail::fixed_part_consistent(problem_, stats_)) {
      return finish(SearchStatus::kInfeasible, StopReason::kNone, problem_.given);
    }
    for (VariableId x : problem_.free) {
      if (model_.domain_size(x) == 0) {
        return finish(SearchStatus::kInfeasible, StopReason::kNone, problem_.given);
      }
    }
    if (problem_.free.empty()) return finish(SearchStatus::kSolved, StopReason::kNone, current_);
    if (spec_.node_budget && *spec_.node_budget == 0) {
      return finish(SearchStatus::kStopped, StopReason::kBudget, problem_.given);
    }
    if (!initialize()) return finish(SearchStatus::kStopped, poller_.reason(), problem_.given);

    Assignment best = current_;
    std::size_t best_violated = violated_count_;
    while (!conflicted_.empty()) {
      if (spec_.node_budget && stats_.nodes >= *spec_.node_budget) {
        return finish(SearchStatus::kStopped, StopReason::kBudget, std::move(best));
      }
      ++stats_.nodes;
      if (poller_.tick()) return finish(SearchStatus::kStopped, poller_.reason(), std::move(best));
      const std::size_t k = conflicted_[rng_.index(conflicted_.size())];
      if (!repair(k)) return finish(SearchStatus::kStopped, poller_.reason(), std::move(best));
      if (violated_count_ < best_violated) {
        best_violated = violated_count_;
        best = current_;
      }
    }
    return finish(SearchStatus::kSolved, StopReason::kNone, current_);
  }

 private:
  std::size_t dense_index(VariableId x) const {
    return static_cast<std::size_t>(dense_[x.index()]);
  }

  // Gives values to the free variables that came without one, then records every link's state.
  bool initialize() {
    if (options_.align_labels && !align_labels()) return false;
    for (std::size_t k = 0; k < problem_.free.size(); ++k) {
      if (current_.assigned(problem_.free[k])) continue;
      if (!choose_value(k)) return false;
      current_.assign(problem_.free[k], chosen_);
    }
    violated_.assign(links_.size(), 0);
    for (std::size_t i = 0; i < links_.size(); ++i) {
      const Link& link = links_[i];
      bool ok = false;
      if (!evaluate(link.first, current_.value(link.first), link.second, link.hard, link.soft,
                    ok)) {
        return false;
      }
      if (!ok) set_violated(i, true);
    }
    return true;
  }

  // See MinConflictsOptions::align_labels; false when the stop condition fires.
  bool align_labels() {
    const std::size_t n = problem_.free.size();
    detail::UnionFind sets(n);
    for (std::size_t k = 0; k < n; ++k) {
      for (const Incidence& incidence : incidences_[k]) {
        if (incidence.soft.valid() && dense_[incidence.other.index()] != kNotFree) {
          sets.join(k, dense_index(incidence.other));
        }
      }
    }
    std::vector<std::vector<std::size_t>> classes(n);
    for (std::size_t k = 0; k < n; ++k) classes[sets.root(k)].push_back(k);
    for (const auto& members : classes) {
      std::optional<std::int64_t> label = class_label(members);
      if (!label) continue;
      for (std::size_t k : members) {
        const VariableId x = problem_.free[k];
        if (current_.assigned(x) && model_.label(x, current_.value(x)) == *label) continue;
        prepare_scan(k);
        std::size_t best = std::numeric_limits<std::size_t>::max();
        std::uint64_t ties = 0;
        for (ValueId v : model_.values_with_label(x, *label)) {
          std::size_t count = 0;
          const Scan scan = count_conflicts(k, v, best, count);
          if (scan == Scan::kStopped) return false;
          if (scan == Scan::kOverLimit || (count == best && rng_.below(++ties) != 0)) continue;
          if (count < best) ties = 1;
          best = count;
          current_.assign(x, v);
        }
      }
    }
    return true;
  }

  // The label a class of free variables is aligned on: the one a fixed neighbour demands, else,
  // when its members disagree, the label all of them can take whose best values have the fewest
  // hard conflicts in sum (ties at random). Empty when there is nothing to align or no such label.
  std::optional<std::int64_t> class_label(const std::vector<std::size_t>& members) {
    std::optional<std::int64_t> demanded;
    for (std::size_t k : members) {
      for (const Incidence& incidence : incidences_[k]) {
        if (!incidence.soft.valid() || dense_[incidence.other.index()] != kNotFree) continue;
        const std::int64_t label = model_.label(incidence.other, current_.value(incidence.other));
        if (demanded && *demanded != label) return std::nullopt;  // broken whatever they take
        demanded = label;
      }
    }
    if (demanded) return demanded;
    if (members.size() < 2) return std::nullopt;
    const VariableId first = problem_.free[members.front()];
    const bool agree = std::all_of(members.begin(), members.end(), [&](std::size_t k) {
      const VariableId x = problem_.free[k];
      return current_.assigned(x) && current_.assigned(first) &&
             model_.label(x, current_.value(x)) == model_.label(first, current_.value(first));
    });
    if (agree) return std::nullopt;
    std::vector<std::int64_t> common;
    for (std::size_t k : members) {
      const auto labels = model_.distinct_labels(problem_.free[k]);
      common = k == members.front() ? std::vector<std::int64_t>(labels.begin(), labels.end())
                                    : detail::common_labels(common, labels);
    }
    std::optional<std::int64_t> chosen;
    std::size_t best = std::numeric_limits<std::size_t>::max();
    std::uint64_t ties = 0;
    for (std::int64_t label : common) {
      std::size_t total = 0;
      for (std::size_t k : members) {
        std::size_t fewest = std::numeric_limits<std::size_t>::max();
        prepare_scan(k);
        for (ValueId v : model_.values_with_label(problem_.free[k], label)) {
          std::size_t count = 0;
          const std::size_t limit = std::min(fewest, best - std::min(best, total));
          const Scan scan = add_collision_conflicts(k, v, limit, count);
          if (scan == Scan::kStopped) return std::nullopt;
          if (scan == Scan::kCounted) fewest = std::min(fewest, count);
          if (fewest == 0) break;
        }
        if (fewest == std::numeric_limits<std::size_t>::max()) {
          total = fewest;
          break;
        }
        total += fewest;
        if (total > best) break;
      }
      if (total > best || total == std::numeric_limits<std::size_t>::max()) continue;
      if (total < best) {
        best = total;
        ties = 0;
      }
      if (rng_.below(++ties) == 0) chosen = label;
    }
    return chosen;
  }

  // One min-conflicts step on free variable k.
  bool repair(std::size_t k) {
    if (!choose_value(k)) return false;
    const VariableId x = problem_.free[k];
    current_.assign(x, chosen_);
    const auto& incidences = incidences_[k];
    for (std::size_t i = 0; i < incidences.size(); ++i) {
      const bool now_violated = chosen_status_[i] == 0;
      if ((violated_[incidences[i].link] != 0) != now_violated) {
        set_violated(incidences[i].link, now_violated);
      }
    }
    return true;
  }

  enum class Scan { kCounted, kOverLimit, kStopped };

  // What the scans of free variable k's values compare with while the other variables keep their
  // values: the label each transfer's other end has and the other end of each collision
  // constraint, for the ends that have a value, in incidence order (transfers first). Statuses of
  // the other incidences hold.
  void prepare_scan(std::size_t k) {
    const auto& incidences = incidences_[k];
    scratch_status_.assign(incidences.size(), 1);
    soft_targets_.clear();
    hard_targets_.clear();
    for (std::size_t i = 0; i < incidences.size(); ++i) {
      const Incidence& incidence = incidences[i];
      if (!current_.assigned(incidence.other)) continue;
      const ValueId w = current_.value(incidence.other);
      if (incidence.soft.valid()) {
        soft_targets_.push_back({i, model_.label(incidence.other, w)});
      } else {
        const HardConstraint& constraint = model_.hard_constraint(incidence.hard);
        hard_targets_.push_back(
            {i, constraint.oracle.get(), constraint.first == incidence.other, incidence.other, w});
      }
    }
    scan_labels_ = model_.labels(problem_.free[k]);
  }

  // Counts the conflicts of value v of free variable k with the present, assigned variables into
  // `count` and their states into scratch_status_, giving up once the count exceeds `limit`.
  // After prepare_scan(k), with no variable's value changed since but k's.
  Scan count_conflicts(std::size_t k, ValueId v, std::size_t limit, std::size_t& count) {
    count = 0;
    const std::int64_t label = scan_labels_[v.index()];
    for (const SoftTarget& target : soft_targets_) {
      const bool ok = target.label == label;
      scratch_status_[target.incidence] = ok ? 1 : 0;
      if (!ok && ++count > limit) return Scan::kOverLimit;
    }
    return add_collision_conflicts(k, v, limit, count);
  }

  // The collision constraints' part of count_conflicts, added to `count`. Alone for a class being
  // aligned: it will share one label, so its members' current labels say nothing about the label
  // to take.
  Scan add_collision_conflicts(std::size_t k, ValueId v, std::size_t limit, std::size_t& count) {
    const VariableId x = problem_.free[k];
    for (const HardTarget& target : hard_targets_) {
      ++stats_.oracle_checks;
      // Asked in the constraint's own order, as Model::consistent asks.
      const bool ok = target.other_first
                          ? target.oracle->consistent(target.other, target.value, x, v)
                          : target.oracle->consistent(x, v, target.other, target.value);
      if (poller_.tick()) return Scan::kStopped;
      scratch_status_[target.incidence] = ok ? 1 : 0;
      if (!ok && ++count > limit) return Scan::kOverLimit;
    }
    return Scan::kCounted;
  }

  // Sets chosen_ to a value of free variable k with the fewest conflicts with the present,
  // assigned variables (random among ties), or with probability options_.random_walk to a random
  // value, and chosen_status_ to its incidences' states.
  bool choose_value(std::size_t k) {
    const std::size_t size = model_.domain_size(problem_.free[k]);
    std::size_t count = 0;
    prepare_scan(k);
    if (options_.random_walk > 0.0 && rng_.uniform() < options_.random_walk) {
      chosen_ = ValueId(rng_.index(size));
      if (count_conflicts(k, chosen_, std::numeric_limits<std::size_t>::max(), count) ==
          Scan::kStopped) {
        return false;
      }
      chosen_status_ = scratch_status_;
      return true;
    }
    const std::vector<std::uint32_t>* preference = nullptr;
    if (options_.preference != nullptr && problem_.free[k].index() < options_.preference->size()) {
      const auto& scores = (*options_.preference)[problem_.free[k].index()];
      if (scores.size() == size) preference = &scores;
    }
    std::size_t best = std::numeric_limits<std::size_t>::max();
    std::uint32_t best_preference = 0;
    std::uint64_t ties = 0;
    for (std::size_t value = 0; value < size; ++value) {
      const ValueId v(value);
      const std::uint32_t value_preference = preference != nullptr ? (*preference)[value] : 0;
      std::size_t limit = best;
      // A value preferred less than the best so far must have strictly fewer conflicts to win.
      if (best != std::numeric_limits<std::size_t>::max() && value_preference > best_preference) {
        if (best == 0) continue;
        limit = best - 1;
      }
      const Scan scan = count_conflicts(k, v, limit, count);
      if (scan == Scan::kStopped) return false;
      if (scan == Scan::kOverLimit) continue;
      if (count < best || value_preference < best_preference) {
        best = count;
        best_preference = value_preference;
        ties = 1;
      } else if (++ties, rng_.below(ties) != 0) {
        continue;
      }
      chosen_ = v;
      chosen_status_ = scratch_status_;
    }
    return true;
  }

  // Whether the constraint holds for value v of free variable x next to its other end's current
  // value; returns false when the stop condition fires.
  bool evaluate(VariableId x, ValueId v, VariableId other, HardConstraintId hard,
                SoftConstraintId soft, bool& ok) {
    const ValueId w = current_.value(other);
    if (soft.valid()) {
      ok = model_.labels_match(soft, x, v, w);
      return true;
    }
    ++stats_.oracle_checks;
    ok = model_.consistent(hard, x, v, w);
    return !poller_.tick();
  }

  void set_violated(std::size_t link_index, bool violated) {
    violated_[link_index] = violated ? 1 : 0;
    if (violated) {
      ++violated_count_;
    } else {
      --violated_count_;
    }
    const Link& link = links_[link_index];
    adjust_conflicts(link.first, violated);
    if (dense_[link.second.index()] != kNotFree) adjust_conflicts(link.second, violated);
  }

  // Keeps conflicted_ (a sparse set of free indices) equal to the free variables in conflict.
  void adjust_conflicts(VariableId x, bool more) {
    const std::size_t k = dense_index(x);
    if (more) {
      if (conflicts_[k]++ == 0) {
        conflicted_position_[k] = static_cast<std::int32_t>(conflicted_.size());
        conflicted_.push_back(k);
      }
      return;
    }
    if (--conflicts_[k] == 0) {
      const auto at = static_cast<std::size_t>(conflicted_position_[k]);
      const std::size_t last = conflicted_.back();
      conflicted_[at] = last;
      conflicted_position_[last] = static_cast<std::int32_t>(at);
      conflicted_.pop_back();
      conflicted_position_[k] = kNotFree;
    }
  }

  SearchOutcome finish(SearchStatus status, StopReason reason, Assignment assignment) {
    return detail::make_outcome(status, reason, std::move(assignment), stats_);
  }

  const Model& model_;
  const SearchSpec& spec_;
  MinConflictsOptions options_;
  Rng& rng_;
  detail::SearchProblem problem_;
  detail::StopPoller poller_;
  SearchStats stats_;
  Assignment current_;
  std::vector<std::int32_t> dense_;
  std::vector<Link> links_;
  std::vector<std::vector<Incidence>> incidences_;
  std::vector<char> violated_;
  std::size_t violated_count_ = 0;
  std::vector<std::size_t> conflicts_;
  std::vector<std::size_t> conflicted_;
  std::vector<std::int32_t> conflicted_position_;
  ValueId chosen_;
  std::vector<char> scratch_status_;
  std::vector<char> chosen_status_;
  struct SoftTarget {
    std::size_t incidence;
    std::int64_t label;
  };
  std::vector<SoftTarget> soft_targets_;  // see prepare_scan
  struct HardTarget {
    std::size_t incidence;
    ConflictOracle* oracle;
    bool other_first;  // the other end is the constraint's first variable
    VariableId other;
    ValueId value;  // the other end's
  };
  std::vector<HardTarget> hard_targets_;
  std::span<const std::int64_t> scan_labels_;
};

}  // namespace

SearchOutcome min_conflicts(const Model& model, const SearchSpec& spec, Rng& rng,
                            MinConflictsOptions options) {
  if (!(options.random_walk >= 0.0 && options.random_walk <= 1.0)) {
    throw Error("min_conflicts: expected random_walk in [0, 1]; got " +
                std::to_string(options.random_walk));
  }
  if (!spec.label_restrictions.empty()) {
    throw Error("min_conflicts: label restrictions are not supported; use backtracking");
  }
  return MinConflicts(model, spec, rng, options).run();
}

}  // namespace tenon::csp
