// Algorithm 1 of the paper: the all-regrasps plan from each operation alone, then an anytime
// local search that imposes more and more transfer constraints in growing neighbourhoods.

#include <algorithm>
#include <map>
#include <set>

#include "tenon/csp/backtracking.h"
#include "tenon/csp/decomposed.h"
#include "tenon/csp/min_conflicts.h"
#include "tenon/csp/value_scores.h"
#include "tenon/planners/combinations.h"
#include "tenon/planners/planner.h"

namespace tenon::planners {
namespace {

// A transfer constraint chosen for imposition: a candidate of a slot.
struct Choice {
  SlotIndex slot;
  CandidateIndex candidate;
  auto operator<=>(const Choice&) const = default;
};

class AnytimePlanner final : public Planner {
 public:
  AnytimePlanner() : Planner(anytime_planner_info()) {}

 protected:
  void run(Run& run) override {
    value_scores_.clear();
    decomposed_scores_.clear();
    decomposed_cache_ = {};
    failures_.clear();
    if (!solve_operations_alone(run)) return;
    std::uint64_t passes = 0;
    while (true) {
      const auto holding = holding_choices(run);
      const std::size_t n = holding.size() + 1;
      if (n > run.csp.slots().size()) return;  // no regrasp left
      const SearchResult found = solve_transfer_constraints(run, holding, n);
      if (found == SearchResult::kStopped) return;
      if (found == SearchResult::kImproved) {
        passes = 0;
        continue;
      }
      // Every n-combination failed even with the whole graph free: with a complete local
      // search that proves no plan has fewer regrasps (Proposition 4.2), hence none costs less
      // when every regrasp costs the same. Min-conflicts proves nothing, and a new pass draws
      // new random choices, so it goes on while passes are left.
      if (run.options.local_search != LocalSearch::kMinConflicts) {
        run.result.optimal = run.csp.uniform_costs();
        return;
      }
      if (++passes >= run.options.min_conflicts_passes) return;
    }
  }

 private:
  enum class SearchResult { kImproved, kExhausted, kStopped };

  // Values sampled from each other robot of an operation to score a configuration's value order:
  // enough to tell a base in everybody's way from one at the edge, few enough that scoring costs
  // about as much as a short search.
  static constexpr std::size_t kValueScoreSamples = 8;

  // Lines 1-3: each operation's component by backtracking with MRV and forward checking.
  bool solve_operations_alone(Run& run) {
    csp::Assignment plan(run.csp.model().num_variables());
    const auto& problem = run.csp.problem();
    for (std::size_t o = 0; o < problem.operations.size(); ++o) {
      const auto& free = run.csp.operation_variables(OperationId(o));
      const std::optional<csp::SearchOutcome> outcome = solve_operation(run, OperationId(o));
      if (!outcome) return false;
      if (outcome->status == csp::SearchStatus::kInfeasible) {
        run.result.status = PlannerResult::Status::kInfeasible;
        run.result.infeasible_reason =
            "operation " + problem.operations[o].name + ": no collision-free assignment of its " +
            std::to_string(free.size()) + " robots exists at this resolution";
        return false;
      }
      if (outcome->status == csp::SearchStatus::kStopped) {
        run.result.stopped_by = outcome->stop_reason;
        return false;
      }
      for (VariableId x : free) plan.assign(x, outcome->assignment.value(x));
      run.progress(0);
    }
    run.offer(plan, 0);
    return true;
  }

  // One operation's backtracking, with restarts; empty when the run stopped while scoring values.
  std::optional<csp::SearchOutcome> solve_operation(Run& run, OperationId operation) {
    csp::SearchSpec spec;
    spec.free = run.csp.operation_variables(operation);
    spec.stop = run.stop();
    spec.value_order = csp::ValueOrder::kShuffled;
    const bool least_constraining = run.options.least_constraining_values;
    if (least_constraining && run.options.restart_nodes == 0 && !order_by_scores(run, spec)) {
      return std::nullopt;
    }
    // Restarts with a fresh value order and a doubling node budget: a tight operation (five
    // robots around one cell) can leave one value order stuck for a long time where another
    // succeeds at once. The budget grows without bound, so the search stays complete.
    for (std::uint64_t budget = run.options.restart_nodes;; budget *= 2) {
      spec.node_budget = budget == 0 ? std::nullopt : std::optional<std::uint64_t>(budget);
      csp::SearchOutcome outcome = csp::backtracking(run.csp.model(), spec, run.rng);
      run.count_solver_call(outcome.stats.nodes);
      const bool out_of_nodes = outcome.status == csp::SearchStatus::kStopped &&
                                outcome.stop_reason == StopReason::kBudget;
      if (budget == 0 || !out_of_nodes) return outcome;
      // The run's own stop condition may read kBudget too (a planner-level budget): restart only
      // while it has not fired.
      if (const StopReason reason = run.stop_reason(); reason != StopReason::kNone) {
        outcome.stop_reason = reason;
        return outcome;
      }
      // New scores from new samples at every restart: one unlucky sample can rank a whole
      // region of the cell badly, and reshuffling among equal scores would not undo that.
      if (least_constraining && !order_by_scores(run, spec)) return std::nullopt;
    }
  }

