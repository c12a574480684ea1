#pragma once

#include "tenon/core/random.h"
#include "tenon/csp/model.h"
#include "tenon/csp/search.h"

namespace tenon::csp {

// Complete backtracking search with forward checking.
//
// Variables are chosen by minimum remaining values (ties: more constraints to other free
// variables, then lower id); after each assignment the live values of the free neighbours are
// pruned, by label for imposed soft constraints (through the model's label index, no oracle
// calls) and then by the hard constraints' oracles. Values are tried in spec.value_order; the Rng
// is used only to shuffle. Returns kSolved, kInfeasible (proven) or kStopped (stop condition, or
// kBudget once spec.node_budget values have been tried). Same spec and seed, same outcome.
SearchOutcome backtracking(const Model& model, const SearchSpec& spec, Rng& rng);

// Whether propagation before any search proves spec infeasible: the fixed variables' own
// constraints, the labels the imposed constraints demand of their free ends, label arc consistency
// among the free variables and forward checking from the fixed values. True is a proof; false
// proves nothing. With labels_only, the hard constraints are left out and no oracle is called: it
// is then true exactly when the spec without its hard constraints has no solution, a cheap sound
// filter for incomplete solvers, in time linear in the free variables' label counts.
bool refuted_by_propagation(const Model& model, const SearchSpec& spec, bool labels_only);

// Complete local search (the variant of Proposition 4.2): backtracking over the neighbourhood
// spec.free with every other variable fixed, trying each free variable's given value first so
// that a solution close to the given one is found first. If the given values already satisfy
// everything, they come back after one node per free variable.
SearchOutcome complete_local_search(const Model& model, const SearchSpec& spec, Rng& rng);

}  // namespace tenon::csp
