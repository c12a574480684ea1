#include "tenon/csp/tree_elimination.h"

#include <algorithm>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

#include "tenon/core/error.h"
#include "tenon/core/parallel.h"
#include "tenon/csp/cluster_search.h"

namespace tenon::csp {

// Per cluster, the rows of the search for a plan keeping every link, kept across its questions
// and across calls; the least recently used cluster's are let go first once they hold more than
// the budget.
struct KeepEveryLinkRowStore {
  struct Entry {
    std::unique_ptr<detail::RowCache> rows;
    std::uint64_t last_used = 0;
  };
  std::vector<Entry> clusters;
  std::uint64_t clock = 0;

  // Cluster c's rows, made if none are kept, answered by `compatibility` from now on.
  detail::RowCache& of(std::size_t c, const Model& model, const std::vector<VariableId>& variables,
                       const ConcurrentCompatibility* compatibility) {
    if (clusters.size() <= c) clusters.resize(c + 1);
    Entry& entry = clusters[c];
    if (!entry.rows) {
      entry.rows = std::make_unique<detail::RowCache>(model, variables, compatibility);
    }
    entry.rows->use_compatibility(compatibility);
    entry.last_used = ++clock;
    return *entry.rows;
  }

  // Lets rows go, least recently used first, until they hold at most `budget` bytes.
  void trim(std::size_t budget) {
    std::size_t held = 0;
    for (const Entry& entry : clusters) held += entry.rows ? entry.rows->bytes() : 0;
    while (held > budget) {
      Entry* oldest = nullptr;
      for (Entry& entry : clusters) {
        if (entry.rows && (oldest == nullptr || entry.last_used < oldest->last_used)) {
          oldest = &entry;
        }
      }
      held -= oldest->rows->bytes();
      oldest->rows.reset();
    }
  }
};

namespace {

using detail::ClusterCosts;
using detail::ClusterSearch;
using detail::ClusterSolution;
using detail::RowCache;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Values a dive may try before branch and bound takes over: a value costs the dive a few
// questions, a node of branch and bound one question per live value of every other variable.
constexpr std::uint64_t kProbeNodes = 20000;
// Cluster alone: dives from 1000 values on, doubling, before branch and bound.
constexpr std::uint64_t kFirstProbeNodes = 1000;
constexpr int kProbeRestarts = 8;
// Label queries run in parallel per batch; fixed, so that the work does not depend on threads.
constexpr std::size_t kLabelBatch = 8;
// Clusters solved alone in parallel at a time.
constexpr std::size_t kAloneBatch = 2;
// Nodes of forward checking before a label's proof goes on with maintained arc consistency.
constexpr std::uint64_t kForwardCheckingNodes = 20000;
// The search for a plan that keeps every link: values a dive may try, then nodes of maintained arc
// consistency, per question.
constexpr std::uint64_t kKeepAllQuestionNodes = 2000;
// The first pass's second dive: a dive's node asks a check or two, so it costs little, and it
// finds most of what the search with arc consistency would at a small part of its checks.
constexpr std::uint64_t kKeepAllLongerDiveNodes = 50000;

// The generator of the dives in cluster c for `label`: seeded by them alone, so that the answer
// depends on nothing else (not on threads).
Rng probe_rng(std::size_t c, std::int64_t label) {
  return Rng(0x7ee0U + c * 1000003U + static_cast<std::uint64_t>(label));
}

// Slack when a search must find a solution of a cost already known: sums of the same costs in
// another order may differ in the last bits.
double just_above(double cost) {
  return cost + 1e-9 * std::max(1.0, std::abs(cost));
}

ClusterCosts zero_costs(const RowCache& rows) {
  std::vector<std::vector<double>> zero;
  for (std::size_t i = 0; i < rows.size(); ++i) zero.emplace_back(rows.domain_size(i), 0.0);
  return ClusterCosts::from_values(std::move(zero));
}

// What elimination knows of one cluster once it is solved: f*, an assignment reaching it, and
// f(C, l) with an assignment for every label l of the parent's link variable with f(C, l) below
// f* + the link's cost.
struct ClusterTable {
  bool solved = false;
  double least = 0.0;
  std::vector<std::size_t> least_values;
  std::map<std::int64_t, ClusterSolution> by_label;
};

class TreeSolver {
 public:
  TreeSolver(const TreeCsp& tree, const TreeSolveOptions& options)
      : tree_(tree), model_(*tree.model), options_(options) {}

  TreeOutcome solve();

 private:
  void check_tree();
  void order_children_first();
  [[nodiscard]] int threads() const { return tree_.compatibility ? options_.threads : 1; }
  void count_search(std::uint64_t nodes);
  // task(0), ..., task(count - 1) in parallel, their searches counted afterwards in task order.
  void run_batch(std::size_t count, const std::function<void(std::size_t)>& task);
  bool note_stop(StopReason reason) {
    if (outcome_.stop_reason == StopReason::kNone) outcome_.stop_reason = reason;
    return false;
  }
  std::vector<Bitset> full_domains(const std::vector<VariableId>& variables) const;
  void release(std::size_t c) const {
    if (tree_.compatibility != nullptr) tree_.compatibility->release(tree_.clusters[c]);
  }

