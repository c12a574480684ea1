#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "tenon/core/stop.h"
#include "tenon/csp/assignment.h"
#include "tenon/csp/bitset.h"
#include "tenon/csp/model.h"

namespace tenon::csp {

// Answers hard constraints from several threads at once: the tree solver computes compatibility
// rows in parallel. Asked only about variables of one cluster that share a hard constraint, in
// either order.
class ConcurrentCompatibility {
 public:
  virtual ~ConcurrentCompatibility() = default;
  [[nodiscard]] virtual bool consistent(VariableId x, ValueId u, VariableId y, ValueId v) const = 0;
  // Value u of x against the values in `asked` (of y), in increasing order: marks each one
  // answered in `answered` and the consistent ones in `consistent`; with stop_at_first, stops
  // after the first consistent one. The default asks consistent() one value at a time; an
  // implementation may share work along the row.
  virtual void answer_row(VariableId x, ValueId u, VariableId y, const Bitset& asked,
                          bool stop_at_first, Bitset& answered, Bitset& consistent) const;
  // The solver will not ask about these variables for a while: a cache may let them go.
  virtual void release(const std::vector<VariableId>& variables) const;
};

// A cluster's link to its parent: the cluster's output goes on in `variable` of the parent, and
// costs `cost` unless some variable of the cluster takes a value whose label equals that
// variable's (in the grasp model: a regrasp, unless a robot keeps its grasp).
struct TreeLink {
  std::size_t parent = 0;
  VariableId variable;
  double cost = 1.0;
};

// A tree-structured weighted CSP over a Model: the clusters partition the model's variables,
// every hard constraint joins two variables of one cluster, and every non-root cluster has one
// link to its parent (a forest: several roots). Soft constraints of the model are not read: the
// links carry the costs. A plan's cost is the sum of the costs of the links that do not hold.
struct TreeCsp {
  const Model* model = nullptr;
  std::vector<std::vector<VariableId>> clusters;
  std::vector<std::optional<TreeLink>> links;  // per cluster; none for a root
  // Null: the model's oracles, from one thread (threads is then ignored).
  const ConcurrentCompatibility* compatibility = nullptr;
};

// The sum of the costs of the links that do not hold in a complete assignment.
double tree_cost(const TreeCsp& tree, const Assignment& assignment);

// What the search for a plan keeping every link (see solve_tree) learned in one call, for a later
// call on the same tree from the same plan: each question it answered without running out of
// work, per pass. Given it, a later call answers those at once and spends its work on the
// questions the earlier calls did not reach, so that it finds what a fresh search with its work
// would, or more: a caller that asks again with more work does not pay again for what it asked.
// Answers from another plan are dropped.
//
// It also keeps, per cluster, the compatibility rows the questions made, whatever the plan (they
// depend on the domains alone), within a byte budget: a question asked again, or another label's
// question on the same cluster, reads them instead of asking the compatibility again.
struct KeepEveryLinkRowStore;
struct KeepEveryLinkMemo {
  using Answers =
      std::map<std::pair<std::size_t, std::int64_t>, std::optional<std::vector<std::size_t>>>;
  Assignment from;                              // the plan whose values the answers preferred
  std::array<Answers, 2> answers;               // first pass, second pass; per (cluster, label)
  std::shared_ptr<KeepEveryLinkRowStore> rows;  // made by the first call that needs it
};

struct TreeSolveOptions {
  // The clusters alone, the label queries of one cluster and the large revisions of the search
  // for a plan keeping every link run in parallel; the result and the search nodes are the same
  // for every count.
  int threads = 1;
  StopConditionPtr stop;  // may be null
  // Each better complete assignment and its cost, from the calling thread.
  std::function<void(const Assignment&, double)> on_improvement;
  // The proven lower bound whenever it rises, from the calling thread.
  std::function<void(double)> on_lower_bound;
  // Each finished search of one cluster and the nodes it used; one call at a time.
  std::function<void(std::uint64_t)> on_search;
  // Complete assignments that satisfy every hard constraint, found by other means (a local
  // search). With some, the clusters are not solved alone first: the cheapest is the plan to beat
  // and the base of every plan read off, and each one's values in a cluster seed that cluster's
  // searches (a first bound for f*, and f(C, l) for every label they take). A plan that breaks a
  // hard constraint or leaves a variable unassigned is an Error.
  std::vector<Assignment> known_plans;
  // Compatibility checks plus search nodes the search for a plan that keeps every link may spend
  // before it gives up (see solve_tree): a dive's node asks a check or two where a row asks
  // thousands, and both take time. 0: no such search.
  std::uint64_t keep_every_link_work = 50'000'000;
  // Its second pass (see solve_tree), which can cost hundreds of times the first's checks; false:
  // the first pass only.
  bool keep_every_link_thorough = true;
  // With the second pass on, the share of keep_every_link_work the first may spend: its dives can
  // take all the work and leave none to the second, which near a plan that keeps all links but one
  // or two finds the assignments the dives miss. 1: no limit of its own.
  double keep_every_link_dive_share = 1.0;
  // Only that search, from the known plans (one at least), and no proofs: the outcome is optimal
  // with the plan it found, or else stopped (kBudget when its checks ran out or it found none).
  // For a caller that runs it between rounds of another search.
  bool keep_every_link_only = false;
  // Null: every call searches afresh. Shared by the calls that pass it, one at a time.
  std::shared_ptr<KeepEveryLinkMemo> keep_every_link_memo;
  // Bytes of compatibility rows that search keeps for its later questions, and with a memo for
  // later calls; past them the least recently used cluster's rows are let go. No question's
  // answer depends on it, only how many checks are asked again, and so how far a work budget
  // goes.
  std::size_t keep_every_link_row_bytes = std::size_t{512} << 20;
};

enum class TreeStatus {
  kOptimal,     // the best assignment has the least cost
  kInfeasible,  // proven: some cluster has no assignment satisfying its hard constraints
  kStopped,     // the stop condition fired; best (if any) and lower_bound hold what was proven
};

// Why a cluster has no assignment: the smallest set of its variables found without one, one
// variable (an empty domain), two (no compatible pair of values) or the whole cluster.
struct TreeInfeasibility {
  std::size_t cluster = 0;
  std::vector<VariableId> conflict;
};

struct TreeOutcome {
  TreeStatus status = TreeStatus::kStopped;
  StopReason stop_reason = StopReason::kNone;  // kCompleted unless stopped
  std::optional<Assignment> best;
  double cost = 0.0;         // of best
  double lower_bound = 0.0;  // no assignment costs less; equals cost when optimal
  std::optional<TreeInfeasibility> infeasible;
  std::uint64_t nodes = 0;
  std::uint64_t compatibility_checks = 0;
  // Clusters whose tables the elimination finished (0 when a plan was optimal before any).
  std::size_t clusters_eliminated = 0;
  // The search for a plan keeping every link ran to its end and found none, no pass cut short by
  // its work: from the same known plans it finds none with any work.
  bool keep_every_link_exhausted = false;
};

// Cluster-tree elimination from the leaves to the root (Dechter's bucket-tree scheme on the
// cluster tree). Each cluster is first solved alone (the all-links-broken plan, offered first).
// Unless that plan (or a known one) costs nothing, a depth-first search from the roots down then
// looks for a plan that keeps every link: each cluster searched for the label its parent asks of
// it, values of the best plan first, and a label a child cannot keep struck from its parent's
// variable. It runs in two passes: in the first each question is a short dive and then a longer
// one, in the second a short dive and then a short search with arc consistency maintained, which
// finds assignments the dives miss at many more checks. Both passes together spend at most
// keep_every_link_work compatibility checks and search nodes, the first at most
// keep_every_link_dive_share of them; the second pass revises domains of a thousand values or
// more on the solver's threads, in fixed batches. It proves nothing,
// but a plan it finds costs nothing and ends the run. Then, children before parents, f*(C) = the
// least cost of C's subtree and, for each label l of the parent's link variable, f(C, l) = the
// least cost when some variable of C takes label l; a parent's variable then costs min(f(C, l),
// f*(C) + cost) per label. Each cluster's weighted CSP is solved exactly by branch and bound over
// bitset domains, with compatibility rows computed on demand, cached and mirrored (the constraints
// are symmetric), forward checking, cost pruning, and arc consistency with residual supports: on
// small domains while a first assignment is sought, maintained on all domains while a label's f(C,
// l) is proven. The best plan is read off from the root down after each cluster. The run ends as
// optimal as soon as the proven lower bound reaches the best plan's cost (at once when a known plan
// costs nothing). The result does not depend on the thread count. Throws Error when the tree is
// malformed.
TreeOutcome solve_tree(const TreeCsp& tree, const TreeSolveOptions& options);

}  // namespace tenon::csp
