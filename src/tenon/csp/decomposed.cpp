#include "tenon/csp/decomposed.h"

#include <algorithm>
#include <limits>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/csp/backtracking.h"
#include "tenon/csp/search_problem.h"

namespace tenon::csp {
namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

using Labels = std::vector<std::int64_t>;

// How one block search for one choice of labels ended.
enum class BlockResult { kSolved, kInfeasible, kOutOfBlockBudget, kStopped };

struct BlockAnswer {
  BlockResult result = BlockResult::kStopped;
  std::vector<ValueId> values;  // parallel to the block's variables, when solved
};

class Decomposer {
 public:
  Decomposer(const Model& model, const SearchSpec& spec, Rng& rng, const DecomposedOptions& options)
      : model_(model),
        spec_(spec),
        rng_(rng),
        options_(options),
        problem_(detail::make_search_problem(model, spec)),
        poller_(spec.stop) {
    if (!spec.label_restrictions.empty()) {
      throw Error("decomposed_search: label restrictions are not supported");
    }
    base_given_ = problem_.given;
    for (VariableId x : problem_.free) base_given_.unassign(x);
    find_blocks();
    find_classes();
  }

  SearchOutcome run() {
    if (poller_.poll()) return finish(SearchStatus::kStopped, poller_.reason());
    if (!detail::fixed_part_consistent(problem_, stats_)) return finish(SearchStatus::kInfeasible);
    if (problem_.free.empty()) return finish(SearchStatus::kSolved);
    for (const Labels& labels : initial_domains_) {
      if (labels.empty()) return finish(SearchStatus::kInfeasible);
    }
    if (spec_.node_budget && *spec_.node_budget == 0) {
      return finish(SearchStatus::kStopped, StopReason::kBudget);
    }
    State start;
    start.active.assign(blocks_.size(), 1);
    start.domain = initial_domains_;
    const Outcome outcome = search(std::move(start));
    switch (outcome) {
      case Outcome::kSolved:
        return finish(SearchStatus::kSolved);
      case Outcome::kStopped:
        return finish(SearchStatus::kStopped, stop_reason_);
      case Outcome::kFailed:
        break;
    }
    if (out_of_block_budget_) return finish(SearchStatus::kStopped, StopReason::kBudget);
    return finish(SearchStatus::kInfeasible);
  }

 private:
  enum class Outcome { kSolved, kFailed, kStopped };

  // A block taken out of the search: solved once (via == kNone), or once per label of class via.
  struct Elimination {
    std::size_t block = kNone;
    std::size_t via = kNone;
    std::vector<ValueId> values;
    std::map<std::int64_t, std::vector<ValueId>> per_label;
  };

  struct State {
    std::vector<char> active;    // per block
    std::vector<Labels> domain;  // per class: the labels still possible
    std::vector<Elimination> eliminated;
  };

  void find_blocks() {
    auto blocks =
        detail::group_free(problem_, [](const detail::Arc& arc) { return arc.hard.valid(); });
    blocks_ = std::move(blocks.members);
    block_of_ = std::move(blocks.group_of);
    isolated_.assign(blocks_.size(), 1);
    for (VariableId x : problem_.free) {
      for (const detail::Arc& arc : problem_.arcs[x.index()]) {
        if (problem_.is_free[arc.other.index()] == 0) isolated_[block_of_[x.index()]] = 0;
      }
    }
  }

  // Classes of free variables that the imposed constraints make share one label, each with the
  // labels all its members have and a fixed neighbour's label, if any, demands.
  void find_classes() {
    detail::LabelClasses classes = detail::label_classes(problem_);
    members_ = std::move(classes.classes.members);
    class_of_ = std::move(classes.classes.group_of);
    initial_domains_ = std::move(classes.labels);
    pinned_ = std::move(classes.pinned);
  }

  [[nodiscard]] std::size_t active_members(const State& state, std::size_t c) const {
    std::size_t count = 0;
    for (VariableId x : members_[c]) count += state.active[block_of_[x.index()]];
    return count;
  }

  // A class whose label is still open to choice and matters to two or more live variables.
  [[nodiscard]] bool open(const State& state, std::size_t c) const {
    return state.domain[c].size() > 1 && active_members(state, c) >= 2;
  }

  [[nodiscard]] std::vector<std::size_t> open_classes(const State& state, std::size_t b) const {
    std::vector<std::size_t> classes;
    for (VariableId x : blocks_[b]) {
      const std::size_t c = class_of_[x.index()];
      if (open(state, c) && std::find(classes.begin(), classes.end(), c) == classes.end()) {
        classes.push_back(c);
      }
    }
    return classes;
  }

