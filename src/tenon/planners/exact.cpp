// The exact planner: the grasp CSP is tree-structured (every assembly feeds at most one later
// operation, and a transfer couples an operation only to the one that made its input, only
// through the grasp), so cluster-tree elimination over the operations solves it exactly, from the
// leaves to the root (csp::solve_tree).

#include <algorithm>
#include <atomic>
#include <functional>
#include <limits>

#include "tenon/core/parallel.h"
#include "tenon/csp/tree_elimination.h"
#include "tenon/planners/planner.h"

namespace tenon::planners {
namespace {

// Robots posed on first use and kept for the variables of the operations being solved, at most
// kCapacity values at once (about 2.3 KB each for the youBot); past that a value is posed again
// for each row that needs it. Thread-safe: a slot is published once, by compare-and-swap.
class PosedValues {
 public:
  static constexpr std::size_t kCapacity = 131072;

  PosedValues(const domain::RobotCollisionQuery& query, const domain::Domains& domains)
      : query_(query), slots_(domains.variables.size()) {
    for (std::size_t x = 0; x < slots_.size(); ++x) {
      slots_[x] = std::vector<std::atomic<robot::WorldBodies*>>(domains.variables[x].values.size());
    }
  }
  ~PosedValues() {
    for (std::size_t x = 0; x < slots_.size(); ++x) release(VariableId(x));
  }
  PosedValues(const PosedValues&) = delete;
  PosedValues& operator=(const PosedValues&) = delete;

  // Value u of x posed: kept, or in `scratch` when the store is full.
  const robot::WorldBodies& get(VariableId x, ValueId u, robot::WorldBodies& scratch) const {
    auto& slot = slots_[x.index()][u.index()];
    if (const robot::WorldBodies* kept = slot.load(std::memory_order_acquire)) return *kept;
    if (stored_.fetch_add(1) >= kCapacity) {
      stored_.fetch_sub(1);
      query_.pose_uncached(x, u, scratch);
      return scratch;
    }
    auto posed = std::make_unique<robot::WorldBodies>();
    query_.pose_uncached(x, u, *posed);
    robot::WorldBodies* expected = nullptr;
    if (slot.compare_exchange_strong(expected, posed.get(), std::memory_order_acq_rel)) {
      return *posed.release();
    }
    stored_.fetch_sub(1);
    return *expected;
  }

  // Not while another thread asks about x.
  void release(VariableId x) const {
    for (auto& slot : slots_[x.index()]) {
      if (robot::WorldBodies* kept = slot.exchange(nullptr)) {
        delete kept;
        stored_.fetch_sub(1);
      }
    }
  }

 private:
  const domain::RobotCollisionQuery& query_;
  mutable std::vector<std::vector<std::atomic<robot::WorldBodies*>>> slots_;
  mutable std::atomic<std::size_t> stored_{0};
};

// The robot-robot collision query without its memo, which is not thread-safe (the tree solver
// keeps every answer it needs in its compatibility rows), answering a row with one posing of its
// value. Counts what it answered, for the query's statistics.
class CollisionCompatibility final : public csp::ConcurrentCompatibility {
 public:
  CollisionCompatibility(const domain::RobotCollisionQuery& query, const domain::Domains& domains)
      : query_(query), domains_(domains), posed_(query, domains) {}

