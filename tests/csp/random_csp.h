#pragma once

// Small random CSPs backed by explicit tables, with a brute-force judge that reads the tables
// directly (not through the model), so the solvers and the library's enumerator are checked
// against an independent oracle.

#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "tenon/core/random.h"
#include "tenon/csp/model.h"
#include "tenon/csp/search.h"

namespace tenon::csp::testing {

// A real table-backed oracle that counts its calls and insists on the model's argument order.
class TableOracle final : public ConflictOracle {
 public:
  void set_table(VariableId x, VariableId y, std::size_t size_y, std::vector<char> allowed) {
    tables_[{x, y}] = {size_y, std::move(allowed)};
  }
  bool consistent(VariableId x, ValueId u, VariableId y, ValueId v) override {
    ++calls_;
    const auto it = tables_.find({x, y});
    if (it == tables_.end()) {
      ADD_FAILURE() << "oracle asked about (" << x << ", " << y << "), which is no constraint in "
                    << "that order";
      return false;
    }
    return it->second.allowed.at(u.index() * it->second.size_y + v.index()) != 0;
  }
  [[nodiscard]] std::uint64_t calls() const { return calls_; }

 private:
  struct Table {
    std::size_t size_y = 0;
    std::vector<char> allowed;
  };
  std::map<std::pair<VariableId, VariableId>, Table> tables_;
  std::uint64_t calls_ = 0;
};

struct RandomCspShape {
  int min_variables = 1;
  int max_variables = 7;
  int min_domain = 1;
  int max_domain = 6;
  double min_density = 0.2;  // chance that two variables share a hard constraint
  double max_density = 0.9;
  double min_tightness = 0.05;  // chance that a pair of values is forbidden
  double max_tightness = 0.6;
};

struct RandomCsp {
  struct Edge {
    std::size_t x = 0;
    std::size_t y = 0;
    std::vector<char> allowed;  // allowed[u * domain[y] + v]
  };
  struct Soft {
    std::size_t x = 0;
    std::size_t y = 0;
  };

  Model model;
  std::shared_ptr<TableOracle> oracle = std::make_shared<TableOracle>();
  SearchSpec spec;

  // The same instance as plain data, for the judge.
  std::vector<std::size_t> domain;
  std::vector<std::vector<std::int64_t>> labels;
  std::vector<Edge> edges;
  std::vector<Soft> soft;
  std::vector<char> is_free;
  std::vector<int> given;  // -1: unassigned
  std::vector<std::size_t> imposed;

  [[nodiscard]] bool present(std::size_t x) const { return is_free[x] != 0 || given[x] >= 0; }

  // Whether `a` solves the spec: free variables assigned, others as given, and every hard and
  // imposed soft constraint between present variables holds.
  [[nodiscard]] bool solves(const Assignment& a) const {
    if (a.size() != domain.size()) return false;
    std::vector<int> value(domain.size(), -1);
    for (std::size_t x = 0; x < domain.size(); ++x) {
      const ValueId v = a.value(VariableId(x));
      value[x] = v.valid() ? v.value() : -1;
      if (is_free[x] != 0) {
        if (value[x] < 0 || static_cast<std::size_t>(value[x]) >= domain[x]) return false;
      } else if (value[x] != given[x]) {
        return false;
      }
    }
    return holds(value);
  }

  // Solutions by enumerating the free variables' values straight from the tables.
  [[nodiscard]] std::size_t count_solutions() const {
    std::vector<std::size_t> free;
    std::vector<int> value(given);
    for (std::size_t x = 0; x < domain.size(); ++x) {
      if (is_free[x] != 0) {
        if (domain[x] == 0) return 0;
        free.push_back(x);
        value[x] = 0;
      }
    }
    std::size_t count = 0;
    while (true) {
      if (holds(value)) ++count;
      std::size_t i = free.size();
      while (i > 0) {
        const std::size_t x = free[i - 1];
        if (static_cast<std::size_t>(++value[x]) < domain[x]) break;
        value[x] = 0;
        --i;
      }
      if (i == 0) return count;
    }
  }

