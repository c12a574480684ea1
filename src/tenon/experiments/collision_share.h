#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tenon/domain/domain.h"
#include "tenon/scene/problem.h"

namespace tenon::experiments {

// How tight an operation is: of the pairs of robot configurations two of its variables can take,
// the share that puts the two robots in collision. Estimated from uniformly sampled value pairs
// (with the robot-robot collision query the planners use), per pair of variables.
struct OperationTightness {
  std::string operation;
  int variables = 0;
  std::uint64_t pairs_sampled = 0;
  std::uint64_t pairs_colliding = 0;
  [[nodiscard]] double share() const {
    return pairs_sampled == 0
               ? 0.0
               : static_cast<double>(pairs_colliding) / static_cast<double>(pairs_sampled);
  }
};

struct TightnessReport {
  std::vector<OperationTightness> operations;  // operations with two or more inputs only
  [[nodiscard]] std::uint64_t pairs_sampled() const;
  [[nodiscard]] std::uint64_t pairs_colliding() const;
  // Over all sampled pairs of all operations.
  [[nodiscard]] double share() const;
  [[nodiscard]] double min_share() const;
  [[nodiscard]] double max_share() const;
};

// Samples `samples_per_variable_pair` value pairs for every two variables of every operation with
// two or more inputs. Deterministic for a seed.
TightnessReport measure_tightness(const scene::Problem& problem, const domain::Domains& domains,
                                  std::uint64_t samples_per_variable_pair, std::uint64_t seed);

}  // namespace tenon::experiments
