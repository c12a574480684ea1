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

// A transfer constraint chosen for imposition: slot index and candidate index.
struct Choice {
  std::size_t slot = 0;
  std::size_t candidate = 0;
  auto operator<=>(const Choice&) const = default;
};

class AnytimePlanner final : public Planner {
 public:
  std::string_view name() const override { return "anytime"; }
  bool is_anytime() const override { return true; }
  bool proves_optimality(const PlannerOptions& options) const override {
    return options.local_search != LocalSearch::kMinConflicts;
  }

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
      // search that proves no plan has fewer regrasps (Proposition 4.2). Min-conflicts proves
      // nothing, and a new pass draws new random choices, so it goes on while passes are left.
      if (run.options.local_search != LocalSearch::kMinConflicts) {
        run.result.optimal = true;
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
    const auto& model = run.csp.model();
    csp::Assignment plan(model.num_variables());
    const auto& problem = run.csp.problem();
    for (std::size_t o = 0; o < problem.operations.size(); ++o) {
      csp::SearchSpec spec;
      spec.free = run.csp.operation_variables(OperationId(o));
      spec.stop = run.stop();
      spec.value_order = csp::ValueOrder::kShuffled;
      // Least-constraining scores cost more than an easy operation's whole search, so they are
      // computed only once the first, shuffled attempt has run out of nodes. They go straight into
      // value_scores_, which min-conflicts uses later.
      const auto order_by_scores = [&]() {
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
      };
      const bool least_constraining = run.options.least_constraining_values;
      if (least_constraining && run.options.restart_nodes == 0 && !order_by_scores()) return false;
      // Restarts with a fresh value order and a doubling node budget: a tight operation (five
      // robots around one cell) can leave one value order stuck for minutes where another
      // succeeds at once. The budget grows without bound, so the search stays complete.
      csp::SearchOutcome outcome;
      for (std::uint64_t budget = run.options.restart_nodes;; budget *= 2) {
        spec.node_budget = budget == 0 ? std::nullopt : std::optional<std::uint64_t>(budget);
        outcome = csp::backtracking(model, spec, run.rng);
        ++run.result.solver_calls;
        if (budget == 0 || outcome.status != csp::SearchStatus::kStopped ||
            outcome.stop_reason != StopReason::kBudget) {
          break;
        }
        // New scores from new samples at every restart: one unlucky sample can rank a whole
        // region of the cell badly, and reshuffling among equal scores would not undo that.
        if (least_constraining && !order_by_scores()) return false;
      }
      if (outcome.status == csp::SearchStatus::kInfeasible) {
        run.result.status = PlannerResult::Status::kInfeasible;
        run.result.infeasible_reason =
            "operation " + problem.operations[o].name + ": no collision-free assignment of its " +
            std::to_string(spec.free.size()) + " robots exists at this resolution";
        return false;
      }
      if (outcome.status == csp::SearchStatus::kStopped) {
        run.result.stopped_by = outcome.stop_reason;
        return false;
      }
      for (VariableId x : spec.free) plan.assign(x, outcome.assignment.value(x));
      run.progress(0);
    }
    run.offer(plan, 0);
    return true;
  }

  // The transfers that hold in the best plan, one candidate per slot.
  static std::vector<Choice> holding_choices(const Run& run) {
    std::vector<Choice> holding;
    const auto via = run.csp.transfers(*run.best());
    for (std::size_t s = 0; s < via.size(); ++s) {
      if (via[s] >= 0) holding.push_back({s, static_cast<std::size_t>(via[s])});
    }
    return holding;
  }

