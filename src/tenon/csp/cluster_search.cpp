#include "tenon/csp/cluster_search.h"

#include <algorithm>
#include <map>

namespace tenon::csp::detail {

RowCache::RowCache(const Model& model, std::vector<VariableId> variables,
                   const ConcurrentCompatibility* compatibility)
    : model_(model),
      variables_(std::move(variables)),
      compatibility_(compatibility),
      constraint_(variables_.size() * variables_.size()),
      rows_(variables_.size() * variables_.size()) {
  for (const VariableId x : variables_) sizes_.push_back(model.domain_size(x));
  for (std::size_t i = 0; i < size(); ++i) {
    for (const Neighbour& n : model.neighbours(variables_[i])) {
      const auto j = std::find(variables_.begin(), variables_.end(), n.variable);
      if (j == variables_.end()) continue;  // outside: the caller decides whether that is allowed
      const auto jj = static_cast<std::size_t>(j - variables_.begin());
      constraint_[i * size() + jj] = n.constraint;
      rows_[i * size() + jj] = std::make_unique<std::atomic<const Bitset*>[]>(sizes_[i]);
    }
  }
}

RowCache::~RowCache() {
  for (std::size_t p = 0; p < rows_.size(); ++p) {
    if (!rows_[p]) continue;
    for (std::size_t u = 0; u < sizes_[p / size()]; ++u) delete rows_[p][u].load();
  }
}

const Bitset& RowCache::row(std::size_t i, std::size_t u, std::size_t j) {
  std::atomic<const Bitset*>& slot = rows_[i * size() + j][u];
  if (const Bitset* cached = slot.load(std::memory_order_acquire)) return *cached;
  auto* computed = new Bitset(compute(i, u, j));
  const Bitset* expected = nullptr;
  if (!slot.compare_exchange_strong(expected, computed, std::memory_order_acq_rel)) {
    delete computed;
    return *expected;
  }
  return *computed;
}

Bitset RowCache::compute(std::size_t i, std::size_t u, std::size_t j) {
  Bitset result(sizes_[j]);
  const VariableId x = variables_[i];
  const VariableId y = variables_[j];
  const HardConstraintId c = constraint_[i * size() + j];
  for (std::size_t v = 0; v < sizes_[j]; ++v) {
    const bool ok = compatibility_ != nullptr
                        ? compatibility_->consistent(x, ValueId(u), y, ValueId(v))
                        : model_.consistent(c, x, ValueId(u), ValueId(v));
    if (ok) result.set(v);
  }
  checks_.fetch_add(sizes_[j], std::memory_order_relaxed);
  return result;
}

ClusterCosts ClusterCosts::from_values(std::vector<std::vector<double>> costs) {
  ClusterCosts result;
  for (const auto& of_value : costs) {
    std::map<double, Bitset> by_cost;
    for (std::size_t v = 0; v < of_value.size(); ++v) {
      auto [it, fresh] = by_cost.try_emplace(of_value[v], of_value.size());
      it->second.set(v);
    }
    std::vector<Level> levels;
    for (auto& [cost, values] : by_cost) levels.push_back({cost, std::move(values)});
    result.levels.push_back(std::move(levels));
  }
  result.of_value = std::move(costs);
  return result;
}

std::optional<double> ClusterCosts::least(std::size_t i, const Bitset& domain) const {
  for (const Level& level : levels[i]) {
    if (level.values.intersects(domain)) return level.cost;
  }
  return std::nullopt;
}

double ClusterCosts::total(const std::vector<std::size_t>& values) const {
  double sum = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) sum += of_value[i][values[i]];
  return sum;
}

ClusterSearch::ClusterSearch(RowCache& rows, const ClusterCosts& costs,
                             const StopConditionPtr& stop)
    : rows_(rows), costs_(costs), stop_(stop) {}

bool ClusterSearch::run(std::vector<Bitset> domains, double upper_bound, bool first_only,
                        const std::function<void(const ClusterSolution&)>& on_solution) {
  values_.assign(rows_.size(), Bitset::npos);
  assigned_.assign(rows_.size(), 0);
  upper_bound_ = upper_bound;
  first_only_ = first_only;
  stopped_ = false;
  stop_reason_ = StopReason::kNone;
  nodes_ = 0;
  best_.reset();
  on_solution_ = &on_solution;
  if (poll_stop()) return false;  // each run polls at least once, however small
  if (propagate(domains, 0.0)) search(domains, 0.0);
  return !stopped_;
}

bool ClusterSearch::poll_stop() {
  stop_reason_ = stop_ ? stop_->check() : StopReason::kNone;
  stopped_ = stop_reason_ != StopReason::kNone;
  return stopped_;
}