  Outcome search(State state) {
    while (true) {
      if (poller_.poll()) return stopped(poller_.reason());
      // The next block: one with no open class (solved once), else one with a single open class,
      // smallest first (solved once per label, so the big blocks are best left for last).
      std::size_t chosen = kNone;
      std::size_t via = kNone;
      bool any_active = false;
      for (std::size_t b = 0; b < blocks_.size(); ++b) {
        if (state.active[b] == 0) continue;
        any_active = true;
        const auto classes = open_classes(state, b);
        if (classes.size() > 1) continue;
        const std::size_t c = classes.empty() ? kNone : classes.front();
        if (chosen == kNone || better_next(b, c, chosen, via, state)) {
          chosen = b;
          via = c;
        }
      }
      if (!any_active) {
        final_ = std::move(state);
        return Outcome::kSolved;
      }
      if (chosen == kNone) return branch(std::move(state));
      const Outcome outcome = eliminate(state, chosen, via);
      if (outcome != Outcome::kSolved) return outcome;
    }
  }

  [[nodiscard]] bool better_next(std::size_t b, std::size_t c, std::size_t best_b,
                                 std::size_t best_c, const State& state) const {
    if ((c == kNone) != (best_c == kNone)) return c == kNone;
    if (blocks_[b].size() != blocks_[best_b].size())
      return blocks_[b].size() < blocks_[best_b].size();
    if (c != kNone && state.domain[c].size() != state.domain[best_c].size()) {
      return state.domain[c].size() < state.domain[best_c].size();
    }
    return false;
  }

  // Blocks and classes in a cycle: every label of the open class with the fewest labels in turn.
  Outcome branch(State state) {
    std::size_t best = kNone;
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      if (state.active[b] == 0) continue;
      for (std::size_t c : open_classes(state, b)) {
        if (best == kNone || state.domain[c].size() < state.domain[best].size()) best = c;
      }
    }
    const Labels labels = state.domain[best];
    for (std::int64_t label : labels) {
      State next = state;
      next.domain[best] = {label};
      const Outcome outcome = search(std::move(next));
      if (outcome != Outcome::kFailed) return outcome;
    }
    return Outcome::kFailed;
  }

  Outcome eliminate(State& state, std::size_t b, std::size_t via) {
    Elimination elimination;
    elimination.block = b;
    elimination.via = via;
    if (via == kNone) {
      const BlockAnswer answer = solve_block(state, b, kNone, 0);
      if (answer.result == BlockResult::kStopped) return Outcome::kStopped;
      if (answer.result != BlockResult::kSolved) return Outcome::kFailed;
      elimination.values = answer.values;
      for (std::size_t i = 0; i < blocks_[b].size(); ++i) {
        const VariableId x = blocks_[b][i];
        state.domain[class_of_[x.index()]] = {model_.label(x, answer.values[i])};
      }
    } else {
      Labels kept;
      for (std::int64_t label : state.domain[via]) {
        BlockAnswer answer = solve_block(state, b, via, label);
        if (answer.result == BlockResult::kStopped) return Outcome::kStopped;
        if (answer.result != BlockResult::kSolved) continue;
        kept.push_back(label);
        elimination.per_label.emplace(label, std::move(answer.values));
      }
      state.domain[via] = std::move(kept);
      if (state.domain[via].empty()) return Outcome::kFailed;
    }
    state.active[b] = 0;
    state.eliminated.push_back(std::move(elimination));
    return Outcome::kSolved;
  }

  // Backtracking on one block, with every variable whose class matters restricted to the class's
  // labels (to `label` for class via). Answers are kept per call (memo_) and, for blocks no fixed
  // variable touches, across calls (options_.cache).
  BlockAnswer solve_block(const State& state, std::size_t b, std::size_t via, std::int64_t label) {
    const std::vector<Labels> restriction = block_restriction(state, b, via, label);
    auto key = std::make_pair(b, restriction);
    if (const auto it = memo_.find(key); it != memo_.end()) return it->second;
    const bool cached = options_.cache != nullptr && isolated_[b] != 0;
    DecomposedCache::Key cache_key;
    if (cached) {
      cache_key = cache_key_of(b, restriction);
      if (const auto* kept = options_.cache->find(cache_key, options_.block_node_budget)) {
        const BlockAnswer answer = answer_from_cache(*kept);
        memo_.emplace(std::move(key), answer);
        return answer;
      }
    }
    std::uint64_t block_used = 0;
    const std::optional<BlockAnswer> answer = search_block(b, via, restriction, block_used);
    if (!answer) return BlockAnswer{};  // stopped: kept nowhere
    if (cached) options_.cache->store(std::move(cache_key), cache_answer(*answer, block_used));
    memo_.emplace(std::move(key), *answer);
    return *answer;
  }

