#pragma once

// The tree solver's search inside one cluster; not part of the public interface.

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "tenon/core/random.h"
#include "tenon/core/stop.h"
#include "tenon/csp/bitset.h"
#include "tenon/csp/model.h"
#include "tenon/csp/tree_elimination.h"

namespace tenon::csp::detail {

// The compatibility rows of one cluster: for value u of its i-th variable and its j-th variable,
// which of j's values are consistent with u. A row is filled in lazily, only for the values a
// search asks about (the live values of a domain), and kept: later questions about the same value
// ask the compatibility only about values not asked before, one row per call (the collision query
// poses u once for the row). Each answer also goes into the reverse row (v of j towards i), as the
// constraints are symmetric. Thread-safe when the compatibility is (rows are guarded by striped
// locks). Hard constraints with variables outside the cluster are
// not seen.
class RowCache {
 public:
  RowCache(const Model& model, std::vector<VariableId> variables,
           const ConcurrentCompatibility* compatibility);

  // The rows stay valid with another compatibility that gives the same answers (one per call of
  // the tree solver).
  void use_compatibility(const ConcurrentCompatibility* compatibility) {
    compatibility_ = compatibility;
  }

  [[nodiscard]] std::size_t size() const { return variables_.size(); }
  [[nodiscard]] VariableId variable(std::size_t i) const { return variables_[i]; }
  [[nodiscard]] std::size_t domain_size(std::size_t i) const { return sizes_[i]; }
  [[nodiscard]] bool joined(std::size_t i, std::size_t j) const {
    return constraint_[i * size() + j].valid();
  }
  // Keeps in `domain` (of j) the values consistent with value u of i; false when none is left.
  bool restrict(std::size_t i, std::size_t u, std::size_t j, Bitset& domain);
  // Whether some value in `domain` (of j) is consistent with value u of i.
  bool supported(std::size_t i, std::size_t u, std::size_t j, const Bitset& domain);
  // The answers a question asked afresh, to be mirrored into the rows of j against i.
  struct Answers {
    Bitset fresh;       // the values of j asked about
    Bitset consistent;  // the row's consistent values after them
  };
  // supported() without the mirroring, which the caller does (mirror) once no other thread asks
  // about j against i.
  bool supported_unmirrored(std::size_t i, std::size_t u, std::size_t j, const Bitset& domain,
                            Answers& answers);
  void mirror(std::size_t i, std::size_t u, std::size_t j, const Answers& answers);
  // Whether value u of i and value v of j are consistent.
  bool consistent(std::size_t i, std::size_t u, std::size_t j, std::size_t v);
  [[nodiscard]] std::uint64_t checks() const { return checks_.load(); }
  // About how many bytes the rows made so far hold.
  [[nodiscard]] std::size_t bytes() const { return bytes_.load(); }

 private:
  struct Row {
    Bitset known;                        // the values of j asked about
    Bitset consistent;                   // those of them consistent with u
    std::size_t residue = Bitset::npos;  // the last support found, tried first
  };
  static constexpr std::size_t kStripes = 64;

  Row& row(std::size_t i, std::size_t u, std::size_t j);  // under the stripe's lock
  bool ask(std::size_t i, std::size_t u, std::size_t j, std::size_t v);
  Bitset ask_row(std::size_t i, std::size_t u, std::size_t j, const Bitset& unknown,
                 bool stop_at_first, Row& r);
  void mirror(std::size_t i, std::size_t u, std::size_t j, const Bitset& fresh,
              const Bitset& consistent);
  std::mutex& stripe(std::size_t i, std::size_t u, std::size_t j) {
    return stripes_[(u * 31 + i * size() + j) % kStripes];
  }

  const Model& model_;
  std::vector<VariableId> variables_;
  std::vector<std::size_t> sizes_;
  const ConcurrentCompatibility* compatibility_;
  std::vector<HardConstraintId> constraint_;  // size() x size(); invalid where none
  // Per ordered pair (i, j) of joined variables: one row per value of i, made on first use.
  std::vector<std::vector<std::unique_ptr<Row>>> rows_;
  std::array<std::mutex, kStripes> stripes_;
  std::atomic<std::uint64_t> checks_{0};
  std::atomic<std::size_t> bytes_{0};
};

// The cost of each value of each cluster variable, and the values grouped by cost, cheapest
// first.
struct ClusterCosts {
  struct Level {
    double cost = 0.0;
    Bitset values;
  };
  std::vector<std::vector<double>> of_value;  // per cluster variable
  std::vector<std::vector<Level>> levels;     // per cluster variable