  struct AloneOutcome {
    std::optional<ClusterSolution> found;
    StopReason stop_reason = StopReason::kNone;
  };
  bool solve_alone();
  void start_from_known_plans();
  bool keep_every_link();
  std::optional<std::vector<std::size_t>> keep_links_below(std::size_t c,
                                                           std::optional<std::int64_t> label);
  std::optional<ClusterSolution> keep_all_question(RowCache& rows, const ClusterCosts& preference,
                                                   const std::vector<Bitset>& domains, Rng& rng);
  [[nodiscard]] bool keep_all_spent() const {
    return keep_all_work_ >= keep_all_limit_ || keep_all_stopped_;
  }
  static constexpr std::size_t kFar = 1000;
  std::size_t pass_depth(std::size_t c, std::int64_t label);
  std::map<std::pair<std::size_t, std::int64_t>, std::size_t> pass_depths_;
  void read_off_kept(std::size_t c, const std::vector<std::size_t>& values, Assignment& plan) const;
  [[nodiscard]] bool bound_meets_best() const {
    return outcome_.best && just_above(outcome_.lower_bound) >= outcome_.cost;
  }
  std::vector<ClusterSolution> known_solutions(std::size_t c, const ClusterCosts& costs) const;
  AloneOutcome search_alone(std::size_t c);
  void count_checks(const RowCache& rows) { count_checks(rows.checks()); }
  void count_checks(std::uint64_t checks) {
    std::lock_guard guard(search_lock_);
    outcome_.compatibility_checks += checks;
  }
  std::optional<ClusterSolution> probe_with_restarts(std::size_t c, ClusterSearch& search,
                                                     const std::vector<Bitset>& domains);
  std::vector<VariableId> explain_infeasible(std::size_t c);
  bool has_assignment(const std::vector<VariableId>& variables);

  bool eliminate(std::size_t c);
  bool find_least(std::size_t c, RowCache& rows, const ClusterCosts& costs);
  ClusterCosts costs_of(std::size_t c) const;
  double link_cost(std::size_t child, std::int64_t label) const;
  std::vector<std::int64_t> wanted_labels(std::size_t c) const;
  Bitset label_values(VariableId x, std::int64_t label) const;
  void record(std::size_t c, const ClusterSolution& solution, double cap, std::mutex* lock);
  bool query_labels(std::size_t c, RowCache& rows, const ClusterCosts& costs);
  bool query_label(std::size_t c, std::int64_t label, RowCache& rows, const ClusterCosts& costs,
                   std::vector<ClusterSolution>& found);
  bool prove_label(ClusterSearch& quick, std::vector<Bitset> domains, const double& bound,
                   const std::function<void(const ClusterSolution&)>& keep);

  void offer_read_off();
  void read_off(std::size_t c, const std::vector<std::size_t>& values, Assignment& plan);
  std::vector<std::size_t> child_values(std::size_t child, std::int64_t label);
  std::optional<std::vector<std::size_t>> resolve_label(std::size_t c, std::int64_t label,
                                                        double cost);
  void raise_lower_bound();

  const TreeCsp& tree_;
  const Model& model_;
  const TreeSolveOptions& options_;
  std::vector<std::vector<std::size_t>> children_;
  std::vector<std::size_t> order_;  // children before parents
  std::vector<ClusterTable> tables_;
  Assignment alone_;                  // every cluster solved alone
  std::vector<std::int64_t> wanted_;  // of the cluster being eliminated, sorted
  // Per (cluster, label): the assignment read off for it, searched again in one thread.
  std::map<std::pair<std::size_t, std::int64_t>, std::vector<std::size_t>> read_off_values_;
  TreeOutcome outcome_;
  std::mutex search_lock_;
  // The search for a plan keeping every link: per (cluster, label) an assignment of the cluster
  // with the label and every link below it kept, or none when none was found.
  KeepEveryLinkMemo::Answers kept_;
  std::uint64_t keep_all_work_ = 0;  // compatibility checks and search nodes
  bool keep_all_stopped_ = false;
  // The rows of its questions: the memo's, or this call's own without a memo.
  std::shared_ptr<KeepEveryLinkRowStore> keep_all_rows_;
  // The second pass: a question's dive is followed by a search with arc consistency maintained.
  bool keep_all_thorough_ = false;
  std::uint64_t keep_all_limit_ = 0;  // of keep_all_work_, in the current pass
};

void TreeSolver::check_tree() {
  if (tree_.model == nullptr) throw Error("solve_tree: no model");
  if (tree_.links.size() != tree_.clusters.size()) {
    throw Error("solve_tree: one link entry per cluster expected");
  }
  std::vector<int> cluster_of(model_.num_variables(), -1);
  for (std::size_t c = 0; c < tree_.clusters.size(); ++c) {
    for (const VariableId x : tree_.clusters[c]) {
      if (x.index() >= cluster_of.size() || cluster_of[x.index()] != -1) {
        throw Error("solve_tree: the clusters do not partition the variables");
      }
      cluster_of[x.index()] = static_cast<int>(c);
    }
  }
  if (std::count(cluster_of.begin(), cluster_of.end(), -1) != 0) {
    throw Error("solve_tree: a variable belongs to no cluster");
  }
  for (std::size_t h = 0; h < model_.num_hard_constraints(); ++h) {
    const auto& constraint = model_.hard_constraint(HardConstraintId(h));
    if (cluster_of[constraint.first.index()] != cluster_of[constraint.second.index()]) {
      throw Error("solve_tree: a hard constraint joins two clusters");
    }
  }
  children_.assign(tree_.clusters.size(), {});
  for (std::size_t c = 0; c < tree_.links.size(); ++c) {
    const auto& link = tree_.links[c];
    if (!link) continue;
    if (link->parent >= tree_.clusters.size() || !link->variable.valid() ||
        link->variable.index() >= cluster_of.size() ||
        cluster_of[link->variable.index()] != static_cast<int>(link->parent) ||
        !(link->cost >= 0.0) || link->cost == kInfinity) {
      throw Error(
          "solve_tree: a link names no variable of its parent, or its cost is not finite "
          "and at least zero");
    }
    children_[link->parent].push_back(c);
  }
  order_children_first();
}

void TreeSolver::order_children_first() {
  std::vector<char> done(tree_.clusters.size(), 0);
  // A cluster joins the order once its children have; a cycle leaves some out.
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t c = 0; c < tree_.clusters.size(); ++c) {
      if (done[c]) continue;
      const bool ready = std::all_of(children_[c].begin(), children_[c].end(),
                                     [&](std::size_t child) { return done[child] != 0; });
      if (!ready) continue;
      done[c] = 1;
      order_.push_back(c);
      progress = true;
    }
  }
  if (order_.size() != tree_.clusters.size()) throw Error("solve_tree: the links form a cycle");
}