 private:
  [[nodiscard]] bool holds(const std::vector<int>& value) const {
    for (const Edge& e : edges) {
      if (!present(e.x) || !present(e.y)) continue;
      const auto u = static_cast<std::size_t>(value[e.x]);
      const auto v = static_cast<std::size_t>(value[e.y]);
      if (e.allowed[u * domain[e.y] + v] == 0) return false;
    }
    for (std::size_t c : imposed) {
      const Soft& s = soft[c];
      if (!present(s.x) || !present(s.y)) continue;
      if (labels[s.x][static_cast<std::size_t>(value[s.x])] !=
          labels[s.y][static_cast<std::size_t>(value[s.y])]) {
        return false;
      }
    }
    return true;
  }
};

// A complete solver's outcome against the brute-force count of solutions: solved, completed and
// really a solution when there are solutions; otherwise infeasible, with the given values back.
// Counts the instance as satisfiable or infeasible. Call through ASSERT_NO_FATAL_FAILURE.
inline void expect_complete_answer(const RandomCsp& csp, const SearchOutcome& outcome,
                                   std::size_t count, int& satisfiable, int& infeasible) {
  if (count > 0) {
    ++satisfiable;
    ASSERT_EQ(outcome.status, SearchStatus::kSolved);
    EXPECT_EQ(outcome.stop_reason, StopReason::kCompleted);
    ASSERT_TRUE(csp.solves(outcome.assignment));
  } else {
    ++infeasible;
    ASSERT_EQ(outcome.status, SearchStatus::kInfeasible);
    EXPECT_EQ(outcome.assignment, csp.spec.given);
  }
}

// A random instance: random sizes, constraint density and tightness, labels, soft constraints,
// free/fixed/absent split and imposed subset, all drawn from `rng`.
inline std::unique_ptr<RandomCsp> make_random_csp(Rng& rng, RandomCspShape shape = {}) {
  auto csp = std::make_unique<RandomCsp>();
  const auto uniform_int = [&](int low, int high) {
    return low + static_cast<int>(rng.below(static_cast<std::uint64_t>(high - low + 1)));
  };
  const auto n = static_cast<std::size_t>(uniform_int(shape.min_variables, shape.max_variables));
  const int label_count = uniform_int(1, 3);
  for (std::size_t x = 0; x < n; ++x) {
    const auto size = static_cast<std::size_t>(uniform_int(shape.min_domain, shape.max_domain));
    std::vector<std::int64_t> labels(size);
    for (auto& label : labels) label = uniform_int(0, label_count - 1);
    csp->domain.push_back(size);
    csp->labels.push_back(labels);
    csp->model.add_variable(std::move(labels));
  }
  const double density = rng.uniform(shape.min_density, shape.max_density);
  const double tightness = rng.uniform(shape.min_tightness, shape.max_tightness);
  for (std::size_t x = 0; x < n; ++x) {
    for (std::size_t y = x + 1; y < n; ++y) {
      if (rng.uniform() >= density) continue;
      // Either orientation, so both ends of the oracle's argument order get exercised.
      const bool flip = rng.below(2) == 1;
      const std::size_t a = flip ? y : x;
      const std::size_t b = flip ? x : y;
      std::vector<char> allowed(csp->domain[a] * csp->domain[b]);
      for (auto& cell : allowed) cell = rng.uniform() >= tightness ? 1 : 0;
      csp->oracle->set_table(VariableId(a), VariableId(b), csp->domain[b], allowed);
      csp->model.add_hard_constraint(VariableId(a), VariableId(b), csp->oracle);
      csp->edges.push_back({a, b, std::move(allowed)});
    }
  }
  const int soft_count = n >= 2 ? uniform_int(0, static_cast<int>(n)) : 0;
  for (int i = 0; i < soft_count; ++i) {
    const std::size_t x = rng.index(n);
    std::size_t y = rng.index(n - 1);
    if (y >= x) ++y;
    csp->model.add_soft_constraint(VariableId(x), VariableId(y));
    csp->soft.push_back({x, y});
    if (rng.below(2) == 1) {
      csp->imposed.push_back(csp->soft.size() - 1);
      csp->spec.imposed.emplace_back(csp->soft.size() - 1);
    }
  }
  csp->is_free.assign(n, 0);
  csp->given.assign(n, -1);
  csp->spec.given = Assignment(n);
  for (std::size_t x = 0; x < n; ++x) {
    const double role = rng.uniform();
    if (role < 0.6) {
      csp->is_free[x] = 1;
      csp->spec.free.emplace_back(x);
      // Free variables sometimes come with a value: a start for local search, ignored otherwise.
      if (rng.below(2) == 1)
        csp->spec.given.assign(VariableId(x), ValueId(rng.index(csp->domain[x])));
    } else if (role < 0.9) {
      csp->given[x] = static_cast<int>(rng.index(csp->domain[x]));
      csp->spec.given.assign(VariableId(x), ValueId(static_cast<std::size_t>(csp->given[x])));
    }
  }
  // Free variables in a random order: the solvers must not depend on it being sorted.
  rng.shuffle(csp->spec.free);
  return csp;
}

}  // namespace tenon::csp::testing
