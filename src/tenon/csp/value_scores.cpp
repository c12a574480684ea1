#include "tenon/csp/value_scores.h"

#include <algorithm>

#include "tenon/csp/search_problem.h"

namespace tenon::csp {

std::optional<ValueScores> least_constraining_scores(const Model& model,
                                                     std::span<const VariableId> variables,
                                                     std::size_t samples_per_neighbour, Rng& rng,
                                                     const StopConditionPtr& stop) {
  ValueScores scores(model.num_variables());
  std::vector<char> scored(model.num_variables(), 0);
  for (VariableId x : variables) scored.at(x.index()) = 1;
  detail::StopPoller poller(stop);
  if (poller.poll()) return std::nullopt;

  struct Sample {
    HardConstraintId constraint;
    ValueId value;
  };
  for (VariableId x : variables) {
    std::vector<Sample> samples;
    for (const Neighbour& neighbour : model.neighbours(x)) {
      if (scored[neighbour.variable.index()] == 0) continue;
      const std::size_t size = model.domain_size(neighbour.variable);
      if (size == 0) continue;
      for (std::size_t i = 0; i < samples_per_neighbour; ++i) {
        samples.push_back({neighbour.constraint, ValueId(rng.index(size))});
      }
    }
    auto& score = scores[x.index()];
    score.assign(model.domain_size(x), 0);
    for (std::size_t v = 0; v < score.size(); ++v) {
      for (const Sample& sample : samples) {
        if (!model.consistent(sample.constraint, x, ValueId(v), sample.value)) ++score[v];
        if (poller.tick()) return std::nullopt;
      }
    }
  }
  return scores;
}

}  // namespace tenon::csp