// Inside a parallel batch each task's searches are tallied and counted after the batch, in task
// order: a stop on counted work then falls at a batch's end, the same for every thread count.
thread_local std::vector<std::uint64_t>* batch_tally = nullptr;

void TreeSolver::count_search(std::uint64_t nodes) {
  if (batch_tally != nullptr) {
    batch_tally->push_back(nodes);
    return;
  }
  std::lock_guard guard(search_lock_);
  outcome_.nodes += nodes;
  if (options_.on_search) options_.on_search(nodes);
}

void TreeSolver::run_batch(std::size_t count, const std::function<void(std::size_t)>& task) {
  std::vector<std::vector<std::uint64_t>> tallies(count);
  run_parallel(count, threads(), [&](std::size_t t) {
    batch_tally = &tallies[t];
    task(t);
    batch_tally = nullptr;
  });
  for (const auto& tally : tallies) {
    for (const std::uint64_t nodes : tally) count_search(nodes);
  }
}

std::vector<Bitset> TreeSolver::full_domains(const std::vector<VariableId>& variables) const {
  std::vector<Bitset> domains;
  for (const VariableId x : variables) domains.emplace_back(model_.domain_size(x), true);
  return domains;
}

TreeOutcome TreeSolver::solve() {
  check_tree();
  tables_.assign(tree_.clusters.size(), {});
  bool started = true;
  if (options_.known_plans.empty()) {
    if (options_.keep_every_link_only) {
      throw Error("solve_tree: the search for a plan keeping every link alone needs a known plan");
    }
    started = solve_alone();
  } else {
    start_from_known_plans();
  }
  // Stopped during the search for a plan keeping every link: nothing more is proven.
  if (started && !bound_meets_best() && !keep_every_link()) return outcome_;
  if (options_.keep_every_link_only) {
    if (bound_meets_best()) {
      outcome_.status = TreeStatus::kOptimal;
      outcome_.lower_bound = outcome_.cost;
      outcome_.stop_reason = StopReason::kCompleted;
    } else {
      note_stop(StopReason::kBudget);
    }
    return outcome_;
  }
  if (started) {
    bool complete = true;
    for (const std::size_t c : order_) {
      // Costs are never negative, so a plan as cheap as the bound is optimal: no cluster left
      // needs eliminating.
      if (bound_meets_best()) break;
      if (!eliminate(c)) {
        complete = false;
        break;
      }
      ++outcome_.clusters_eliminated;
      raise_lower_bound();
      offer_read_off();
    }
    if (complete) {
      outcome_.status = TreeStatus::kOptimal;
      outcome_.lower_bound = outcome_.cost;
      outcome_.stop_reason = StopReason::kCompleted;
    }
  }
  return outcome_;
}

// Before the proofs, a depth-first search for a plan that keeps every link, from the roots down:
// a cluster's assignment is searched with the label its parent asks for, and each child is asked
// for the label the assignment gives its link variable; a label a child cannot keep is struck from
// the variable and the cluster searched again. Each question is a dive, then a short search with
// arc consistency maintained, within a node budget for the whole search: it proves nothing, but
// where every link can be kept (the grids), it finds such a plan long before the elimination's
// proofs would, and a plan that costs nothing ends the run. The questions come one at a time, so
// the plan does not depend on the thread count; the second pass's revisions of large domains run
// on the solver's threads (ClusterSearch::use_threads). With a memo, answers from earlier calls
// from the same plan are reused.
bool TreeSolver::keep_every_link() {
  Assignment plan = alone_;
  bool kept = false;
  KeepEveryLinkMemo* memo = options_.keep_every_link_memo.get();
  if (memo != nullptr && memo->from != alone_) {
    memo->from = alone_;
    memo->answers = {};
  }
  if (memo != nullptr && !memo->rows) memo->rows = std::make_shared<KeepEveryLinkRowStore>();
  keep_all_rows_ = memo != nullptr ? memo->rows : std::make_shared<KeepEveryLinkRowStore>();
  bool cut_short = false;  // some pass ran out of its work
  for (const bool thorough : {false, true}) {
    keep_all_thorough_ = thorough;
    // The pass works on the memo's answers and hands them back, grown, once the plan is read off.
    KeepEveryLinkMemo::Answers* remembered = memo ? &memo->answers[thorough ? 1 : 0] : nullptr;
    if (remembered != nullptr) kept_.swap(*remembered);
    const double share =
        thorough || !options_.keep_every_link_thorough ? 1.0 : options_.keep_every_link_dive_share;
    keep_all_limit_ =
        static_cast<std::uint64_t>(share * static_cast<double>(options_.keep_every_link_work));
    kept = true;
    for (std::size_t c = 0; c < tree_.clusters.size() && kept; ++c) {
      if (tree_.links[c]) continue;
      const auto values = keep_links_below(c, std::nullopt);
      if (values) read_off_kept(c, *values, plan);
      kept = values.has_value();
    }
    cut_short = cut_short || keep_all_work_ >= keep_all_limit_;
    // Whether work is left for the second pass goes by the whole budget, not the first's share.
    keep_all_limit_ = options_.keep_every_link_work;
    if (remembered != nullptr) kept_.swap(*remembered);
    if (kept || keep_all_spent() || !options_.keep_every_link_thorough) break;
    kept_.clear();
  }
  outcome_.keep_every_link_exhausted = !kept && !cut_short && !keep_all_stopped_;
  if (kept) {
    const double cost = tree_cost(tree_, plan);
    if (!outcome_.best || cost < outcome_.cost) {
      outcome_.best = plan;
      outcome_.cost = cost;
      if (options_.on_improvement) options_.on_improvement(plan, cost);
    }
  }
  kept_.clear();
  pass_depths_.clear();
  // The elimination after it makes rows of its own.
  if (!options_.keep_every_link_only) {
    if (memo != nullptr) memo->rows.reset();
    keep_all_rows_.reset();
  }
  return !keep_all_stopped_;
}

