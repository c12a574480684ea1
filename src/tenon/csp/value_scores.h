#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "tenon/core/random.h"
#include "tenon/core/stop.h"
#include "tenon/csp/model.h"

namespace tenon::csp {

// One score per value of every variable, indexed by variable id (empty for unscored variables).
using ValueScores = std::vector<std::vector<std::uint32_t>>;

// Least-constraining-value scores for the given variables: a value's score is the number of
// values, drawn `samples_per_neighbour` at a time from each hard-constrained neighbour among
// `variables`, that it conflicts with. Low scores leave the neighbours the most room, so
// backtracking that tries them first (ValueOrder::kScored) fails less on tight problems. Costs
// sum of domain size x neighbours x samples oracle calls; empty when the stop condition fires.
std::optional<ValueScores> least_constraining_scores(const Model& model,
                                                     std::span<const VariableId> variables,
                                                     std::size_t samples_per_neighbour, Rng& rng,
                                                     const StopConditionPtr& stop);

}  // namespace tenon::csp