  bool consistent(VariableId x, ValueId u, VariableId y, ValueId v) const override {
    queries_.fetch_add(1, std::memory_order_relaxed);
    if (!query_.robots_overlap(x, u, y, v)) {
      broad_phase_rejects_.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
    narrow_phase_.fetch_add(1, std::memory_order_relaxed);
    robot::WorldBodies scratch_u, scratch_v;
    return !query_.bodies_collide(posed_.get(x, u, scratch_u), posed_.get(y, v, scratch_v));
  }

  void answer_row(VariableId x, ValueId u, VariableId y, const csp::Bitset& asked,
                  bool stop_at_first, csp::Bitset& answered,
                  csp::Bitset& consistent) const override {
    const geometry::Aabb& box_u = domains_.variable(x).robot_aabbs[u.index()];
    const auto& boxes_y = domains_.variable(y).robot_aabbs;
    robot::WorldBodies scratch_u, scratch_v;
    const robot::WorldBodies* posed_u = nullptr;
    std::uint64_t asked_count = 0, narrow = 0;
    for (std::size_t v = asked.first(); v != csp::Bitset::npos; v = asked.next(v + 1)) {
      answered.set(v);
      ++asked_count;
      bool free = !box_u.overlaps(boxes_y[v]);
      if (!free) {
        ++narrow;
        if (posed_u == nullptr) posed_u = &posed_.get(x, u, scratch_u);
        free = !query_.bodies_collide(*posed_u, posed_.get(y, ValueId(v), scratch_v));
      }
      if (!free) continue;
      consistent.set(v);
      if (stop_at_first) break;
    }
    queries_.fetch_add(asked_count, std::memory_order_relaxed);
    broad_phase_rejects_.fetch_add(asked_count - narrow, std::memory_order_relaxed);
    narrow_phase_.fetch_add(narrow, std::memory_order_relaxed);
  }

  void release(const std::vector<VariableId>& variables) const override {
    for (const VariableId x : variables) posed_.release(x);
  }

  [[nodiscard]] domain::RobotCollisionQuery::Statistics statistics() const {
    domain::RobotCollisionQuery::Statistics answered;
    answered.queries = queries_.load();
    answered.broad_phase_rejects = broad_phase_rejects_.load();
    answered.narrow_phase_queries = narrow_phase_.load();
    return answered;
  }

 private:
  const domain::RobotCollisionQuery& query_;
  const domain::Domains& domains_;
  PosedValues posed_;
  mutable std::atomic<std::uint64_t> queries_{0};
  mutable std::atomic<std::uint64_t> broad_phase_rejects_{0};
  mutable std::atomic<std::uint64_t> narrow_phase_{0};
};

// One cluster per operation; the producer of each sequential pair links to the consumer's
// variable that holds what it made, at the pair's regrasp cost.
csp::TreeCsp grasp_tree(GraspCsp& csp) {
  csp::TreeCsp tree;
  tree.model = &csp.model();
  const auto& problem = csp.problem();
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    tree.clusters.push_back(csp.operation_variables(OperationId(o)));
  }
  tree.links.resize(tree.clusters.size());
  for (std::size_t s = 0; s < csp.slots().size(); ++s) {
    const TransferSlot& slot = csp.slot(SlotIndex(s));
    auto& link = tree.links.at(slot.pair.producer.index());
    if (link) throw Error("exact planner: an operation's output goes to two operations");
    link = csp::TreeLink{slot.pair.consumer.index(), slot.consumer_variable,
                         csp.regrasp_cost(SlotIndex(s))};
  }
  return tree;
}

// A plan that breaks at most one transfer in this many is close enough for the second pass of the
// search for a plan keeping every link to be worth its checks during the warm start: Grid-3x3's
// and Grid-4x4's warm starts stall at one in 22 and one in 27, the chair's (whose optimum is a
// regrasp) at one in 10.
constexpr int kCloseShare = 16;
// With its second pass on, a probe leaves its dives this share of its work and the rest to that
// pass: from a close plan of the coarse Grid-2x2 the dives took a whole probe's work and found
// nothing, where the second pass finds a plan keeping every link within half of it; the dives that
// succeeded from Grid-3x3's close plans took a tenth.
constexpr double kCloseDiveShare = 0.25;

// Checks and nodes the search for a plan keeping every link may spend without a warm start.
constexpr std::uint64_t kWorkWithoutWarmStart = 1'000'000;

class ExactPlanner final : public Planner {
 public:
  ExactPlanner() : Planner(exact_planner_info()) {}

