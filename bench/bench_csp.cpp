// Backtracking and min-conflicts on random binary CSPs of the size of a few assembly operations,
// and on grasp-like operations: few variables, thousands of values, labels shared along transfers.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "tenon/core/random.h"
#include "tenon/csp/backtracking.h"
#include "tenon/csp/min_conflicts.h"

namespace tenon::csp {
namespace {

// Allowed pairs drawn once and kept in a table, like a memoized collision oracle after warm-up.
class RandomTableOracle final : public ConflictOracle {
 public:
  RandomTableOracle(std::size_t variables, std::size_t values, double tightness, Rng& rng)
      : variables_(variables), values_(values), allowed_(variables * variables * values * values) {
    for (auto& cell : allowed_) cell = rng.uniform() >= tightness ? 1 : 0;
  }
  bool consistent(VariableId x, ValueId u, VariableId y, ValueId v) override {
    const std::size_t pair = x.index() * variables_ + y.index();
    return allowed_[(pair * values_ + u.index()) * values_ + v.index()] != 0;
  }

 private:
  std::size_t variables_;
  std::size_t values_;
  std::vector<char> allowed_;
};

struct Instance {
  Model model;
  SearchSpec spec;
};

Instance random_instance(std::size_t variables, std::size_t values, double density,
                         double tightness, std::uint64_t seed) {
  Rng rng(seed);
  Instance instance;
  auto oracle = std::make_shared<RandomTableOracle>(variables, values, tightness, rng);
  for (std::size_t i = 0; i < variables; ++i) {
    std::vector<std::int64_t> labels(values);
    for (auto& label : labels) label = static_cast<std::int64_t>(rng.below(8));
    instance.spec.free.push_back(instance.model.add_variable(std::move(labels)));
  }
  for (std::size_t i = 0; i < variables; ++i) {
    for (std::size_t j = i + 1; j < variables; ++j) {
      if (rng.uniform() < density) {
        instance.model.add_hard_constraint(VariableId(i), VariableId(j), oracle);
      }
    }
  }
  return instance;
}

void report(benchmark::State& state, const SearchOutcome& outcome) {
  state.counters["solved"] = outcome.solved() ? 1 : 0;
  state.counters["nodes"] = static_cast<double>(outcome.stats.nodes);
  state.counters["checks"] = static_cast<double>(outcome.stats.oracle_checks);
}

void BM_BacktrackingRandom(benchmark::State& state) {
  const auto variables = static_cast<std::size_t>(state.range(0));
  const double tightness = static_cast<double>(state.range(1)) / 100.0;
  Instance instance = random_instance(variables, 20, 0.3, tightness, 42);
  instance.spec.node_budget = 1'000'000;
  for (auto _ : state) {
    Rng rng(1);
    const SearchOutcome outcome = backtracking(instance.model, instance.spec, rng);
    benchmark::DoNotOptimize(outcome.stats.nodes);
    report(state, outcome);
  }
}
BENCHMARK(BM_BacktrackingRandom)
    ->ArgNames({"vars", "tight%"})
    ->Args({40, 30})
    ->Args({40, 45})
    ->Args({40, 55})
    ->Unit(benchmark::kMillisecond);

void BM_MinConflictsRandom(benchmark::State& state) {
  const auto variables = static_cast<std::size_t>(state.range(0));
  const double tightness = static_cast<double>(state.range(1)) / 100.0;
  const MinConflictsOptions options{.random_walk = static_cast<double>(state.range(2)) / 100.0};
  Instance instance = random_instance(variables, 20, 0.3, tightness, 42);
  instance.spec.node_budget = 20'000;
  for (auto _ : state) {
    Rng rng(1);
    const SearchOutcome outcome = min_conflicts(instance.model, instance.spec, rng, options);
    benchmark::DoNotOptimize(outcome.stats.nodes);
    report(state, outcome);
  }
}
BENCHMARK(BM_MinConflictsRandom)
    ->ArgNames({"vars", "tight%", "walk%"})
    ->Args({40, 30, 0})
    ->Args({40, 30, 5})
    ->Args({40, 45, 0})
    ->Args({40, 45, 5})
    ->Unit(benchmark::kMillisecond);

// Four robots on one operation, 1000 configurations each, every pair constrained; then the same
// with an imposed transfer (equal labels) from a fixed variable of the previous operation.
Instance grasp_like_operation(bool with_transfer) {
  Instance instance = random_instance(4, 1000, 1.0, 0.5, 7);
  if (with_transfer) {
    std::vector<std::int64_t> labels(1000);
    for (std::size_t v = 0; v < labels.size(); ++v) labels[v] = static_cast<std::int64_t>(v % 8);
    const VariableId previous = instance.model.add_variable(std::move(labels));
    instance.spec.imposed.push_back(
        instance.model.add_soft_constraint(previous, VariableId(std::size_t{0})));
    instance.spec.given = Assignment(instance.model.num_variables());
    instance.spec.given.assign(previous, ValueId(std::size_t{3}));
  }
  return instance;
}

void BM_BacktrackingGraspLike(benchmark::State& state) {
  Instance instance = grasp_like_operation(state.range(0) != 0);
  for (auto _ : state) {
    Rng rng(1);
    const SearchOutcome outcome = backtracking(instance.model, instance.spec, rng);
    benchmark::DoNotOptimize(outcome.stats.nodes);
    report(state, outcome);
  }
}
BENCHMARK(BM_BacktrackingGraspLike)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_MinConflictsGraspLike(benchmark::State& state) {
  Instance instance = grasp_like_operation(state.range(0) != 0);
  instance.spec.node_budget = 1000;
  for (auto _ : state) {
    Rng rng(1);
    const SearchOutcome outcome = min_conflicts(instance.model, instance.spec, rng);
    benchmark::DoNotOptimize(outcome.stats.nodes);
    report(state, outcome);
  }
}
BENCHMARK(BM_MinConflictsGraspLike)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tenon::csp
BENCHMARK_MAIN();