  // Least-constraining scores cost more than an easy operation's whole search, so they are
  // computed only once the first, shuffled attempt has run out of nodes. They go straight into
  // value_scores_, which min-conflicts uses later. False when the run stopped meanwhile.
  bool order_by_scores(Run& run, csp::SearchSpec& spec) {
    const auto& model = run.csp.model();
    auto scores =
        csp::least_constraining_scores(model, spec.free, kValueScoreSamples, run.rng, spec.stop);
    if (!scores) {
      run.result.stopped_by = run.stop_reason();
      return false;
    }
    value_scores_.resize(model.num_variables());
    for (VariableId x : spec.free) value_scores_[x.index()] = std::move((*scores)[x.index()]);
    spec.value_order = csp::ValueOrder::kScored;
    spec.value_scores = &value_scores_;
    return true;
  }

  // The transfers that hold in the best plan, one candidate per slot.
  static std::vector<Choice> holding_choices(const Run& run) {
    std::vector<Choice> holding;
    const auto via = run.csp.transfers(*run.best());
    for (std::size_t s = 0; s < via.size(); ++s) {
      if (via[s]) holding.push_back({SlotIndex(s), *via[s]});
    }
    return holding;
  }

  // Neighbourhoods from small to the whole graph: the constrained variables; their operations;
  // those and the operations adjacent to them; everything. Levels equal to the previous are left
  // out.
  static std::vector<std::vector<VariableId>> neighbourhoods(const Run& run,
                                                             const std::vector<Choice>& choices) {
    const auto& csp = run.csp;
    const auto& domains = csp.domains();
    std::set<VariableId> ends;
    std::set<std::size_t> operations;
    for (const auto& choice : choices) {
      const auto& slot = csp.slot(choice.slot);
      const auto& candidate = slot.candidate(choice.candidate);
      ends.insert(candidate.producer_variable);
      ends.insert(slot.consumer_variable);
      operations.insert(slot.pair.producer.index());
      operations.insert(slot.pair.consumer.index());
    }
    std::set<std::size_t> adjacent = operations;
    for (const auto& pair : csp.problem().sequential_pairs) {
      if (operations.count(pair.producer.index())) adjacent.insert(pair.consumer.index());
      if (operations.count(pair.consumer.index())) adjacent.insert(pair.producer.index());
    }
    auto variables_of = [&](const std::set<std::size_t>& ops) {
      std::vector<VariableId> result;
      for (std::size_t o : ops) {
        const auto& vars = domains.of_operation[o];
        result.insert(result.end(), vars.begin(), vars.end());
      }
      std::sort(result.begin(), result.end());
      return result;
    };
    std::vector<VariableId> all;
    for (const auto& v : domains.variables) all.push_back(v.id);

    std::vector<std::vector<VariableId>> levels;
    for (auto level : {std::vector<VariableId>(ends.begin(), ends.end()), variables_of(operations),
                       variables_of(adjacent), all}) {
      if (levels.empty() || levels.back() != level) levels.push_back(std::move(level));
    }
    return levels;
  }