  // Per variable of block b: the labels it may take, empty when its class does not matter (a
  // class of one variable that no fixed neighbour pins).
  [[nodiscard]] std::vector<Labels> block_restriction(const State& state, std::size_t b,
                                                      std::size_t via, std::int64_t label) const {
    std::vector<Labels> restriction(blocks_[b].size());
    for (std::size_t i = 0; i < blocks_[b].size(); ++i) {
      const std::size_t c = class_of_[blocks_[b][i].index()];
      if (c == via) {
        restriction[i] = {label};
      } else if (restricts(c)) {
        restriction[i] = state.domain[c];
      }
    }
    return restriction;
  }

  [[nodiscard]] bool restricts(std::size_t c) const {
    return members_[c].size() > 1 || pinned_[c] != 0;
  }

  [[nodiscard]] DecomposedCache::Key cache_key_of(std::size_t b,
                                                  const std::vector<Labels>& restriction) const {
    DecomposedCache::Key key{blocks_[b], restriction, {}};
    for (SoftConstraintId c : problem_.imposed) {
      const SoftConstraint& constraint = model_.soft_constraint(c);
      if (problem_.is_free[constraint.first.index()] != 0 &&
          block_of_[constraint.first.index()] == b &&
          problem_.is_free[constraint.second.index()] != 0 &&
          block_of_[constraint.second.index()] == b) {
        key.imposed.push_back(c);
      }
    }
    std::sort(key.imposed.begin(), key.imposed.end());
    return key;
  }

  BlockAnswer answer_from_cache(const DecomposedCache::Answer& kept) {
    BlockAnswer answer;
    answer.values = kept.values;
    switch (kept.status) {
      case SearchStatus::kSolved:
        answer.result = BlockResult::kSolved;
        break;
      case SearchStatus::kInfeasible:
        answer.result = BlockResult::kInfeasible;
        break;
      case SearchStatus::kStopped:
        answer.result = BlockResult::kOutOfBlockBudget;
        out_of_block_budget_ = true;
        break;
    }
    return answer;
  }

  static DecomposedCache::Answer cache_answer(const BlockAnswer& answer, std::uint64_t block_used) {
    DecomposedCache::Answer kept;
    kept.values = answer.values;
    kept.status = answer.result == BlockResult::kSolved       ? SearchStatus::kSolved
                  : answer.result == BlockResult::kInfeasible ? SearchStatus::kInfeasible
                                                              : SearchStatus::kStopped;
    kept.nodes = block_used;
    return kept;
  }

  // The block's backtracking, restarted with a doubling node budget within the overall and the
  // block budgets. Empty when the search stopped (stop_reason_ says why); `block_used` counts
  // the nodes it took.
  std::optional<BlockAnswer> search_block(std::size_t b, std::size_t via,
                                          const std::vector<Labels>& restriction,
                                          std::uint64_t& block_used) {
    SearchSpec part = block_spec(b, via, restriction);
    BlockAnswer answer;
    for (std::uint64_t restart = options_.restart_nodes;; restart *= 2) {
      part.node_budget = block_search_budget(restart, block_used);
      const SearchOutcome outcome = backtracking(model_, part, rng_);
      stats_.nodes += outcome.stats.nodes;
      stats_.backtracks += outcome.stats.backtracks;
      stats_.oracle_checks += outcome.stats.oracle_checks;
      block_used += outcome.stats.nodes;
      if (outcome.status == SearchStatus::kSolved) {
        answer.result = BlockResult::kSolved;
        for (VariableId x : blocks_[b]) answer.values.push_back(outcome.assignment.value(x));
        return answer;
      }
      if (outcome.status == SearchStatus::kInfeasible) {
        answer.result = BlockResult::kInfeasible;
        return answer;
      }
      if (outcome.stop_reason != StopReason::kBudget) return give_up(outcome.stop_reason);
      if (spec_.node_budget && stats_.nodes >= *spec_.node_budget)
        return give_up(StopReason::kBudget);
      if (options_.block_node_budget && block_used >= *options_.block_node_budget) {
        answer.result = BlockResult::kOutOfBlockBudget;
        out_of_block_budget_ = true;
        return answer;
      }
      // The caller's stop condition may read kBudget too: restart only while it has not fired.
      if (poller_.poll()) return give_up(poller_.reason());
      if (restart == 0)
        return answer;  // unreachable: an unlimited search does not run out of nodes
    }
  }

  std::optional<BlockAnswer> give_up(StopReason reason) {
    stopped(reason);
    return std::nullopt;
  }