// How many clusters below c a label must pass through before a variable takes it that passes it
// to no cluster with children of its own; kFar when no variable of c can take it.
std::size_t TreeSolver::pass_depth(std::size_t c, std::int64_t label) {
  const auto [it, fresh] = pass_depths_.try_emplace({c, label}, kFar);
  if (!fresh) return it->second;
  std::size_t depth = kFar;
  for (const VariableId y : tree_.clusters[c]) {
    if (model_.values_with_label(y, label).empty()) continue;
    std::size_t below = 0;
    for (const std::size_t child : children_[c]) {
      if (tree_.links[child]->variable != y || children_[child].empty()) continue;
      const std::size_t d = pass_depth(child, label);
      below = d == kFar ? kFar : d + 1;
    }
    depth = std::min(depth, below);
  }
  pass_depths_[{c, label}] = depth;
  return depth;
}

void TreeSolver::read_off_kept(std::size_t c, const std::vector<std::size_t>& values,
                               Assignment& plan) const {
  for (std::size_t i = 0; i < values.size(); ++i) {
    plan.assign(tree_.clusters[c][i], ValueId(values[i]));
  }
  for (const std::size_t child : children_[c]) {
    const VariableId x = tree_.links[child]->variable;
    const auto& kept = kept_.at({child, model_.label(x, plan.value(x))});
    read_off_kept(child, *kept, plan);
  }
}

// One question of the search for a plan keeping every link: an assignment within `domains`, the
// cheapest (most preferred) first, from a dive or else a short search with arc consistency
// maintained; none when neither found one (not a proof when the nodes ran out).
std::optional<ClusterSolution> TreeSolver::keep_all_question(RowCache& rows,
                                                             const ClusterCosts& preference,
                                                             const std::vector<Bitset>& domains,
                                                             Rng& rng) {
  // The search's work left bounds this question too: one question can fill rows by the million.
  const std::uint64_t left = keep_all_limit_ - keep_all_work_;
  const std::uint64_t before = rows.checks();
  const ClusterSearch* current = nullptr;
  std::uint64_t nodes = 0;  // of the searches before `current`
  bool spent = false;
  const StopConditionPtr stop = stop_when([&] {
    if (options_.stop) {
      if (const StopReason outer = options_.stop->check(); outer != StopReason::kNone) return outer;
    }
    spent = rows.checks() - before + nodes + current->nodes() >= left;
    return spent ? StopReason::kBudget : StopReason::kNone;
  });
  StopReason stopped = StopReason::kNone;
  // One search of the question, polled at every node, its nodes counted.
  const auto ask = [&](std::size_t revise_limit, const auto& search_with) {
    ClusterSearch search(rows, preference, stop, revise_limit);
    search.poll_every(1);
    search.use_threads(threads());
    current = &search;
    std::optional<ClusterSolution> found = search_with(search);
    count_search(search.nodes());
    nodes += search.nodes();
    stopped = search.stop_reason();
    return found;
  };
  std::optional<ClusterSolution> solution = ask(ClusterSearch::kSmallDomain, [&](auto& search) {
    return search.probe(domains, kInfinity, kKeepAllQuestionNodes, &rng);
  });
  if (!solution && stopped == StopReason::kNone) {
    if (!keep_all_thorough_) {
      solution = ask(ClusterSearch::kSmallDomain, [&](auto& search) {
        return search.probe(domains, kInfinity, kKeepAllLongerDiveNodes, &rng);
      });
    } else {
      solution = ask(Bitset::npos, [&](auto& search) {
        search.run(
            domains, kInfinity, true, [](const auto&) {}, kKeepAllQuestionNodes);
        return search.best();
      });
    }
  }
  const std::uint64_t asked = rows.checks() - before;
  keep_all_work_ += asked + nodes;
  count_checks(asked);
  if (spent) return std::nullopt;  // the caller sees the work spent
  if (stopped != StopReason::kNone) {
    keep_all_stopped_ = true;
    note_stop(stopped);
    return std::nullopt;
  }
  return solution;
}