 protected:
  void run(Run& run) override {
    // No plan costs less than nothing (costs are never negative): the bound a stopped run records
    // and the progress line shows until the elimination proves more.
    run.raise_lower_bound(0.0);
    search(run);
    // An infeasible problem has no cost to bound.
    if (run.result.status == PlannerResult::Status::kInfeasible) run.result.lower_bound.reset();
  }

 private:
  static void search(Run& run) {
    std::vector<csp::Assignment> known_plans;
    std::uint64_t warm_start_checks = 0;
    // What the probes' searches for a plan keeping every link answered, for the next probe and for
    // the search after the warm start, when they start from the same plan.
    const auto memo = std::make_shared<csp::KeepEveryLinkMemo>();
    if (run.options.warm_start_passes > 0 &&
        !warm_start(run, known_plans, warm_start_checks, memo)) {
      return;
    }
    csp::TreeSolveOptions options = tree_options(run);
    options.known_plans = std::move(known_plans);
    options.keep_every_link_memo = memo;
    // The search for a plan keeping every link gets as much work as the warm start had: where no
    // such plan exists (the chair) it costs the proof no more than the warm start did, and after a
    // warm start ended by its patience it has the room it needs. Without a warm start, a fixed
    // amount.
    options.keep_every_link_work =
        run.options.warm_start_passes > 0 ? warm_start_checks : kWorkWithoutWarmStart;
    // The label queries run in parallel in fixed batches, so the plan and the search nodes do not
    // depend on the thread count.
    options.threads = thread_count(run.options.threads);
    options.on_lower_bound = [&run](double bound) { run.raise_lower_bound(bound); };
    finish(run, solve_grasp_tree(run, options));
  }

  // What every call of the tree solver shares: the run's stop, better plans offered to the run,
  // searches counted for the progress line and work budgets.
  static csp::TreeSolveOptions tree_options(Run& run) {
    csp::TreeSolveOptions options;
    options.stop = run.stop();
    options.on_improvement = [&run](const csp::Assignment& plan, double) {
      run.offer(plan, run.csp.transfer_count(plan));
    };
    // One search at a time (the tree solver serializes these calls), from any of its threads.
    options.on_search = [&run](std::uint64_t nodes) {
      run.count_solver_call(nodes);
      run.progress(run.best() ? run.csp.transfer_count(*run.best()) : 0);
    };
    return options;
  }

  // The grasp CSP as a tree over the operations, solved with the collision query's pieces from
  // the solver's threads; their questions join the query's statistics.
  static csp::TreeOutcome solve_grasp_tree(Run& run, const csp::TreeSolveOptions& options) {
    const CollisionCompatibility compatibility(run.csp.collision_query(), run.csp.domains());
    csp::TreeCsp tree = grasp_tree(run.csp);
    tree.compatibility = &compatibility;
    const csp::TreeOutcome outcome = csp::solve_tree(tree, options);
    run.csp.collision_query().count_external(compatibility.statistics());
    return outcome;
  }

  // What a search for a plan keeping every link from the warm start's best plan came to.
  enum class ProbeResult {
    kFound,        // a plan keeping every link, offered to the run
    kOutOfWork,    // none within its work: more work may find one
    kNoneFromHere  // none, and it ran to its end: no more work from this plan finds one
  };

  // The search for a plan keeping every link, from the warm start's best plan, within `work`
  // compatibility checks and search nodes. The warm start waits for it, so its second pass
  // revises large domains on every core.
  static ProbeResult keep_every_link_from(Run& run, const csp::Assignment& best, std::uint64_t work,
                                          const std::shared_ptr<csp::KeepEveryLinkMemo>& memo) {
    csp::TreeSolveOptions options = tree_options(run);
    options.keep_every_link_memo = memo;
    options.threads = thread_count(run.options.threads);
    options.known_plans = {best};
    options.keep_every_link_work = work;
    options.keep_every_link_only = true;
    // The second pass only from a plan that is close: from a far one it spends the probe's checks
    // and finds nothing.
    const int broken = run.csp.potential_transfers() - run.csp.transfer_count(best);
    options.keep_every_link_thorough = broken * kCloseShare <= run.csp.potential_transfers();
    options.keep_every_link_dive_share = kCloseDiveShare;
    const csp::TreeOutcome outcome = solve_grasp_tree(run, options);
    if (outcome.status == csp::TreeStatus::kOptimal && outcome.cost == 0.0) {
      return ProbeResult::kFound;
    }
    return outcome.keep_every_link_exhausted ? ProbeResult::kNoneFromHere : ProbeResult::kOutOfWork;
  }