  // SOLVECSPLOCAL(T, h, seed): local search from the best plan with the neighbourhood free.
  std::optional<csp::Assignment> solve_local(Run& run, const std::vector<Choice>& choices,
                                             const std::vector<VariableId>& free, bool& stopped) {
    csp::SearchSpec spec;
    spec.free = free;
    spec.given = *run.best();
    spec.stop = run.stop();
    for (const auto& choice : choices) {
      spec.imposed.push_back(run.csp.slot(choice.slot).candidate(choice.candidate).constraint);
    }
    const std::optional<csp::SearchOutcome> outcome = local_search(run, spec);
    if (!outcome) return std::nullopt;
    if (outcome->solved()) return outcome->assignment;
    if (outcome->status == csp::SearchStatus::kStopped) {
      // kBudget from the call's own node budget is a failed attempt, unless the run's stop
      // condition has fired as well (a planner-level budget reads kBudget too).
      const StopReason reason =
          outcome->stop_reason == StopReason::kBudget ? run.stop_reason() : outcome->stop_reason;
      if (reason != StopReason::kNone) {
        stopped = true;
        run.result.stopped_by = reason;
      }
    }
    return std::nullopt;
  }

  // The chosen local search on spec; empty when grasp labels alone refute it.
  std::optional<csp::SearchOutcome> local_search(Run& run, csp::SearchSpec& spec) {
    const auto& model = run.csp.model();
    csp::SearchOutcome outcome;
    if (run.options.local_search == LocalSearch::kMinConflicts) {
      // Min-conflicts cannot prove failure, and without this filter spends its whole budget on
      // combinations whose grasp labels alone already rule them out.
      if (csp::refuted_by_propagation(model, spec, /*labels_only=*/true)) {
        run.count_solver_call(0);
        return std::nullopt;
      }
      spec.node_budget = run.options.min_conflicts_steps_per_variable * spec.free.size();
      outcome = csp::min_conflicts(model, spec, run.rng,
                                   {.random_walk = run.options.min_conflicts_random_walk,
                                    .preference = value_scores_.empty() ? nullptr : &value_scores_,
                                    .align_labels = run.options.align_labels});
    } else if (run.options.local_search == LocalSearch::kDecomposed) {
      spec.label_arc_consistency = run.options.label_arc_consistency;
      outcome = decomposed(run, spec);
    } else {
      spec.label_arc_consistency = run.options.label_arc_consistency;
      outcome = csp::complete_local_search(model, spec, run.rng);
    }
    run.count_solver_call(outcome.stats.nodes);
    return outcome;
  }

  // Tries one combination in every neighbourhood; true when it improved the plan.
  bool try_combination(Run& run, const std::vector<Choice>& choices, std::size_t level,
                       bool& stopped) {
    const auto levels = neighbourhoods(run, choices);
    if (level >= levels.size()) return false;
    auto solution = solve_local(run, choices, levels[level], stopped);
    if (!solution) return false;
    // More transfers is always cheaper with equal costs; with unequal ones it may not be.
    return run.offer(*solution, static_cast<int>(choices.size()));
  }

  static std::size_t max_levels() { return 4; }

  // SOLVETRANSFERCONSTRAINTS(n, best): combinations that extend the transfers already holding
  // come first, then re-routed ones, then all n-combinations; within each group the
  // neighbourhood grows.
  SearchResult solve_transfer_constraints(Run& run, const std::vector<Choice>& holding,
                                          std::size_t n) {
    const auto& slots = run.csp.slots();
    std::set<SlotIndex> held_slots;
    for (const auto& c : holding) held_slots.insert(c.slot);
    std::vector<Choice> extensions;
    for (std::size_t s = 0; s < slots.size(); ++s) {
      if (held_slots.count(SlotIndex(s))) continue;
      for (std::size_t c = 0; c < slots[s].candidates.size(); ++c) {
        extensions.push_back({SlotIndex(s), CandidateIndex(c)});
      }
    }
    bool stopped = false;
    SearchResult found = try_extensions(run, holding, extensions, n, stopped);
    if (found != SearchResult::kExhausted) return found;
    std::set<std::vector<Choice>> rerouted;
    found = try_rerouted(run, holding, extensions, n, rerouted, stopped);
    if (found != SearchResult::kExhausted) return found;
    return try_all_combinations(run, holding, rerouted, n, stopped);
  }

  // One combination in one neighbourhood, once the stop has been checked: kImproved, kStopped,
  // or kExhausted when it failed.
  SearchResult attempt(Run& run, const std::vector<Choice>& choices, std::size_t level,
                       std::size_t n, bool& stopped) {
    run.progress(static_cast<int>(n));
    if (try_combination(run, choices, level, stopped)) return SearchResult::kImproved;
    return stopped ? SearchResult::kStopped : SearchResult::kExhausted;
  }

