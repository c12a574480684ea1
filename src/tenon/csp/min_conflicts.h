#pragma once

#include "tenon/core/random.h"
#include "tenon/csp/model.h"
#include "tenon/csp/search.h"

namespace tenon::csp {

struct MinConflictsOptions {
  // Probability that a step gives the variable a uniformly random value instead of a
  // fewest-conflicts one. 0 is the plain algorithm (the paper's); a few percent lets it leave
  // local minima in which it otherwise stays until the budget runs out.
  double random_walk = 0.0;
  // Optional preference among a variable's fewest-conflicts values: the lowest score wins, ties
  // broken at random (e.g. least_constraining_scores, so that a repair leaves the neighbours the
  // most room). Indexed by variable id; a variable with no scores has no preference. Not owned.
  const std::vector<std::vector<std::uint32_t>>* preference = nullptr;
  // Before the first step, every class of free variables that the imposed constraints join and
  // whose members disagree on their label takes one label: the one a fixed neighbour demands,
  // else the label all members can take whose values with the fewest hard conflicts have the
  // fewest in sum (ties at random); each member that carries another label moves to its value of
  // that label with the fewest conflicts. A step
  // changes one variable, so without this a grasp to be held through a chain of operations
  // changes member by member, each change undone by the conflicts it causes in its operation.
  bool align_labels = false;
};

// Min-conflicts repair (Minton et al.), the paper's local search.
//
// Starts from the values given to the free variables (aligned first, with align_labels); a free
// variable given no value first gets one with the fewest conflicts with the values present so
// far. Each step then picks a conflicted free variable uniformly at random and gives it a value
// with the fewest conflicts (hard constraints and imposed soft constraints to present variables),
// ties broken at random. Returns
// kSolved when nothing is in conflict, kInfeasible when a free variable has an empty domain or the
// fixed variables already break a constraint among themselves, and kStopped otherwise: kBudget
// after spec.node_budget steps, or the stop condition's reason. Incomplete: kStopped proves
// nothing. Same spec and seed, same outcome.
SearchOutcome min_conflicts(const Model& model, const SearchSpec& spec, Rng& rng,
                            MinConflictsOptions options = {});

}  // namespace tenon::csp