  // The outer run's stop for the warm start, which also passes the inner run's new work on to the
  // outer run's counters at every check, so that a work budget of the outer run counts the warm
  // start too. The inner run checks it from its own thread only.
  //
  // Once the warm start has answered as many collision questions (kMemoHitsPerQuestion) since its
  // last better plan as up to it, it pauses for the search for a plan keeping every link
  // (`probe`, from that plan, within half as many compatibility checks and search nodes as the
  // questions so far) and ends if that search found one. After one that ran out of work, the next
  // pause comes after a quarter of the questions up to that plan, with twice the last one's work;
  // after one that ran to its end, none comes before a better plan, which brings its own pause
  // after as many questions as up to it. Min-conflicts finds the staircases' plans fast but
  // stalls a few regrasps short on the larger grids, where the row changes need a grasp passed
  // along through several operations; there the search for a plan keeping every link, from the
  // stalled plan, finds one.
  //
  // With a patience, it also ends the warm start, as out of budget, once it has answered that
  // many times as many collision questions since its last better plan as it had up to that plan
  // (PlannerOptions::warm_start_patience). Everything is counted in questions, not seconds, so
  // that the plan does not depend on the machine.
  class WarmStartStop final : public StopCondition {
   public:
    using Probe = std::function<ProbeResult(std::uint64_t work)>;
    WarmStartStop(Run& outer, std::shared_ptr<const PlannerProgress> inner, Probe probe)
        : outer_(outer), inner_(std::move(inner)), probe_(std::move(probe)), start_(answered()) {}

    [[nodiscard]] StopReason check() const override {
      const std::uint64_t calls = inner_->solver_calls(), nodes = inner_->search_nodes();
      if (calls > calls_seen_) {
        outer_.count_solver_calls(calls - calls_seen_, nodes - nodes_seen_);
        calls_seen_ = calls;
        nodes_seen_ = nodes;
      }
      if (const StopReason outer = outer_.stop_reason(); outer != StopReason::kNone) return outer;
      if (kept_every_link_) return StopReason::kBudget;
      if (!improved_) return StopReason::kNone;  // all-regrasps plan first
      const std::uint64_t since = answered_since_start();
      const std::uint64_t stalled = since - at_last_better_;
      const std::uint64_t patience = outer_.options.warm_start_patience;
      if (patience != 0 && stalled > patience * at_last_better_) return StopReason::kBudget;
      if (probe_ && stalled > next_pause_) {
        // The first probe from a plan gets half the questions so far, each later one twice the
        // last, all of them together at most kProbesPerQuestion times the questions.
        const std::uint64_t cap = kProbesPerQuestion * since;
        const std::uint64_t work = std::min(next_probe_work_ != 0 ? next_probe_work_ : since / 2,
                                            cap > probe_budgets_ ? cap - probe_budgets_ : 0);
        next_pause_ = stalled + at_last_better_ / kQuestionsBetweenProbes;
        if (work == 0) return StopReason::kNone;
        probe_budgets_ += work;
        next_probe_work_ = 2 * work;
        const std::uint64_t before = answered();
        const ProbeResult result = probe_(work);
        probed_ += answered() - before;
        kept_every_link_ = result == ProbeResult::kFound;
        // It would ask the same again from the same memo and find nothing again.
        if (result == ProbeResult::kNoneFromHere) next_pause_ = kNever;
        if (kept_every_link_) return StopReason::kBudget;
        return outer_.stop_reason();
      }
      return StopReason::kNone;
    }
    // Called on every better plan.
    void improved() {
      improved_ = true;
      at_last_better_ = answered_since_start();
      next_pause_ = at_last_better_;
      next_probe_work_ = 0;
    }
    // The collision questions the warm start answered since it began, the probes' not counted.
    [[nodiscard]] std::uint64_t answered_since_start() const {
      return answered() - start_ - probed_;
    }
    // A probe found a plan keeping every link (offered to the outer run).
    [[nodiscard]] bool kept_every_link() const { return kept_every_link_; }