  // Prioritized: the holding transfers plus one more. Transfers that failed less often in
  // earlier rounds come first: a plan that improves tends to keep its hard transfers hard, and
  // retrying them first would cost a failed local search each before the easy ones. Leaves
  // `extensions` in the order of the last level.
  SearchResult try_extensions(Run& run, const std::vector<Choice>& holding,
                              std::vector<Choice>& extensions, std::size_t n, bool& stopped) {
    for (std::size_t level = 0; level < max_levels(); ++level) {
      std::stable_sort(extensions.begin(), extensions.end(), [&](const Choice& a, const Choice& b) {
        return failures(a, level) < failures(b, level);
      });
      for (const Choice& extension : extensions) {
        if (stopped_now(run, stopped)) return SearchResult::kStopped;
        auto choices = holding;
        choices.push_back(extension);
        std::sort(choices.begin(), choices.end());
        const SearchResult found = attempt(run, choices, level, n, stopped);
        if (found != SearchResult::kExhausted) return found;
        ++failures_[{extension, level}];
      }
    }
    return SearchResult::kExhausted;
  }

  // Re-routed: the holding transfers plus one more, with one holding transfer next to the new
  // one (then two) kept through another input of its producer. A transfer that holds can block
  // the next one by the grasp it carries (that grasp may be impossible to keep in the next
  // operation, where a grasp kept through another input of the same producer is not); these are
  // the closest combinations that change such grasps, which the full enumeration reaches only
  // after most of the other n-combinations. Every combination tried goes into `rerouted`.
  SearchResult try_rerouted(Run& run, const std::vector<Choice>& holding,
                            const std::vector<Choice>& extensions, std::size_t n,
                            std::set<std::vector<Choice>>& rerouted, bool& stopped) {
    for (std::size_t reroutes = 1; reroutes <= run.options.max_reroutes; ++reroutes) {
      for (std::size_t level = 0; level < max_levels(); ++level) {
        for (const Choice& extension : extensions) {
          const SearchResult found =
              try_rerouted_around(run, holding, extension, {reroutes, level, n}, rerouted, stopped);
          if (found != SearchResult::kExhausted) return found;
        }
      }
    }
    return SearchResult::kExhausted;
  }

  struct Reroute {
    std::size_t reroutes = 0;  // holding transfers moved to another producer input
    std::size_t level = 0;     // the neighbourhood
    std::size_t n = 0;         // transfers imposed
  };

  // The holding transfers plus `extension`, with every choice of `reroutes` holding transfers
  // that share an operation with it moved to each of their other candidates.
  SearchResult try_rerouted_around(Run& run, const std::vector<Choice>& holding,
                                   const Choice& extension, const Reroute& how,
                                   std::set<std::vector<Choice>>& rerouted, bool& stopped) {
    const auto& csp = run.csp;
    std::vector<std::size_t> next_to;  // indices into holding
    for (std::size_t h = 0; h < holding.size(); ++h) {
      if (csp.slot(holding[h].slot).candidates.size() > 1 &&
          share_an_operation(run, holding[h].slot, extension.slot)) {
        next_to.push_back(h);
      }
    }
    if (next_to.size() < how.reroutes) return SearchResult::kExhausted;
    for (SubsetCursor which(next_to.size(), how.reroutes); which.valid(); which.advance()) {
      // Every other candidate of each chosen holding transfer.
      std::vector<std::size_t> radices;
      for (std::size_t i : which.subset()) {
        radices.push_back(csp.slot(holding[next_to[i]].slot).candidates.size() - 1);
      }
      for (ProductCursor product(radices); product.valid(); product.advance()) {
        if (stopped_now(run, stopped)) return SearchResult::kStopped;
        auto choices = holding;
        for (std::size_t k = 0; k < how.reroutes; ++k) {
          Choice& held = choices[next_to[which.subset()[k]]];
          const std::size_t other = product.digits()[k];
          held.candidate = CandidateIndex(other < held.candidate.index() ? other : other + 1);
        }
        choices.push_back(extension);
        std::sort(choices.begin(), choices.end());
        rerouted.insert(choices);
        const SearchResult found = attempt(run, choices, how.level, how.n, stopped);
        if (found != SearchResult::kExhausted) return found;
      }
    }
    return SearchResult::kExhausted;
  }

