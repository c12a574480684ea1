#include "tenon/experiments/collision_share.h"

#include <algorithm>

#include "tenon/core/random.h"
#include "tenon/domain/robot_collision.h"

namespace tenon::experiments {

std::uint64_t TightnessReport::pairs_sampled() const {
  std::uint64_t total = 0;
  for (const auto& op : operations) total += op.pairs_sampled;
  return total;
}

std::uint64_t TightnessReport::pairs_colliding() const {
  std::uint64_t total = 0;
  for (const auto& op : operations) total += op.pairs_colliding;
  return total;
}

double TightnessReport::share() const {
  const auto sampled = pairs_sampled();
  return sampled == 0 ? 0.0 : static_cast<double>(pairs_colliding()) / static_cast<double>(sampled);
}

double TightnessReport::min_share() const {
  double low = 1.0;
  for (const auto& op : operations) low = std::min(low, op.share());
  return operations.empty() ? 0.0 : low;
}

double TightnessReport::max_share() const {
  double high = 0.0;
  for (const auto& op : operations) high = std::max(high, op.share());
  return high;
}

TightnessReport measure_tightness(const scene::Problem& problem, const domain::Domains& domains,
                                  std::uint64_t samples_per_variable_pair, std::uint64_t seed) {
  TightnessReport report;
  domain::RobotCollisionQuery query(domains, *problem.team.model);
  Rng rng(seed);
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    const auto& variables = domains.of_operation[o];
    if (variables.size() < 2) continue;
    OperationTightness entry;
    entry.operation = problem.operations[o].name;
    entry.variables = static_cast<int>(variables.size());
    for (std::size_t i = 0; i < variables.size(); ++i) {
      for (std::size_t j = i + 1; j < variables.size(); ++j) {
        const auto& x = domains.variable(variables[i]);
        const auto& y = domains.variable(variables[j]);
        if (x.values.empty() || y.values.empty()) continue;
        for (std::uint64_t k = 0; k < samples_per_variable_pair; ++k) {
          const ValueId u(rng.index(x.values.size()));
          const ValueId v(rng.index(y.values.size()));
          ++entry.pairs_sampled;
          if (query.collide_uncached(x.id, u, y.id, v)) ++entry.pairs_colliding;
        }
      }
    }
    report.operations.push_back(entry);
  }
  return report;
}

}  // namespace tenon::experiments