   private:
    // After a probe that ran out of work, min-conflicts answers one in this many of the
    // questions up to the plan before the next probe: on Grid-3x3 (seeds 1 to 6) no plan close
    // enough for the second pass got better after its first probe, every plan keeping every link
    // came from a probe, and a probe from the same plan skips what the last one's memo holds.
    static constexpr std::uint64_t kQuestionsBetweenProbes = 4;
    // So that a close plan with no plan keeping every link behind it (a link no grasp can keep)
    // does not spend the warm start on ever larger probes.
    static constexpr std::uint64_t kProbesPerQuestion = 4;
    static constexpr std::uint64_t kNever = std::numeric_limits<std::uint64_t>::max();
    // A memo hit counts as a quarter of a question asked afresh: once stalled, min-conflicts
    // mostly asks again what it asked before, and counting fresh questions alone let it run on for
    // seconds of memo hits before a pause (the coarse Grid-2x2 with seed 7: 2.8 s, against 0.2 s
    // up to its last better plan).
    static constexpr std::uint64_t kMemoHitsPerQuestion = 4;

    [[nodiscard]] std::uint64_t answered() const {
      const auto& asked = outer_.csp.collision_query().statistics();
      return asked.queries - asked.memo_hits + asked.memo_hits / kMemoHitsPerQuestion;
    }

    Run& outer_;
    std::shared_ptr<const PlannerProgress> inner_;
    Probe probe_;
    std::uint64_t start_;
    std::uint64_t at_last_better_ = 0;
    bool improved_ = false;
    mutable std::uint64_t next_pause_ = 0;
    mutable std::uint64_t next_probe_work_ = 0;
    mutable std::uint64_t probe_budgets_ = 0;
    mutable std::uint64_t probed_ = 0;
    mutable bool kept_every_link_ = false;
    mutable std::uint64_t calls_seen_ = 0, nodes_seen_ = 0;
  };

  // Hands every better plan of the warm start to the outer run at once (the progress line and an
  // interrupt see it) and keeps it for the elimination.
  class WarmStartObserver final : public PlannerObserver {
   public:
    WarmStartObserver(Run& outer, WarmStartStop& stop, std::vector<csp::Assignment>& plans)
        : outer_(outer), stop_(stop), plans_(plans) {}
    void on_new_best(const plan::TracePoint& /*point*/, const csp::Assignment& best) override {
      stop_.improved();
      plans_.push_back(best);
      outer_.offer(best, outer_.csp.transfer_count(best));
    }
    void on_progress(int /*best_regrasps*/, int transfers_imposed, double /*seconds*/) override {
      outer_.progress(transfers_imposed);
    }

   private:
    Run& outer_;
    WarmStartStop& stop_;
    std::vector<csp::Assignment>& plans_;
  };