std::optional<std::vector<std::size_t>> TreeSolver::keep_links_below(
    std::size_t c, std::optional<std::int64_t> label) {
  if (label) {
    if (const auto it = kept_.find({c, *label}); it != kept_.end()) return it->second;
  }
  const auto& variables = tree_.clusters[c];
  // Not costs but a value order: the best plan's value first, then its label's other values, then
  // by how far down the tree a child would have to pass the label up (each cluster on the way
  // costs a question).
  std::vector<std::vector<double>> preference;
  for (const VariableId x : tree_.clusters[c]) {
    const ValueId known = alone_.value(x);
    const std::int64_t known_label = model_.label(x, known);
    std::vector<double> order(model_.domain_size(x), 0.0);
    for (std::size_t v = 0; v < order.size(); ++v) {
      const std::int64_t l = model_.label(x, ValueId(v));
      std::size_t depth = kFar;
      for (const std::size_t child : children_[c]) {
        if (tree_.links[child]->variable == x) depth = std::min(depth, pass_depth(child, l));
      }
      order[v] = 2.0 + static_cast<double>(depth);
    }
    for (const ValueId v : model_.values_with_label(x, known_label)) order[v.index()] = 1.0;
    order[known.index()] = 0.0;
    preference.push_back(std::move(order));
  }
  const ClusterCosts costs = ClusterCosts::from_values(std::move(preference));
  // Per cluster variable, the children linked to it.
  std::vector<std::vector<std::size_t>> linked(variables.size());
  for (const std::size_t child : children_[c]) {
    const auto at = std::find(variables.begin(), variables.end(), tree_.links[child]->variable);
    linked[static_cast<std::size_t>(at - variables.begin())].push_back(child);
  }
  std::optional<std::vector<std::size_t>> found;
  Rng rng = probe_rng(c, label.value_or(-3));
  for (std::size_t holder = 0; holder < variables.size() && !found && !keep_all_spent(); ++holder) {
    std::vector<Bitset> domains = full_domains(variables);
    if (label && !domains[holder].intersect(label_values(variables[holder], *label))) continue;
    if (!label && holder > 0) break;
    while (!found && !keep_all_spent()) {
      const std::optional<ClusterSolution> solution = keep_all_question(
          keep_all_rows_->of(c, model_, variables, tree_.compatibility), costs, domains, rng);
      // Before the children are asked, so that the rows kept stay bounded however deep the tree.
      keep_all_rows_->trim(options_.keep_every_link_row_bytes);
      if (!solution) break;
      bool all_kept = true;
      for (std::size_t i = 0; i < variables.size() && all_kept; ++i) {
        const std::int64_t asked = model_.label(variables[i], ValueId(solution->values[i]));
        for (const std::size_t child : linked[i]) {
          if (keep_links_below(child, asked)) continue;
          // The child cannot keep this label: no value of i with it is worth trying again.
          domains[i].remove(label_values(variables[i], asked));
          all_kept = false;
          break;
        }
      }
      if (all_kept) found = solution->values;
    }
  }
  // An assignment found holds whatever the work left; a label not found is only worth keeping
  // when no question was cut short.
  if (label && (found || !keep_all_spent())) kept_[{c, *label}] = found;
  release(c);
  return found;
}

// Phase 1: every cluster alone, in parallel, the outcomes read in cluster order; the plan that
// breaks every link it must.
bool TreeSolver::solve_alone() {
  alone_ = Assignment(model_.num_variables());
  std::vector<AloneOutcome> outcomes(tree_.clusters.size());
  for (std::size_t first = 0; first < outcomes.size(); first += kAloneBatch) {
    const std::size_t count = std::min(kAloneBatch, outcomes.size() - first);
    run_batch(count, [&](std::size_t t) { outcomes[first + t] = search_alone(first + t); });
    const StopReason stopped = options_.stop ? options_.stop->check() : StopReason::kNone;
    if (stopped == StopReason::kNone) continue;
    for (std::size_t c = first + count; c < outcomes.size(); ++c) outcomes[c].stop_reason = stopped;
    break;
  }
  for (std::size_t c = 0; c < outcomes.size(); ++c) {
    if (outcomes[c].stop_reason != StopReason::kNone) return note_stop(outcomes[c].stop_reason);
    if (!outcomes[c].found) {
      outcome_.status = TreeStatus::kInfeasible;
      outcome_.stop_reason = StopReason::kCompleted;
      outcome_.infeasible = TreeInfeasibility{c, explain_infeasible(c)};
      return false;
    }
    const auto& values = outcomes[c].found->values;
    for (std::size_t i = 0; i < values.size(); ++i) {
      alone_.assign(tree_.clusters[c][i], ValueId(values[i]));
    }
  }
  outcome_.best = alone_;
  outcome_.cost = tree_cost(tree_, alone_);
  if (options_.on_improvement) options_.on_improvement(alone_, outcome_.cost);
  return true;
}

// The known plans instead of phase 1: each is checked against every hard constraint, and the
// cheapest becomes the best plan and the base of the plans read off later.
void TreeSolver::start_from_known_plans() {
  for (const Assignment& plan : options_.known_plans) {
    if (plan.size() != model_.num_variables() || !plan.complete()) {
      throw Error("solve_tree: a known plan does not assign every variable");
    }
    for (std::size_t h = 0; h < model_.num_hard_constraints(); ++h) {
      const auto& constraint = model_.hard_constraint(HardConstraintId(h));
      if (!model_.consistent(HardConstraintId(h), constraint.first, plan.value(constraint.first),
                             plan.value(constraint.second))) {
        throw Error("solve_tree: a known plan breaks a hard constraint");
      }
    }
    const double cost = tree_cost(tree_, plan);
    if (outcome_.best && cost >= outcome_.cost) continue;
    outcome_.best = plan;
    outcome_.cost = cost;
  }
  alone_ = *outcome_.best;
}

