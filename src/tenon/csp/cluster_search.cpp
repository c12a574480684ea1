#include "tenon/csp/cluster_search.h"

#include <algorithm>
#include <map>

#include "tenon/core/parallel.h"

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
      rows_[i * size() + jj].resize(sizes_[i]);
    }
  }
}

RowCache::Row& RowCache::row(std::size_t i, std::size_t u, std::size_t j) {
  auto& slot = rows_[i * size() + j][u];
  if (!slot) {
    slot = std::make_unique<Row>(Row{Bitset(sizes_[j]), Bitset(sizes_[j])});
    bytes_.fetch_add(sizeof(Row) + 2 * ((sizes_[j] + 63) / 64) * sizeof(std::uint64_t),
                     std::memory_order_relaxed);
  }
  return *slot;
}

bool RowCache::ask(std::size_t i, std::size_t u, std::size_t j, std::size_t v) {
  checks_.fetch_add(1, std::memory_order_relaxed);
  const VariableId x = variables_[i];
  const VariableId y = variables_[j];
  if (compatibility_ != nullptr) return compatibility_->consistent(x, ValueId(u), y, ValueId(v));
  return model_.consistent(constraint_[i * size() + j], x, ValueId(u), ValueId(v));
}

// Asks about the values of `unknown` in one call to the compatibility, which can pose u once;
// returns the values answered.
Bitset RowCache::ask_row(std::size_t i, std::size_t u, std::size_t j, const Bitset& unknown,
                         bool stop_at_first, Row& r) {
  Bitset before = r.known;
  if (compatibility_ == nullptr) {
    for (std::size_t v = unknown.first(); v != Bitset::npos; v = unknown.next(v + 1)) {
      r.known.set(v);
      if (ask(i, u, j, v)) {
        r.consistent.set(v);
        if (stop_at_first) break;
      }
    }
  } else {
    compatibility_->answer_row(variables_[i], ValueId(u), variables_[j], unknown, stop_at_first,
                               r.known, r.consistent);
  }
  Bitset fresh = r.known;
  fresh.remove(before);
  if (compatibility_ != nullptr) checks_.fetch_add(fresh.count(), std::memory_order_relaxed);
  return fresh;
}

// The constraint is symmetric: what row (i, u, j) learnt about the values in `fresh` goes into
// their rows towards i, so the reverse question is never asked. Called without any row's lock
// held, so that two threads mirroring in opposite directions cannot wait on each other.
void RowCache::mirror(std::size_t i, std::size_t u, std::size_t j, const Bitset& fresh,
                      const Bitset& consistent) {
  for (std::size_t v = fresh.first(); v != Bitset::npos; v = fresh.next(v + 1)) {
    std::lock_guard guard(stripe(j, v, i));
    Row& r = row(j, v, i);
    r.known.set(u);
    if (consistent.test(v)) r.consistent.set(u);
  }
}

bool RowCache::restrict(std::size_t i, std::size_t u, std::size_t j, Bitset& domain) {
  Bitset fresh, consistent;
  bool left = false;
  {
    std::lock_guard guard(stripe(i, u, j));
    Row& r = row(i, u, j);
    Bitset unknown = domain;
    unknown.remove(r.known);
    if (unknown.any()) {
      fresh = ask_row(i, u, j, unknown, false, r);
      consistent = r.consistent;
    }
    left = domain.intersect(r.consistent);
  }
  if (fresh.size() != 0) mirror(i, u, j, fresh, consistent);
  return left;
}

bool RowCache::supported(std::size_t i, std::size_t u, std::size_t j, const Bitset& domain) {
  Answers answers;
  const bool found = supported_unmirrored(i, u, j, domain, answers);
  mirror(i, u, j, answers);
  return found;
}