  // All other n-combinations.
  SearchResult try_all_combinations(Run& run, const std::vector<Choice>& holding,
                                    const std::set<std::vector<Choice>>& rerouted, std::size_t n,
                                    bool& stopped) {
    const auto& slots = run.csp.slots();
    for (std::size_t level = 0; level < max_levels(); ++level) {
      for (SubsetCursor subsets(slots.size(), n); subsets.valid(); subsets.advance()) {
        std::vector<std::size_t> radices;
        for (std::size_t s : subsets.subset()) radices.push_back(slots[s].candidates.size());
        for (ProductCursor product(radices); product.valid(); product.advance()) {
          if (stopped_now(run, stopped)) return SearchResult::kStopped;
          std::vector<Choice> choices;
          for (std::size_t i = 0; i < n; ++i) {
            choices.push_back(
                {SlotIndex(subsets.subset()[i]), CandidateIndex(product.digits()[i])});
          }
          if (extends(choices, holding) || rerouted.count(choices) != 0) continue;  // tried above
          const SearchResult found = attempt(run, choices, level, n, stopped);
          if (found != SearchResult::kExhausted) return found;
        }
      }
    }
    return SearchResult::kExhausted;
  }

  static bool share_an_operation(const Run& run, SlotIndex a, SlotIndex b) {
    const auto& pa = run.csp.slot(a).pair;
    const auto& pb = run.csp.slot(b).pair;
    return pa.producer == pb.producer || pa.producer == pb.consumer || pa.consumer == pb.producer ||
           pa.consumer == pb.consumer;
  }

  std::size_t failures(const Choice& choice, std::size_t level) const {
    const auto it = failures_.find({choice, level});
    return it == failures_.end() ? 0 : it->second;
  }

  // How often each transfer failed as the one added to the holding ones, per neighbourhood level.
  std::map<std::pair<Choice, std::size_t>, std::size_t> failures_;

  // Least-constraining scores of the operations' variables, kept from the all-regrasps phase to
  // break ties in min-conflicts; empty unless least_constraining_values is set.
  csp::ValueScores value_scores_;

  // The decomposed search with what the all-regrasps plan needed for tight operations: restarts,
  // and the least-constraining order where it was computed (elsewhere shuffled: equal scores).
  csp::SearchOutcome decomposed(Run& run, csp::SearchSpec spec) {
    const auto& model = run.csp.model();
    spec.value_order = csp::ValueOrder::kShuffled;
    if (!value_scores_.empty()) {
      if (decomposed_scores_.empty()) {
        decomposed_scores_ = value_scores_;
        decomposed_scores_.resize(model.num_variables());
        for (std::size_t x = 0; x < model.num_variables(); ++x) {
          decomposed_scores_[x].resize(model.domain_size(VariableId(x)), 0);
        }
      }
      spec.value_order = csp::ValueOrder::kScored;
      spec.value_scores = &decomposed_scores_;
    }
    return csp::decomposed_search(model, spec, run.rng,
                                  {.restart_nodes = run.options.restart_nodes,
                                   .block_node_budget = std::nullopt,
                                   .cache = &decomposed_cache_});
  }

  // value_scores_ with zeros for the variables it has no scores for (kScored needs them all).
  csp::ValueScores decomposed_scores_;
  // Operations solved for one choice of transfer labels, kept for the whole run.
  csp::DecomposedCache decomposed_cache_;

  static bool extends(const std::vector<Choice>& choices, const std::vector<Choice>& holding) {
    return std::includes(choices.begin(), choices.end(), holding.begin(), holding.end());
  }

  static bool stopped_now(Run& run, bool& stopped) {
    const StopReason reason = run.stop_reason();
    if (reason == StopReason::kNone) return false;
    run.result.stopped_by = reason;
    stopped = true;
    return true;
  }
};

}  // namespace

const PlannerInfo& anytime_planner_info() {
  static const PlannerInfo info{
      .name = kAnytimePlanner,
      .help =
          "Algorithm 1 of the paper: the all-regrasps plan, then more and more transfers "
          "imposed by local search in growing neighbourhoods",
      .anytime = true,
      // Proposition 4.2: with a complete local search, a finished run has tried every
      // combination of one more transfer with the whole CSP free.
      .proves_optimality =
          [](const PlannerOptions& options) {
            return options.local_search != LocalSearch::kMinConflicts;
          },
      .parameters = {"local_search", "min_conflicts_steps", "min_conflicts_walk",
                     "label_arc_consistency", "value_order", "min_conflicts_start", "restart_nodes",
                     "max_reroutes", "min_conflicts_passes"},
      .make = [] { return std::make_unique<AnytimePlanner>(); },
  };
  return info;
}

}  // namespace tenon::planners