// The known plans' values in cluster c, at the costs of c's values, cheapest first (the first of
// equal ones kept first), each assignment once.
std::vector<ClusterSolution> TreeSolver::known_solutions(std::size_t c,
                                                         const ClusterCosts& costs) const {
  std::vector<ClusterSolution> solutions;
  for (const Assignment& plan : options_.known_plans) {
    ClusterSolution solution;
    for (const VariableId x : tree_.clusters[c]) solution.values.push_back(plan.value(x).index());
    const bool seen = std::any_of(solutions.begin(), solutions.end(),
                                  [&](const auto& s) { return s.values == solution.values; });
    if (seen) continue;
    solution.cost = costs.total(solution.values);
    solutions.push_back(std::move(solution));
  }
  std::stable_sort(solutions.begin(), solutions.end(),
                   [](const auto& a, const auto& b) { return a.cost < b.cost; });
  return solutions;
}

// Some assignment of cluster c; from any thread.
TreeSolver::AloneOutcome TreeSolver::search_alone(std::size_t c) {
  RowCache rows(model_, tree_.clusters[c], tree_.compatibility);
  const ClusterCosts costs = zero_costs(rows);
  ClusterSearch search(rows, costs, options_.stop);
  AloneOutcome result;
  result.found = probe_with_restarts(c, search, full_domains(tree_.clusters[c]));
  if (!result.found && search.stop_reason() == StopReason::kNone) {
    const bool finished =
        search.run(full_domains(tree_.clusters[c]), kInfinity, true, [](const auto&) {});
    count_search(search.nodes());
    if (finished) result.found = search.best();
  }
  count_checks(rows);
  release(c);
  result.stop_reason = search.stop_reason();
  return result;
}

// Dives with a doubling node budget, the first in domain order and the others in random orders
// drawn from a generator seeded by the cluster (so the answer depends on nothing else): a tight
// cluster can leave one value order stuck where another succeeds at once.
std::optional<ClusterSolution> TreeSolver::probe_with_restarts(std::size_t c, ClusterSearch& search,
                                                               const std::vector<Bitset>& domains) {
  Rng rng = probe_rng(c, -1);
  std::uint64_t budget = kFirstProbeNodes;
  for (int attempt = 0; attempt < kProbeRestarts; ++attempt, budget *= 2) {
    auto found = search.probe(domains, kInfinity, budget, attempt == 0 ? nullptr : &rng);
    count_search(search.nodes());
    if (found || search.stop_reason() != StopReason::kNone) return found;
  }
  return std::nullopt;
}

// The smallest conflict among: one variable with an empty domain, two variables that cannot
// both take values, the whole cluster.
std::vector<VariableId> TreeSolver::explain_infeasible(std::size_t c) {
  const auto& variables = tree_.clusters[c];
  for (const VariableId x : variables) {
    if (model_.domain_size(x) == 0) return {x};
  }
  for (std::size_t i = 0; i < variables.size(); ++i) {
    for (std::size_t j = i + 1; j < variables.size(); ++j) {
      if (!has_assignment({variables[i], variables[j]})) return {variables[i], variables[j]};
    }
  }
  return variables;
}

// Whether the variables alone have an assignment (true when stopped: nothing proven).
bool TreeSolver::has_assignment(const std::vector<VariableId>& variables) {
  RowCache rows(model_, variables, tree_.compatibility);
  const ClusterCosts costs = zero_costs(rows);
  ClusterSearch search(rows, costs, options_.stop);
  const bool finished = search.run(full_domains(variables), kInfinity, true, [](const auto&) {});
  count_search(search.nodes());
  return !finished || search.best().has_value();
}

// Phase 2 for one cluster, its children done: f* first, then f(C, l) for every label l of the
// parent's link variable that the search for f* did not settle.
bool TreeSolver::eliminate(std::size_t c) {
  RowCache rows(model_, tree_.clusters[c], tree_.compatibility);
  const ClusterCosts costs = costs_of(c);
  wanted_ = wanted_labels(c);
  ClusterTable& table = tables_[c];
  bool complete = find_least(c, rows, costs);
  if (complete && tree_.links[c]) {
    const double cap = table.least + tree_.links[c]->cost;
    std::erase_if(table.by_label, [cap](const auto& entry) { return entry.second.cost >= cap; });
    complete = query_labels(c, rows, costs);
  }
  count_checks(rows);
  release(c);
  table.solved = complete;
  return complete;
}

// f*(c) and an assignment reaching it. A dive gives a first bound cheaply; branch and bound then
// looks only for better.
bool TreeSolver::find_least(std::size_t c, RowCache& rows, const ClusterCosts& costs) {
  ClusterSearch search(rows, costs, options_.stop);
  const auto keep = [&](const ClusterSolution& s) { record(c, s, kInfinity, nullptr); };
  std::optional<ClusterSolution> least;
  // A known plan's part in c is a first bound where a dive could take long to find any (the
  // grids' five-robot cells); the dive is for the clusters without one.
  for (const ClusterSolution& known : known_solutions(c, costs)) {
    keep(known);
    if (!least) least = known;
  }
  if (!least) {
    Rng rng = probe_rng(c, -2);
    least = search.probe(full_domains(tree_.clusters[c]), kInfinity, kProbeNodes, &rng);
    count_search(search.nodes());
    if (least) keep(*least);
  }
  const bool finished =
      search.run(full_domains(tree_.clusters[c]), least ? least->cost : kInfinity, false, keep);
  count_search(search.nodes());
  if (!finished) return note_stop(search.stop_reason());
  if (search.best()) least = search.best();
  tables_[c].least = least->cost;
  tables_[c].least_values = least->values;
  return true;
}