bool RowCache::supported_unmirrored(std::size_t i, std::size_t u, std::size_t j,
                                    const Bitset& domain, Answers& answers) {
  std::lock_guard guard(stripe(i, u, j));
  Row& r = row(i, u, j);
  if (r.residue != Bitset::npos && domain.test(r.residue)) return true;
  r.residue = r.consistent.first_common(domain);
  if (r.residue != Bitset::npos) return true;
  Bitset unknown = domain;
  unknown.remove(r.known);
  if (!unknown.any()) return false;
  answers.fresh = ask_row(i, u, j, unknown, true, r);
  answers.consistent = r.consistent;
  r.residue = r.consistent.first_common(domain);
  return r.residue != Bitset::npos;
}

void RowCache::mirror(std::size_t i, std::size_t u, std::size_t j, const Answers& answers) {
  mirror(i, u, j, answers.fresh, answers.consistent);
}

bool RowCache::consistent(std::size_t i, std::size_t u, std::size_t j, std::size_t v) {
  bool answer = false;
  {
    std::lock_guard guard(stripe(i, u, j));
    Row& r = row(i, u, j);
    if (r.known.test(v)) return r.consistent.test(v);
    r.known.set(v);
    answer = ask(i, u, j, v);
    if (answer) r.consistent.set(v);
  }
  std::lock_guard guard(stripe(j, v, i));
  Row& r = row(j, v, i);
  r.known.set(u);
  if (answer) r.consistent.set(u);
  return answer;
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
                             const StopConditionPtr& stop, std::size_t revise_limit)
    : revise_limit_(revise_limit), rows_(rows), costs_(costs), stop_(stop) {}

bool ClusterSearch::run(std::vector<Bitset> domains, double upper_bound, bool first_only,
                        const std::function<void(const ClusterSolution&)>& on_solution,
                        std::uint64_t node_budget) {
  exhausted_ = false;
  run_budget_ = node_budget;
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
  return !stopped_ && !exhausted_;
}

std::optional<ClusterSolution> ClusterSearch::probe(const std::vector<Bitset>& domains,
                                                    double upper_bound, std::uint64_t node_budget,
                                                    Rng* rng) {
  values_.assign(rows_.size(), Bitset::npos);
  assigned_.assign(rows_.size(), 0);
  stopped_ = false;
  stop_reason_ = StopReason::kNone;
  nodes_ = 0;
  probe_budget_ = node_budget;
  upper_bound_ = upper_bound;
  std::vector<std::size_t> order(rows_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return domains[a].count() < domains[b].count();
  });
  // rest[d]: the cheapest the variables from depth d on can cost.
  std::vector<double> rest(order.size() + 1, 0.0);
  for (std::size_t d = order.size(); d-- > 0;) {
    const auto least = costs_.least(order[d], domains[order[d]]);
    if (!least) return std::nullopt;
    rest[d] = rest[d + 1] + *least;
  }
  if (poll_stop() || !dive(domains, order, rest, 0, 0.0, rng)) return std::nullopt;
  return ClusterSolution{costs_.total(values_), values_};
}

bool ClusterSearch::tick() {
  ++nodes_;
  if (++ticks_ >= poll_interval_) {
    ticks_ = 0;
    if (poll_stop()) return false;
  }
  return true;
}

