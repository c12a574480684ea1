#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tenon/core/random.h"
#include "tenon/core/stop.h"
#include "tenon/csp/assignment.h"
#include "tenon/plan/trace_point.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/options.h"
#include "tenon/planners/registry.h"

namespace tenon::planners {

// What a planner returns. A plan exists once every operation has been solved; `optimal` is set only
// when the planner proved that no plan with fewer regrasps exists.
struct PlannerResult {
  enum class Status {
    kPlanFound,   // a plan exists (complete run or stopped with the best so far)
    kNoPlan,      // stopped before any plan existed
    kInfeasible,  // proven: some operation has no collision-free assignment at this resolution
  };
  Status status = Status::kNoPlan;
  std::optional<csp::Assignment> best;
  int regrasps = -1;
  double regrasp_cost = -1.0;  // the sum the planners minimize (the regrasps when every cost is 1)
  // Proven: no plan costs less. Set by planners that prove bounds (exact), also when stopped.
  std::optional<double> lower_bound;
  int transfers = 0;
  int potential_transfers = 0;
  TransferVia transfer_via;  // per slot: the candidate that holds, or none (a regrasp)
  bool optimal = false;
  StopReason stopped_by = StopReason::kNone;  // kCompleted when the planner ran to its end
  std::vector<plan::TracePoint> trace;        // every improvement of the best plan
  double seconds = 0.0;
  std::string infeasible_reason;  // names the operation, when kInfeasible
  std::uint64_t solver_calls = 0;
};

// Told of events while a planner runs, on the planner's thread. Keep handlers short.
class PlannerObserver {
 public:
  virtual ~PlannerObserver() = default;
  virtual void on_new_best(const plan::TracePoint& /*point*/, const csp::Assignment& /*best*/) {}
  // Periodic: the transfers being imposed now, and seconds since start.
  virtual void on_progress(int /*best_regrasps*/, int /*transfers_imposed*/, double /*seconds*/) {}
  // A planner that proves bounds has proven that no plan costs less than `bound`.
  virtual void on_lower_bound(double /*bound*/, double /*seconds*/) {}
};

// Shared, thread-safe view of a run's progress, for stop conditions that depend on it (target
// regrasps, the regrasp-cost rule, work budgets) and for other threads.
class PlannerProgress {
 public:
  void record_best(int regrasps, double seconds) {
    best_regrasps_.store(regrasps);
    last_improvement_.store(seconds);
  }
  // One finished call of a CSP solver and the search nodes it used (values tried or repair steps).
  void record_solver_call(std::uint64_t nodes) { record_solver_calls(1, nodes); }
  void record_solver_calls(std::uint64_t calls, std::uint64_t nodes) {
    search_nodes_.fetch_add(nodes);
    solver_calls_.fetch_add(calls);
  }
  // Called by Planner::solve: the work counters count one run.
  void start() {
    solver_calls_.store(0);
    search_nodes_.store(0);
    clock_.restart();
    started_.store(true);
  }
  [[nodiscard]] int best_regrasps() const { return best_regrasps_.load(); }
  [[nodiscard]] double last_improvement_seconds() const { return last_improvement_.load(); }
  [[nodiscard]] double seconds() const { return clock_.seconds(); }
  [[nodiscard]] bool has_plan() const { return best_regrasps_.load() >= 0; }
  [[nodiscard]] std::uint64_t solver_calls() const { return solver_calls_.load(); }
  [[nodiscard]] std::uint64_t search_nodes() const { return search_nodes_.load(); }

 private:
  std::atomic<int> best_regrasps_{-1};
  std::atomic<double> last_improvement_{0.0};
  std::atomic<std::uint64_t> solver_calls_{0};
  std::atomic<std::uint64_t> search_nodes_{0};
  std::atomic<bool> started_{false};
  Stopwatch clock_;
};

// Work a run may do, counted by the planner itself: the same run stops at the same point on any
// machine, so tests can stop on it instead of on wall time. Empty: no limit.
struct PlannerBudget {
  std::optional<std::uint64_t> solver_calls{};
  // Summed over finished solver calls: a run stops at the first check after the call that went
  // over, not inside that call.
  std::optional<std::uint64_t> search_nodes{};
};

// Stops once the best plan has at most `regrasps` regrasps.
StopConditionPtr stop_on_target(std::shared_ptr<const PlannerProgress> progress, int regrasps);
// The paper's rule: stops once the time spent without improvement exceeds the time executing the
// best plan's remaining regrasps would take (regrasps x seconds_per_regrasp).
StopConditionPtr stop_on_regrasp_cost(std::shared_ptr<const PlannerProgress> progress,
                                      double seconds_per_regrasp);
// Stops with StopReason::kBudget once the run has used up the budget.
StopConditionPtr stop_on_budget(std::shared_ptr<const PlannerProgress> progress,
                                PlannerBudget budget);

// A grasp planner. solve() is the non-virtual front door: it refuses domains whose building was
// stopped (Domains::complete == false: a plan on them could miss values, so it proves nothing)
// by throwing Error, starts the clock and the trace, combines the caller's stop condition with
// the planner's bookkeeping, and calls run(). What a planner is and can do is its PlannerInfo.
class Planner {
 public:
  explicit Planner(const PlannerInfo& info) : info_(info) {}
  virtual ~Planner() = default;
  [[nodiscard]] const PlannerInfo& info() const { return info_; }
  [[nodiscard]] std::string_view name() const { return info_.name; }
  [[nodiscard]] bool is_anytime() const { return info_.anytime; }
  [[nodiscard]] bool proves_optimality(const PlannerOptions& options) const {
    return info_.proves_optimality(options);
  }

  PlannerResult solve(GraspCsp& csp, const PlannerOptions& options, const StopConditionPtr& stop,
                      PlannerObserver* observer = nullptr,
                      std::shared_ptr<PlannerProgress> progress = nullptr);

 protected:
  // The state of one run, handed to the implementation.
  class Run {
   public:
    Run(GraspCsp& csp, const PlannerOptions& options, StopConditionPtr stop,
        PlannerObserver* observer, std::shared_ptr<PlannerProgress> progress);

    GraspCsp& csp;
    const PlannerOptions& options;
    Rng rng;

    [[nodiscard]] const StopConditionPtr& stop() const { return stop_; }
    [[nodiscard]] StopReason stop_reason() const { return stop_->check(); }
    [[nodiscard]] double seconds() const { return clock_.seconds(); }
    // Offers a full assignment; becomes the best when its regrasp cost is less. Returns true then.
    bool offer(const csp::Assignment& assignment, int transfers_imposed);
    // Records a proven lower bound on the regrasp cost, when higher than the last.
    void raise_lower_bound(double bound);
    void progress(int transfers_imposed);
    // Counts one finished solver call (PlannerResult::solver_calls and the shared progress).
    void count_solver_call(std::uint64_t nodes) { count_solver_calls(1, nodes); }
    // Counts finished calls of a planner run inside this one.
    void count_solver_calls(std::uint64_t calls, std::uint64_t nodes);
    [[nodiscard]] const std::optional<csp::Assignment>& best() const { return result.best; }

    PlannerResult result;

   private:
    StopConditionPtr stop_;
    PlannerObserver* observer_;
    std::shared_ptr<PlannerProgress> progress_;
    Stopwatch clock_;
  };

  virtual void run(Run& run) = 0;

 private:
  const PlannerInfo& info_;
};

}  // namespace tenon::planners