// A value's cost: per child linked to its variable, min(f(child, label), f*(child) + cost).
ClusterCosts TreeSolver::costs_of(std::size_t c) const {
  const auto& variables = tree_.clusters[c];
  std::vector<std::vector<double>> costs;
  for (const VariableId x : variables) {
    std::vector<double> of_value(model_.domain_size(x), 0.0);
    for (const std::size_t child : children_[c]) {
      if (tree_.links[child]->variable != x) continue;
      for (std::size_t v = 0; v < of_value.size(); ++v) {
        of_value[v] += link_cost(child, model_.label(x, ValueId(v)));
      }
    }
    costs.push_back(std::move(of_value));
  }
  return ClusterCosts::from_values(std::move(costs));
}

double TreeSolver::link_cost(std::size_t child, std::int64_t label) const {
  const ClusterTable& table = tables_[child];
  const double broken = table.least + tree_.links[child]->cost;
  const auto it = table.by_label.find(label);
  return it == table.by_label.end() ? broken : std::min(it->second.cost, broken);
}

// The labels of the parent's link variable that some variable of c can take.
std::vector<std::int64_t> TreeSolver::wanted_labels(std::size_t c) const {
  std::vector<std::int64_t> wanted;
  if (!tree_.links[c]) return wanted;
  const VariableId link = tree_.links[c]->variable;
  for (std::size_t v = 0; v < model_.domain_size(link); ++v) {
    const std::int64_t label = model_.label(link, ValueId(v));
    const bool present =
        std::any_of(tree_.clusters[c].begin(), tree_.clusters[c].end(),
                    [&](VariableId x) { return !model_.values_with_label(x, label).empty(); });
    if (present) wanted.push_back(label);
  }
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  return wanted;
}

Bitset TreeSolver::label_values(VariableId x, std::int64_t label) const {
  Bitset values(model_.domain_size(x));
  for (const ValueId v : model_.values_with_label(x, label)) values.set(v.index());
  return values;
}

// A solution found in c bounds f(c, l) for every wanted label it takes.
void TreeSolver::record(std::size_t c, const ClusterSolution& solution, double cap,
                        std::mutex* lock) {
  if (solution.cost >= cap || wanted_.empty()) return;
  std::unique_lock guard = lock ? std::unique_lock(*lock) : std::unique_lock<std::mutex>();
  auto& by_label = tables_[c].by_label;
  for (std::size_t i = 0; i < solution.values.size(); ++i) {
    const std::int64_t label = model_.label(tree_.clusters[c][i], ValueId(solution.values[i]));
    if (!std::binary_search(wanted_.begin(), wanted_.end(), label)) continue;
    const auto it = by_label.find(label);
    if (it == by_label.end() || solution.cost < it->second.cost) by_label[label] = solution;
  }
}

// The labels not settled yet go in batches of kLabelBatch: the queries of one batch run in
// parallel, each bounded only by what was known before the batch and what it finds itself, and
// their solutions are recorded after the batch in label order. So every search, its nodes and
// the table do not depend on the thread count or on which query finishes first.
bool TreeSolver::query_labels(std::size_t c, RowCache& rows, const ClusterCosts& costs) {
  const ClusterTable& table = tables_[c];
  const double cap = table.least + tree_.links[c]->cost;
  const auto settled = [&](std::int64_t label) {
    const auto it = table.by_label.find(label);
    return it != table.by_label.end() && it->second.cost <= table.least;
  };
  std::size_t next = 0;
  while (next < wanted_.size()) {
    std::vector<std::int64_t> batch;
    for (; next < wanted_.size() && batch.size() < kLabelBatch; ++next) {
      if (!settled(wanted_[next])) batch.push_back(wanted_[next]);
    }
    std::vector<std::vector<ClusterSolution>> found(batch.size());
    std::vector<char> finished(batch.size(), 0);
    run_batch(batch.size(), [&](std::size_t t) {
      finished[t] = query_label(c, batch[t], rows, costs, found[t]) ? 1 : 0;
    });
    for (const auto& solutions : found) {
      for (const ClusterSolution& solution : solutions) record(c, solution, cap, nullptr);
    }
    if (std::count(finished.begin(), finished.end(), 0) != 0) return false;
  }
  return true;
}

// f(c, label): for each variable that can take the label, the best assignment with it there,
// each better one found appended to `found`. A dive first: most labels that can be kept are kept
// by the first values it tries.
bool TreeSolver::query_label(std::size_t c, std::int64_t label, RowCache& rows,
                             const ClusterCosts& costs, std::vector<ClusterSolution>& found) {
  const ClusterTable& table = tables_[c];
  double bound = table.least + tree_.links[c]->cost;
  if (const auto it = table.by_label.find(label); it != table.by_label.end()) {
    bound = std::min(bound, it->second.cost);
  }
  const auto keep = [&](const ClusterSolution& s) {
    if (s.cost >= bound) return;
    bound = s.cost;
    found.push_back(s);
  };
  ClusterSearch search(rows, costs, options_.stop);
  Rng rng = probe_rng(c, label);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::vector<Bitset> domains = full_domains(tree_.clusters[c]);
    if (!domains[i].intersect(label_values(rows.variable(i), label))) continue;
    if (bound <= table.least) return true;
    if (const auto dived = search.probe(domains, bound, kProbeNodes, &rng)) keep(*dived);
    count_search(search.nodes());
    if (search.stop_reason() == StopReason::kNone && bound <= table.least) return true;
    if (!prove_label(search, std::move(domains), bound, keep)) {
      std::lock_guard guard(search_lock_);
      note_stop(search.stop_reason());
      return false;
    }
  }
  return true;
}

