#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace tenon::planners {

enum class LocalSearch {
  kMinConflicts,  // the paper's choice: fast, greedy, may miss improvements
  kComplete,      // backtracking in the neighbourhood: Algorithm 1 becomes optimal (Prop. 4.2)
  // Also complete, but the neighbourhood is solved operation by operation: fixing the label a
  // chain of transfers carries decouples the operations it joins (csp::decomposed_search).
  kDecomposed,
};

std::string_view to_string(LocalSearch local_search);

// Options of every planner, with their defaults. Each planner reads the ones it needs; the planner
// registry (parameters.h) describes every field, so that flags, plan files and the bench list
// them without code of their own.
struct PlannerOptions {
  std::uint64_t seed = 1;
  LocalSearch local_search = LocalSearch::kMinConflicts;
  // Repair steps allowed per min-conflicts call, per free variable of its neighbourhood.
  std::uint64_t min_conflicts_steps_per_variable = 50;
  // Probability of a random-walk step in min-conflicts; 0 is the paper's plain algorithm, which
  // can stay in a local minimum for a whole run, one transfer short of the optimum.
  double min_conflicts_random_walk = 0.02;
  // Anytime with min-conflicts: how many times all n-combinations are tried for one n before the
  // planner gives up on fewer regrasps (each pass draws new random choices). The stop condition
  // usually ends the run first; 1 is the paper's single pass.
  std::uint64_t min_conflicts_passes = 16;
  // Backtracking (naive; anytime with complete local search) also keeps the imposed transfer
  // constraints arc consistent on grasp labels. Off is the paper's MRV with forward checking.
  bool label_arc_consistency = false;
  // Anytime's all-regrasps plan: each operation's backtracking restarts with a new value order
  // after this many nodes, the budget doubling at every restart. 0: no restarts.
  std::uint64_t restart_nodes = 32;
  // Anytime: each operation's backtracking for the all-regrasps plan tries first the
  // configurations that collide with the fewest sampled configurations of the operation's other
  // robots, and min-conflicts prefers them among its fewest-conflicts values. Off: values in a
  // random order (the paper names no order).
  bool least_constraining_values = true;
  // Anytime: before all n-combinations, the holding transfers plus one more with up to this many
  // holding transfers next to the new one kept through another input of their producer
  // ("re-routed"). 0: off, the paper's order.
  std::size_t max_reroutes = 2;
  // Anytime with min-conflicts: each call starts from the best plan with every chain of imposed
  // transfers moved onto one grasp at once (csp::MinConflictsOptions::align_labels). Off: the
  // paper's start, the best plan as it is.
  bool align_labels = true;
  // Exact: the anytime planner (with min-conflicts, whatever local_search says) runs first, with
  // this many passes over the n-combinations of one n before it gives up (min_conflicts_passes);
  // its plans are the ones to beat and seed the elimination. 0: off, the elimination starts from
  // every operation solved alone.
  std::uint64_t warm_start_passes = 2;
  // Exact: the warm start also gives up once it has answered this many times as many collision
  // questions since its last better plan as it had up to that plan, a question answered from the
  // memo counting a quarter. 0: no such limit. On Grid-4x4
  // min-conflicts finds one plan short of each row change within a minute and nothing better for
  // ten, where the search for a plan keeping every transfer finds one in a few minutes; on
  // Grid-3x3 and the staircases the warm start's own last plans come later than such a limit
  // would let them, so it is off unless asked for.
  std::uint64_t warm_start_patience = 0;
  // Threads of the planners that use several (exact); 0: one per hardware core. The result does
  // not depend on it, so it is not recorded with the other options.
  int threads = 0;
};

}  // namespace tenon::planners