// True once every variable has a value; false when the dive failed or ran out of nodes.
bool ClusterSearch::dive(const std::vector<Bitset>& domains, const std::vector<std::size_t>& order,
                         const std::vector<double>& rest, std::size_t depth, double cost,
                         Rng* rng) {
  if (depth == order.size()) return true;
  const std::size_t x = order[depth];
  for (const auto& level : costs_.levels[x]) {
    if (cost + level.cost + rest[depth + 1] >= upper_bound_) return false;
    Bitset candidates = domains[x];
    if (!candidates.intersect(level.values)) continue;
    std::vector<std::size_t> values;
    for (std::size_t u = candidates.first(); u != Bitset::npos; u = candidates.next(u + 1)) {
      values.push_back(u);
    }
    if (rng != nullptr) rng->shuffle(values);
    for (const std::size_t u : values) {
      if (nodes_ >= probe_budget_ || !tick()) return false;
      bool fits = true;
      for (std::size_t d = 0; d < depth && fits; ++d) {
        const std::size_t y = order[d];
        fits = !rows_.joined(y, x) || rows_.consistent(y, values_[y], x, u);
      }
      if (!fits) continue;
      values_[x] = u;
      if (dive(domains, order, rest, depth + 1, cost + level.cost, rng)) return true;
      if (nodes_ >= probe_budget_ || stopped_) return false;
    }
  }
  values_[x] = Bitset::npos;
  return false;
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

// Each value's support is its own question (its row of a against b, and the mirrored answers in
// b's rows against a, which this revision does not read), so a batch's values can be asked on
// several threads with the answers, the rows made and the checks asked all as on one. The stop
// is polled between batches on every thread count, so where a search stops does not depend on
// it either.
bool ClusterSearch::revise_in_batches(std::size_t a, std::size_t b, std::vector<Bitset>& domains,
                                      bool& changed) {
  std::vector<std::size_t> values;
  for (std::size_t u = domains[a].first(); u != Bitset::npos; u = domains[a].next(u + 1)) {
    values.push_back(u);
  }
  std::vector<char> supported(kRevisionBatch);
  std::vector<RowCache::Answers> answers(kRevisionBatch);
  for (std::size_t first = 0; first < values.size(); first += kRevisionBatch) {
    const std::size_t count = std::min(kRevisionBatch, values.size() - first);
    // The answers are mirrored afterwards, from this thread: two threads mirroring at once would
    // write to the same rows' words and locks for every value.
    run_parallel(count, threads_, [&](std::size_t k) {
      answers[k] = {};
      supported[k] =
          rows_.supported_unmirrored(a, values[first + k], b, domains[b], answers[k]) ? 1 : 0;
    });
    for (std::size_t k = 0; k < count; ++k) {
      rows_.mirror(a, values[first + k], b, answers[k]);
      if (supported[k] != 0) continue;
      domains[a].reset(values[first + k]);
      changed = true;
    }
    if (poll_stop()) return false;
  }
  return domains[a].any();
}

bool ClusterSearch::revise_small(std::vector<Bitset>& domains, bool& changed) {
  for (std::size_t a = 0; a < rows_.size(); ++a) {
    if (assigned_[a] || domains[a].count() > revise_limit_) continue;
    for (std::size_t b = 0; b < rows_.size(); ++b) {
      if (b == a || assigned_[b] || !rows_.joined(a, b)) continue;
      if (poll_stop()) return false;  // revising large domains can take long
      if (domains[a].count() >= kBatchedRevision) {
        if (!revise_in_batches(a, b, domains, changed)) return false;
        continue;
      }
      for (std::size_t u = domains[a].first(); u != Bitset::npos; u = domains[a].next(u + 1)) {
        // A value's support can take a whole row to find.
        if (++revisions_ >= poll_interval_) {
          revisions_ = 0;
          if (poll_stop()) return false;
        }
        if (rows_.supported(a, u, b, domains[b])) continue;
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
  if (nodes_ >= run_budget_) {
    exhausted_ = true;
    return false;
  }
  ++nodes_;
  if (++ticks_ >= poll_interval_) {
    ticks_ = 0;
    if (poll_stop()) return false;
  }
  values_[x] = u;
  std::vector<Bitset> next = domains;
  next[x] = Bitset(domains[x].size());
  next[x].set(u);
  for (std::size_t y = 0; y < rows_.size(); ++y) {
    if (assigned_[y] || !rows_.joined(x, y)) continue;
    if (!rows_.restrict(x, u, y, next[y])) return true;
  }
  if (propagate(next, assigned_cost)) search(next, assigned_cost);
  return !stopped_ && !exhausted_;
}

}  // namespace tenon::csp::detail