  [[nodiscard]] SearchSpec block_spec(std::size_t b, std::size_t via,
                                      const std::vector<Labels>& restriction) const {
    SearchSpec part;
    part.free = blocks_[b];
    part.given = base_given_;
    part.imposed = spec_.imposed;
    part.stop = spec_.stop;
    part.value_order = spec_.value_order;
    part.value_scores = spec_.value_scores;
    part.label_arc_consistency = spec_.label_arc_consistency;
    for (std::size_t i = 0; i < blocks_[b].size(); ++i) {
      const std::size_t c = class_of_[blocks_[b][i].index()];
      if (c == via || restricts(c))
        part.label_restrictions.push_back({blocks_[b][i], restriction[i]});
    }
    return part;
  }

  // The nodes one restart of a block search may use: what is left of the overall and the block
  // budgets, at most `restart` (0: no restart limit). Empty: unlimited.
  [[nodiscard]] std::optional<std::uint64_t> block_search_budget(std::uint64_t restart,
                                                                 std::uint64_t block_used) const {
    const std::uint64_t unlimited = std::numeric_limits<std::uint64_t>::max();
    const std::uint64_t overall_left =
        spec_.node_budget ? *spec_.node_budget - std::min(*spec_.node_budget, stats_.nodes)
                          : unlimited;
    const std::uint64_t block_left =
        options_.block_node_budget
            ? *options_.block_node_budget - std::min(*options_.block_node_budget, block_used)
            : unlimited;
    std::uint64_t budget = std::min(overall_left, block_left);
    if (restart != 0) budget = std::min(budget, restart);
    return budget == unlimited ? std::nullopt : std::optional<std::uint64_t>(budget);
  }

  Outcome stopped(StopReason reason) {
    stop_reason_ = reason;
    return Outcome::kStopped;
  }

  // The blocks' solutions, last eliminated first: a block solved per label takes the solution
  // for the label its class ended with, and then fixes the labels of its own classes.
  SearchOutcome finish(SearchStatus status, StopReason reason = StopReason::kNone) {
    Assignment assignment = problem_.given;
    if (status == SearchStatus::kSolved && !problem_.free.empty()) {
      std::vector<std::optional<std::int64_t>> chosen(members_.size());
      for (auto e = final_.eliminated.rbegin(); e != final_.eliminated.rend(); ++e) {
        const std::vector<ValueId>* values = &e->values;
        if (e->via != kNone) {
          auto& label = chosen[e->via];
          if (!label) label = final_.domain[e->via].front();
          values = &e->per_label.at(*label);
        }
        const auto& block = blocks_[e->block];
        for (std::size_t i = 0; i < block.size(); ++i) {
          assignment.assign(block[i], (*values)[i]);
          auto& label = chosen[class_of_[block[i].index()]];
          if (!label) label = model_.label(block[i], (*values)[i]);
        }
      }
    }
    return detail::make_outcome(status, reason, std::move(assignment), stats_);
  }

  const Model& model_;
  const SearchSpec& spec_;
  Rng& rng_;
  DecomposedOptions options_;
  detail::SearchProblem problem_;
  detail::StopPoller poller_;
  Assignment base_given_;  // the given values of the fixed variables only
  std::vector<std::vector<VariableId>> blocks_;
  std::vector<std::size_t> block_of_;             // per model variable
  std::vector<char> isolated_;                    // per block: no fixed variable touches it
  std::vector<std::size_t> class_of_;             // per model variable
  std::vector<std::vector<VariableId>> members_;  // per class: its free variables
  std::vector<Labels> initial_domains_;
  std::vector<char> pinned_;  // per class: a fixed variable demands its label
  std::map<std::pair<std::size_t, std::vector<Labels>>, BlockAnswer> memo_;
  SearchStats stats_;
  StopReason stop_reason_ = StopReason::kNone;
  bool out_of_block_budget_ = false;
  State final_;
};

}  // namespace

const DecomposedCache::Answer* DecomposedCache::find(
    const Key& key, std::optional<std::uint64_t> block_budget) const {
  const auto it = answers_.find(key);
  if (it == answers_.end()) return nullptr;
  // An answer cut short says nothing about a larger budget.
  if (it->second.status == SearchStatus::kStopped &&
      (!block_budget || *block_budget > it->second.nodes)) {
    return nullptr;
  }
  ++hits_;
  return &it->second;
}

void DecomposedCache::store(Key key, Answer answer) {
  answers_[std::move(key)] = std::move(answer);
}

SearchOutcome decomposed_search(const Model& model, const SearchSpec& spec, Rng& rng,
                                const DecomposedOptions& options) {
  return Decomposer(model, spec, rng, options).run();
}

}  // namespace tenon::csp