// Cost pruning and small-domain arc consistency to a fixpoint; false on a wipe-out or when the
// cheapest completion cannot beat the bound.
bool ClusterSearch::propagate(std::vector<Bitset>& domains, double assigned_cost) {
  bool changed = true;
  while (changed) {
    changed = false;
    if (!prune_by_cost(domains, assigned_cost, changed)) return false;
    if (!revise_small(domains, changed)) return false;
  }
  return true;
}

bool ClusterSearch::prune_by_cost(std::vector<Bitset>& domains, double assigned_cost,
                                  bool& changed) {
  std::vector<double> least(rows_.size(), 0.0);
  double bound = assigned_cost;
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    if (assigned_[i]) continue;
    const auto cheapest = costs_.least(i, domains[i]);
    if (!cheapest) return false;
    least[i] = *cheapest;
    bound += *cheapest;
  }
  if (bound >= upper_bound_) return false;
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    if (assigned_[i]) continue;
    const double slack = upper_bound_ - (bound - least[i]);
    for (const auto& level : costs_.levels[i]) {
      if (level.cost < slack || !level.values.intersects(domains[i])) continue;
      domains[i].remove(level.values);
      changed = true;
    }
  }
  return true;
}

bool ClusterSearch::revise_small(std::vector<Bitset>& domains, bool& changed) {
  for (std::size_t a = 0; a < rows_.size(); ++a) {
    if (assigned_[a] || domains[a].count() > kReviseLimit) continue;
    for (std::size_t b = 0; b < rows_.size(); ++b) {
      if (b == a || assigned_[b] || !rows_.joined(a, b)) continue;
      for (std::size_t u = domains[a].first(); u != Bitset::npos; u = domains[a].next(u + 1)) {
        if (rows_.row(a, u, b).intersects(domains[b])) continue;
        domains[a].reset(u);
        changed = true;
      }
      if (!domains[a].any()) return false;
    }
  }
  return true;
}

std::optional<std::size_t> ClusterSearch::choose_variable(
    const std::vector<Bitset>& domains) const {
  std::optional<std::size_t> chosen;
  std::size_t smallest = 0;
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    if (assigned_[i]) continue;
    const std::size_t size = domains[i].count();
    if (!chosen || size < smallest) {
      chosen = i;
      smallest = size;
    }
  }
  return chosen;
}

void ClusterSearch::search(std::vector<Bitset>& domains, double assigned_cost) {
  const auto x = choose_variable(domains);
  if (!x) {
    ClusterSolution solution{costs_.total(values_), values_};
    upper_bound_ = solution.cost;
    best_ = solution;
    (*on_solution_)(solution);
    return;
  }
  branch(domains, *x, assigned_cost);
}

// Values of x cheapest first; a level that cannot beat the bound ends the branch, as every later
// level costs more.
void ClusterSearch::branch(std::vector<Bitset>& domains, std::size_t x, double assigned_cost) {
  double others = 0.0;
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    if (!assigned_[i] && i != x) others += costs_.least(i, domains[i]).value_or(0.0);
  }
  assigned_[x] = 1;
  for (const auto& level : costs_.levels[x]) {
    if (assigned_cost + level.cost + others >= upper_bound_) break;
    Bitset candidates = domains[x];
    if (!candidates.intersect(level.values)) continue;
    for (std::size_t u = candidates.first(); u != Bitset::npos; u = candidates.next(u + 1)) {
      if (finished() || assigned_cost + level.cost + others >= upper_bound_) break;
      if (!try_value(domains, x, u, assigned_cost + level.cost)) break;
    }
    if (finished()) break;
  }
  assigned_[x] = 0;
  values_[x] = Bitset::npos;
}

// Assigns u to x, forward checks and searches below; false when the run must stop.
bool ClusterSearch::try_value(const std::vector<Bitset>& domains, std::size_t x, std::size_t u,
                              double assigned_cost) {
  ++nodes_;
  if (++ticks_ >= 64) {
    ticks_ = 0;
    if (poll_stop()) return false;
  }
  values_[x] = u;
  std::vector<Bitset> next = domains;
  next[x] = Bitset(domains[x].size());
  next[x].set(u);
  for (std::size_t y = 0; y < rows_.size(); ++y) {
    if (assigned_[y] || !rows_.joined(x, y)) continue;
    if (!next[y].intersect(rows_.row(x, u, y))) return true;
  }
  if (propagate(next, assigned_cost)) search(next, assigned_cost);
  return !stopped_;
}

}  // namespace tenon::csp::detail