  // Algorithm 1 with min-conflicts, the anytime planner itself with this run's seed, until it
  // gives up on fewer regrasps, a probe found a plan keeping every link, or, if asked, it runs out
  // of patience (WarmStartStop): on the grids it
  // finds plans far cheaper than the elimination's first ones within seconds, and a plan that costs
  // nothing needs no proof. `checks`: the collision questions it answered. False when the run
  // stopped. A warm start that found no plan (an operation it could not solve) leaves the verdict
  // to the elimination, which explains an infeasible operation.
  static bool warm_start(Run& run, std::vector<csp::Assignment>& plans, std::uint64_t& checks,
                         const std::shared_ptr<csp::KeepEveryLinkMemo>& memo) {
    PlannerOptions inner_options = run.options;
    inner_options.local_search = LocalSearch::kMinConflicts;
    inner_options.min_conflicts_passes = run.options.warm_start_passes;
    auto inner_progress = std::make_shared<PlannerProgress>();
    auto stop = std::make_shared<WarmStartStop>(run, inner_progress, [&](std::uint64_t work) {
      return keep_every_link_from(run, plans.back(), work, memo);
    });
    WarmStartObserver observer(run, *stop, plans);
    const auto anytime = make_planner(kAnytimePlanner);
    const PlannerResult inner =
        anytime->solve(run.csp, inner_options, stop, &observer, inner_progress);
    static_cast<void>(stop->check());  // passes on the last calls' work
    checks = stop->answered_since_start();
    // The elimination asks its own questions, without the memo.
    run.csp.collision_query().release_memo();
    if (const StopReason reason = run.stop_reason(); reason != StopReason::kNone) {
      run.result.stopped_by = reason;
      return false;
    }
    if (stop->kept_every_link() ||
        (inner.status == PlannerResult::Status::kPlanFound && inner.regrasp_cost == 0.0)) {
      run.result.optimal = true;  // nothing costs less than nothing
      return false;
    }
    return true;
  }

  static void finish(Run& run, const csp::TreeOutcome& outcome) {
    switch (outcome.status) {
      case csp::TreeStatus::kOptimal:
        run.raise_lower_bound(outcome.lower_bound);
        run.result.optimal = true;
        return;
      case csp::TreeStatus::kInfeasible:
        run.result.status = PlannerResult::Status::kInfeasible;
        run.result.infeasible_reason = infeasible_reason(run.csp, *outcome.infeasible);
        return;
      case csp::TreeStatus::kStopped:
        run.result.stopped_by = outcome.stop_reason;
        return;
    }
  }

  static std::string infeasible_reason(const GraspCsp& csp,
                                       const csp::TreeInfeasibility& infeasible) {
    const auto& domains = csp.domains();
    const auto& operation = csp.problem().operations.at(infeasible.cluster);
    std::string text = "operation " + operation.name + ": ";
    const auto input_name = [&](VariableId x) {
      const auto& variable = domains.variable(x);
      return "'" + csp.problem().assembly(variable.assembly).name + "'";
    };
    const auto& conflict = infeasible.conflict;
    if (conflict.size() == 1) {
      const auto& variable = domains.variable(conflict[0]);
      return text + "no robot configuration holds input " + input_name(conflict[0]) + " (" +
             variable.stats.summary() + ")";
    }
    if (conflict.size() == 2) {
      return text + "the robots holding " + input_name(conflict[0]) + " and " +
             input_name(conflict[1]) + " collide in every pair of their configurations";
    }
    return text + "no collision-free assignment of its " + std::to_string(conflict.size()) +
           " robots exists at this resolution (every two of them can be placed, all together "
           "cannot)";
  }
};

}  // namespace

const PlannerInfo& exact_planner_info() {
  static const PlannerInfo info{
      .name = kExactPlanner,
      .help =
          "Algorithm 1 with min-conflicts first for good plans, then cluster-tree elimination over "
          "the assembly tree, leaves to root, for the proof; a finished run is optimal, a stopped "
          "one gives a proven lower bound",
      .anytime = true,
      .proves_optimality = [](const PlannerOptions&) { return true; },
      // The warm start's, which is the anytime planner with min-conflicts.
      .parameters = {"warm_start_passes", "warm_start_patience", "min_conflicts_steps",
                     "min_conflicts_walk", "value_order", "min_conflicts_start", "restart_nodes",
                     "max_reroutes"},
      .make = [] { return std::make_unique<ExactPlanner>(); },
  };
  return info;
}

}  // namespace tenon::planners