// Branch and bound with forward checking for kForwardCheckingNodes nodes, which settles most
// labels of the staircases, whose large domains make each revision costly; then, when the nodes
// ran out, again with arc consistency maintained on every domain, which gives the grids' proofs
// that no assignment keeps a label in thousands of nodes where forward checking took millions.
// False when stopped (the reason in `quick`).
bool TreeSolver::prove_label(ClusterSearch& quick, std::vector<Bitset> domains, const double& bound,
                             const std::function<void(const ClusterSolution&)>& keep) {
  if (quick.stop_reason() != StopReason::kNone) return false;
  const bool finished = quick.run(domains, bound, false, keep, kForwardCheckingNodes);
  count_search(quick.nodes());
  if (finished || !quick.exhausted()) return finished;
  ClusterSearch thorough(quick.rows(), quick.costs(), options_.stop, Bitset::npos);
  const bool proven = thorough.run(std::move(domains), bound, false, keep);
  count_search(thorough.nodes());
  if (!proven) quick.adopt_stop(thorough.stop_reason());
  return proven;
}

// The best plan known: solved subtrees read off from their roots down, the rest as solved alone.
void TreeSolver::offer_read_off() {
  Assignment plan = alone_;
  for (std::size_t c = 0; c < tree_.clusters.size(); ++c) {
    const auto& link = tree_.links[c];
    const bool top = !link || !tables_[link->parent].solved;
    if (tables_[c].solved && top) read_off(c, tables_[c].least_values, plan);
  }
  const double cost = tree_cost(tree_, plan);
  if (outcome_.best && cost >= outcome_.cost) return;
  outcome_.best = plan;
  outcome_.cost = cost;
  if (options_.on_improvement) options_.on_improvement(plan, cost);
}

void TreeSolver::read_off(std::size_t c, const std::vector<std::size_t>& values, Assignment& plan) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    plan.assign(tree_.clusters[c][i], ValueId(values[i]));
  }
  for (const std::size_t child : children_[c]) {
    const VariableId x = tree_.links[child]->variable;
    const std::int64_t label = model_.label(x, plan.value(x));
    read_off(child, child_values(child, label), plan);
  }
}

// The child's assignment under a parent whose link variable has `label`: one keeping the label
// when that is cheaper than breaking the link, else the child's best. Threads find the label's
// assignments in any order, so it is searched again, in one thread, once per label: the plan
// does not depend on the thread count.
std::vector<std::size_t> TreeSolver::child_values(std::size_t child, std::int64_t label) {
  const ClusterTable& table = tables_[child];
  const auto it = table.by_label.find(label);
  if (it == table.by_label.end()) return table.least_values;
  auto [cached, fresh] = read_off_values_.try_emplace({child, label});
  if (fresh) {
    cached->second = resolve_label(child, label, it->second.cost).value_or(it->second.values);
  }
  return cached->second;
}

std::optional<std::vector<std::size_t>> TreeSolver::resolve_label(std::size_t c, std::int64_t label,
                                                                  double cost) {
  RowCache rows(model_, tree_.clusters[c], tree_.compatibility);
  const ClusterCosts costs = costs_of(c);
  ClusterSearch search(rows, costs, options_.stop);
  Rng rng = probe_rng(c, label);
  std::optional<std::vector<std::size_t>> found;
  for (std::size_t i = 0; i < rows.size() && !found; ++i) {
    std::vector<Bitset> domains = full_domains(tree_.clusters[c]);
    if (!domains[i].intersect(label_values(rows.variable(i), label))) continue;
    if (auto dived = search.probe(domains, just_above(cost), kProbeNodes, &rng)) {
      found = dived->values;
    } else if (search.stop_reason() == StopReason::kNone) {
      search.run(std::move(domains), just_above(cost), true, [](const auto&) {});
      if (search.best()) found = search.best()->values;
    }
    count_search(search.nodes());
  }
  count_checks(rows);
  release(c);
  return found;
}

void TreeSolver::raise_lower_bound() {
  double bound = 0.0;
  for (std::size_t c = 0; c < tree_.clusters.size(); ++c) {
    const auto& link = tree_.links[c];
    const bool top = !link || !tables_[link->parent].solved;
    if (tables_[c].solved && top) bound += tables_[c].least;
  }
  if (bound <= outcome_.lower_bound) return;
  outcome_.lower_bound = bound;
  if (options_.on_lower_bound) options_.on_lower_bound(bound);
}

}  // namespace

void ConcurrentCompatibility::answer_row(VariableId x, ValueId u, VariableId y, const Bitset& asked,
                                         bool stop_at_first, Bitset& answered,
                                         Bitset& consistent) const {
  for (std::size_t v = asked.first(); v != Bitset::npos; v = asked.next(v + 1)) {
    answered.set(v);
    if (!this->consistent(x, u, y, ValueId(v))) continue;
    consistent.set(v);
    if (stop_at_first) return;
  }
}

void ConcurrentCompatibility::release(const std::vector<VariableId>& /*variables*/) const {}

double tree_cost(const TreeCsp& tree, const Assignment& assignment) {
  const Model& model = *tree.model;
  double cost = 0.0;
  for (std::size_t c = 0; c < tree.clusters.size(); ++c) {
    const auto& link = tree.links[c];
    if (!link) continue;
    const std::int64_t label = model.label(link->variable, assignment.value(link->variable));
    const bool holds =
        std::any_of(tree.clusters[c].begin(), tree.clusters[c].end(),
                    [&](VariableId x) { return model.label(x, assignment.value(x)) == label; });
    if (!holds) cost += link->cost;
  }
  return cost;
}

TreeOutcome solve_tree(const TreeCsp& tree, const TreeSolveOptions& options) {
  TreeSolver solver(tree, options);
  return solver.solve();
}

}  // namespace tenon::csp