  // Neighbourhoods from small to the whole graph: the constrained variables; their operations;
  // those and the operations adjacent to them; everything. Levels equal to the previous are left out.
  static std::vector<std::vector<VariableId>> neighbourhoods(const Run& run,
                                                             const std::vector<Choice>& choices) {
    const auto& csp = run.csp;
    const auto& domains = csp.domains();
    std::set<VariableId> ends;
    std::set<std::size_t> operations;
    for (const auto& choice : choices) {
      const auto& slot = csp.slots()[choice.slot];
      const auto& candidate = slot.candidates[choice.candidate];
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
                                                    const std::vector<VariableId>& free,
                                                    bool& stopped) {
    const auto& csp = run.csp;
    csp::SearchSpec spec;
    spec.free = free;
    spec.given = *run.best();
    spec.stop = run.stop();
    for (const auto& choice : choices) {
      spec.imposed.push_back(csp.slots()[choice.slot].candidates[choice.candidate].constraint);
    }
    csp::SearchOutcome outcome;
    if (run.options.local_search == LocalSearch::kMinConflicts) {
      // Min-conflicts cannot prove failure, and without this filter spends its whole budget on
      // combinations whose grasp labels alone already rule them out.
      if (csp::refuted_by_propagation(csp.model(), spec, /*labels_only=*/true)) {
        ++run.result.solver_calls;
        return std::nullopt;
      }
      spec.node_budget = run.options.min_conflicts_steps_per_variable * free.size();
      outcome = csp::min_conflicts(csp.model(), spec, run.rng,
                                   {.random_walk = run.options.min_conflicts_random_walk,
                                    .preference = value_scores_.empty() ? nullptr : &value_scores_,
                                    .align_labels = run.options.align_labels});
    } else if (run.options.local_search == LocalSearch::kDecomposed) {
      spec.label_arc_consistency = run.options.label_arc_consistency;
      outcome = decomposed(run, spec);
    } else {
      spec.label_arc_consistency = run.options.label_arc_consistency;
      outcome = csp::complete_local_search(csp.model(), spec, run.rng);
    }
    ++run.result.solver_calls;
    if (outcome.solved()) return outcome.assignment;
    if (outcome.status == csp::SearchStatus::kStopped && outcome.stop_reason != StopReason::kBudget) {
      stopped = true;
      run.result.stopped_by = outcome.stop_reason;
    }
    return std::nullopt;
  }

  // Tries one combination in every neighbourhood; true when it improved the plan.
  bool try_combination(Run& run, const std::vector<Choice>& choices, std::size_t level,
                              bool& stopped) {
    const auto levels = neighbourhoods(run, choices);
    if (level >= levels.size()) return false;
    auto solution = solve_local(run, choices, levels[level], stopped);
    if (!solution) return false;
    run.offer(*solution, static_cast<int>(choices.size()));
    return true;
  }

  static std::size_t max_levels() { return 4; }

  // SOLVETRANSFERCONSTRAINTS(n, best): combinations that extend the transfers already holding
  // come first, then all n-combinations; within each group the neighbourhood grows.
  SearchResult solve_transfer_constraints(Run& run, const std::vector<Choice>& holding,
                                          std::size_t n) {
    const auto& slots = run.csp.slots();
    std::set<std::size_t> held_slots;
    for (const auto& c : holding) held_slots.insert(c.slot);
    bool stopped = false;

    // Prioritized: the holding transfers plus one more. Transfers that failed less often in
    // earlier rounds come first: a plan that improves tends to keep its hard transfers hard, and
    // retrying them first would cost a failed local search each before the easy ones.
    std::vector<Choice> extensions;
    for (std::size_t s = 0; s < slots.size(); ++s) {
      if (held_slots.count(s)) continue;
      for (std::size_t c = 0; c < slots[s].candidates.size(); ++c) extensions.push_back({s, c});
    }
    for (std::size_t level = 0; level < max_levels(); ++level) {
      std::stable_sort(extensions.begin(), extensions.end(), [&](const Choice& a, const Choice& b) {
        return failures(a, level) < failures(b, level);
      });
      for (const Choice& extension : extensions) {
        if (stopped_now(run, stopped)) return SearchResult::kStopped;
        auto choices = holding;
        choices.push_back(extension);
        std::sort(choices.begin(), choices.end());
        run.progress(static_cast<int>(n));
        if (try_combination(run, choices, level, stopped)) return SearchResult::kImproved;
        if (stopped) return SearchResult::kStopped;
        ++failures_[{extension, level}];
      }
    }
    // Re-routed: the holding transfers plus one more, with one holding transfer next to the new
    // one (then two) kept through another input of its producer. A transfer that holds can block
    // the next one by the grasp it carries (on Grid-2x2, the grid kept by its anchor plate cannot
    // be held the same way one row down, while the grid kept by a cell wall can); these are the
    // closest combinations that change such grasps, which the full enumeration below reaches only
    // after most of the other n-combinations.
    std::set<std::vector<Choice>> rerouted;
    for (std::size_t reroutes = 1; reroutes <= run.options.max_reroutes; ++reroutes) {
      for (std::size_t level = 0; level < max_levels(); ++level) {
        for (const Choice& extension : extensions) {
          std::vector<std::size_t> next_to;  // indices into holding
          for (std::size_t h = 0; h < holding.size(); ++h) {
            if (slots[holding[h].slot].candidates.size() > 1 &&
                share_an_operation(run, holding[h].slot, extension.slot)) {
              next_to.push_back(h);
            }
          }
          if (next_to.size() < reroutes) continue;
          for (SubsetCursor which(next_to.size(), reroutes); which.valid(); which.advance()) {
            // Every other candidate of each chosen holding transfer.
            std::vector<std::size_t> radices;
            for (std::size_t i : which.subset()) {
              radices.push_back(slots[holding[next_to[i]].slot].candidates.size() - 1);
            }
            for (ProductCursor product(radices); product.valid(); product.advance()) {
              if (stopped_now(run, stopped)) return SearchResult::kStopped;
              auto choices = holding;
              for (std::size_t k = 0; k < reroutes; ++k) {
                Choice& held = choices[next_to[which.subset()[k]]];
                const std::size_t other = product.digits()[k];
                held.candidate = other < held.candidate ? other : other + 1;
              }
              choices.push_back(extension);
              std::sort(choices.begin(), choices.end());
              rerouted.insert(choices);
              run.progress(static_cast<int>(n));
              if (try_combination(run, choices, level, stopped)) return SearchResult::kImproved;
              if (stopped) return SearchResult::kStopped;
            }
          }
        }
      }
    }
    // All other n-combinations.
    for (std::size_t level = 0; level < max_levels(); ++level) {
      for (SubsetCursor subsets(slots.size(), n); subsets.valid(); subsets.advance()) {
        std::vector<std::size_t> radices;
        for (std::size_t s : subsets.subset()) radices.push_back(slots[s].candidates.size());
        for (ProductCursor product(radices); product.valid(); product.advance()) {
          if (stopped_now(run, stopped)) return SearchResult::kStopped;
          std::vector<Choice> choices;
          for (std::size_t i = 0; i < n; ++i) {
            choices.push_back({subsets.subset()[i], product.digits()[i]});
          }
          if (extends(choices, holding) || rerouted.count(choices) != 0) continue;  // tried above
          run.progress(static_cast<int>(n));
          if (try_combination(run, choices, level, stopped)) return SearchResult::kImproved;
          if (stopped) return SearchResult::kStopped;
        }
      }
    }
    return SearchResult::kExhausted;
  }

  static bool share_an_operation(const Run& run, std::size_t a, std::size_t b) {
    const auto& pa = run.csp.slots()[a].pair;
    const auto& pb = run.csp.slots()[b].pair;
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

std::unique_ptr<Planner> make_anytime_planner() { return std::make_unique<AnytimePlanner>(); }

}  // namespace tenon::planners
