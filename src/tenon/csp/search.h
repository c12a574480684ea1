#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "tenon/core/ids.h"
#include "tenon/core/stop.h"
#include "tenon/csp/assignment.h"
#include "tenon/csp/model.h"

namespace tenon::csp {

enum class ValueOrder {
  kDomain,    // values in increasing ValueId
  kShuffled,  // one random permutation per variable, drawn from the solver's Rng
  // Lowest spec.value_scores first, shuffled among equal scores (see value_scores.h).
  kScored,
};

// A free variable that may take only the values whose label is listed (sorted, no repeats).
struct LabelRestriction {
  VariableId variable;
  std::vector<std::int64_t> labels;
};

// What one solver call may change and must respect.
//
// The free variables get values. Every other variable keeps its value in `given` and acts as a
// unary filter on its free neighbours; a non-free variable unassigned in `given` is absent, and
// the constraints touching it are ignored. Values `given` to free variables are ignored by
// backtracking, preferred first by complete_local_search and the starting point of min_conflicts.
// Imposed soft constraints are enforced as hard equality of labels.
struct SearchSpec {
  std::vector<VariableId> free;
  // Empty means "nothing given"; otherwise one entry per model variable.
  Assignment given;
  std::vector<SoftConstraintId> imposed;
  // Null means never stop.
  StopConditionPtr stop;
  // Backtracking: values tried; min_conflicts: repair steps. Empty means unlimited.
  std::optional<std::uint64_t> node_budget;
  ValueOrder value_order = ValueOrder::kDomain;
  // ValueOrder::kScored: one score per value of every free variable, indexed by variable id; not
  // owned, and must outlive the call.
  const std::vector<std::vector<std::uint32_t>>* value_scores = nullptr;
  // Backtracking: besides forward checking, keep every imposed soft constraint between two
  // unassigned free variables arc consistent (a value stays only while the other end has a live
  // value with its label). Off is plain MRV with forward checking, the paper's solver.
  bool label_arc_consistency = false;
  // Backtracking and complete_local_search: each listed free variable keeps only the values with
  // an allowed label (at most one entry per variable). Min-conflicts and enumerate_solutions
  // reject a spec with restrictions.
  std::vector<LabelRestriction> label_restrictions;
};

enum class SearchStatus {
  kSolved,  // the assignment satisfies every hard and imposed constraint among present variables
  kInfeasible,  // proven: no assignment of the free variables does
  kStopped,     // gave up; stop_reason says why (kBudget when the node budget ran out)
};

std::string_view to_string(SearchStatus status);

struct SearchStats {
  std::uint64_t nodes = 0;          // values tried (backtracking) or repair steps (min_conflicts)
  std::uint64_t backtracks = 0;     // variables whose values were all refuted
  std::uint64_t oracle_checks = 0;  // calls to ConflictOracle::consistent
};

struct SearchOutcome {
  SearchStatus status = SearchStatus::kStopped;
  StopReason stop_reason = StopReason::kNone;  // kCompleted unless stopped
  // Solved: the solution (given values of non-free variables kept). Stopped: min_conflicts gives
  // the assignment with the fewest conflicts it met, backtracking the given assignment.
  // Infeasible: the given assignment.
  Assignment assignment;
  SearchStats stats;

  [[nodiscard]] bool solved() const { return status == SearchStatus::kSolved; }
};

}  // namespace tenon::csp