  // From a cost per value; every variable's levels sorted by cost.
  static ClusterCosts from_values(std::vector<std::vector<double>> costs);
  // The cheapest cost among the values in `domain`, or none when it is empty.
  [[nodiscard]] std::optional<double> least(std::size_t i, const Bitset& domain) const;
  // The cost of a complete assignment, summed in variable order.
  [[nodiscard]] double total(const std::vector<std::size_t>& values) const;
};

struct ClusterSolution {
  double cost = 0.0;
  std::vector<std::size_t> values;  // per cluster variable
};

// Branch and bound over one cluster: MRV on bitset domains, forward checking with the cached
// rows, values cheapest first, pruning by the sum of each free variable's cheapest value, and arc
// consistency (residual supports) on the domains up to a size.
class ClusterSearch {
 public:
  // Arc consistency revises the domains of at most revise_limit values (npos: all, maintained
  // arc consistency), which pays where a proof of no solution needs it and costs where a
  // solution is found by forward checking alone.
  static constexpr std::size_t kSmallDomain = 64;
  ClusterSearch(RowCache& rows, const ClusterCosts& costs, const StopConditionPtr& stop,
                std::size_t revise_limit = kSmallDomain);

  // Searches assignments within `domains` that cost less than upper_bound, calling on_solution
  // for each better one found. first_only: stops at the first. False when stopped.
  // At most node_budget nodes: false, with exhausted() set, when they ran out.
  bool run(std::vector<Bitset> domains, double upper_bound, bool first_only,
           const std::function<void(const ClusterSolution&)>& on_solution,
           std::uint64_t node_budget = Bitset::npos);
  [[nodiscard]] bool exhausted() const { return exhausted_; }
  // Polls the stop condition every `nodes` nodes (default 64): 1 for a stop that counts the
  // compatibility checks of the rows, which one node can fill by the thousand.
  void poll_every(std::uint32_t nodes) { poll_interval_ = std::max<std::uint32_t>(1, nodes); }
  // Threads for revising large domains (see revise_in_batches); the search's answers do not
  // depend on the count. Only with a RowCache over a ConcurrentCompatibility.
  void use_threads(int threads) { threads_ = std::max(1, threads); }
  [[nodiscard]] RowCache& rows() const { return rows_; }
  [[nodiscard]] const ClusterCosts& costs() const { return costs_; }
  // Takes another search's stop, so that the caller reads one reason.
  void adopt_stop(StopReason reason) {
    stop_reason_ = reason;
    stopped_ = reason != StopReason::kNone;
  }
  // A cheap dive for a first solution below upper_bound: plain backtracking that checks a value
  // only against the values already assigned, variables smallest domain first, values cheapest
  // first (in a random order within a cost when `rng` is given), at most `node_budget` values
  // tried. Finds solutions fast where forward checking over whole domains would ask many
  // questions; proves nothing when it fails. Stops by the stop condition too.
  std::optional<ClusterSolution> probe(const std::vector<Bitset>& domains, double upper_bound,
                                       std::uint64_t node_budget, Rng* rng);
  [[nodiscard]] const std::optional<ClusterSolution>& best() const { return best_; }
  [[nodiscard]] std::uint64_t nodes() const { return nodes_; }
  // Why the last run stopped; kNone when it finished.
  [[nodiscard]] StopReason stop_reason() const { return stop_reason_; }

 private:
  bool poll_stop();
  bool dive(const std::vector<Bitset>& domains, const std::vector<std::size_t>& order,
            const std::vector<double>& rest, std::size_t depth, double cost, Rng* rng);
  bool tick();
  bool propagate(std::vector<Bitset>& domains, double assigned_cost);
  bool prune_by_cost(std::vector<Bitset>& domains, double assigned_cost, bool& changed);
  bool revise_small(std::vector<Bitset>& domains, bool& changed);
  // Domains of at least kBatchedRevision values are revised kRevisionBatch values at a time.
  static constexpr std::size_t kBatchedRevision = 1024;
  static constexpr std::size_t kRevisionBatch = 256;
  bool revise_in_batches(std::size_t a, std::size_t b, std::vector<Bitset>& domains, bool& changed);
  void search(std::vector<Bitset>& domains, double assigned_cost);
  void branch(std::vector<Bitset>& domains, std::size_t x, double assigned_cost);
  bool try_value(const std::vector<Bitset>& domains, std::size_t x, std::size_t u,
                 double assigned_cost);
  [[nodiscard]] std::optional<std::size_t> choose_variable(
      const std::vector<Bitset>& domains) const;
  [[nodiscard]] bool finished() const { return stopped_ || exhausted_ || (first_only_ && best_); }

  std::size_t revise_limit_;
  int threads_ = 1;
  RowCache& rows_;
  const ClusterCosts& costs_;
  const StopConditionPtr& stop_;
  std::vector<std::size_t> values_;  // per variable; npos while unassigned
  std::vector<char> assigned_;
  double upper_bound_ = 0.0;
  bool first_only_ = false;
  bool stopped_ = false;
  bool exhausted_ = false;
  std::uint64_t run_budget_ = 0;
  StopReason stop_reason_ = StopReason::kNone;
  std::uint32_t ticks_ = 0;
  std::uint32_t poll_interval_ = 64;
  std::uint32_t revisions_ = 0;
  std::uint64_t nodes_ = 0;
  std::uint64_t probe_budget_ = 0;
  std::optional<ClusterSolution> best_;
  const std::function<void(const ClusterSolution&)>* on_solution_ = nullptr;
};

}  // namespace tenon::csp::detail
