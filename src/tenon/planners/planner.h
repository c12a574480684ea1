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

namespace tenon::planners {

enum class LocalSearch {
  kMinConflicts,  // the paper's choice: fast, greedy, may miss improvements
  kComplete,      // backtracking in the neighbourhood: Algorithm 1 becomes optimal (Prop. 4.2)
  // Also complete, but the neighbourhood is solved operation by operation: fixing the label a
  // chain of transfers carries decouples the operations it joins (csp::decomposed_search).
  kDecomposed,
};

// Options of every planner, with their defaults. Each planner reads the ones it needs.
struct PlannerOptions {
  std::uint64_t seed = 1;
  LocalSearch local_search = LocalSearch::kMinConflicts;
  // Repair steps allowed per min-conflicts call, per free variable of its neighbourhood.
  std::uint64_t min_conflicts_steps_per_variable = 50;
  // Probability of a random-walk step in min-conflicts; 0 is the paper's plain algorithm, which
  // can stay in a local minimum for a whole run (one transfer short of the optimum on the stairs).
  double min_conflicts_random_walk = 0.02;
  // Anytime with min-conflicts: how many times all n-combinations are tried for one n before the
  // planner gives up on fewer regrasps (each pass draws new random choices). The stop condition
  // usually ends the run first; 1 is the paper's single pass.
  std::uint64_t min_conflicts_passes = 16;
  // Backtracking (naive; anytime with complete local search) also keeps the imposed transfer
  // constraints arc consistent on grasp labels. Off is the paper's MRV with forward checking.
  bool label_arc_consistency = false;
  // Anytime's all-regrasps plan: each operation's backtracking restarts with a new value order
  // after this many nodes, the budget doubling at every restart. 0: no restarts.
  std::uint64_t restart_nodes = 32;
  // Anytime: each operation's backtracking for the all-regrasps plan tries first the
  // configurations that collide with the fewest sampled configurations of the operation's other
  // robots, and min-conflicts prefers them among its fewest-conflicts values. Off: values in a
  // random order (the paper names no order).
  bool least_constraining_values = true;
  // Anytime: before all n-combinations, the holding transfers plus one more with up to this many
  // holding transfers next to the new one kept through another input of their producer
  // ("re-routed"). 0: off, the paper's order.
  std::size_t max_reroutes = 2;
  // Anytime with min-conflicts: each call starts from the best plan with every chain of imposed
  // transfers moved onto one grasp at once (csp::MinConflictsOptions::align_labels). Off: the
  // paper's start, the best plan as it is.
  bool align_labels = true;
};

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
  int transfers = 0;
  int potential_transfers = 0;
  std::vector<int> transfer_via;  // per slot: the candidate that holds, or -1 (a regrasp)
  bool optimal = false;
  StopReason stopped_by = StopReason::kNone;  // kCompleted when the planner ran to its end
  std::vector<plan::TracePoint> trace;  // every improvement of the best plan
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
};

// Shared, thread-safe view of a run's progress, for stop conditions that depend on it (target
// regrasps, the regrasp-cost rule) and for other threads.
class PlannerProgress {
 public:
  void record_best(int regrasps, double seconds) {
    best_regrasps_.store(regrasps);
    last_improvement_.store(seconds);
  }
  void start() { clock_.restart(); started_.store(true); }
  [[nodiscard]] int best_regrasps() const { return best_regrasps_.load(); }
  [[nodiscard]] double last_improvement_seconds() const { return last_improvement_.load(); }
  [[nodiscard]] double seconds() const { return clock_.seconds(); }
  [[nodiscard]] bool has_plan() const { return best_regrasps_.load() >= 0; }

 private:
  std::atomic<int> best_regrasps_{-1};
  std::atomic<double> last_improvement_{0.0};
  std::atomic<bool> started_{false};
  Stopwatch clock_;
};

// Stops once the best plan has at most `regrasps` regrasps.
StopConditionPtr stop_on_target(std::shared_ptr<const PlannerProgress> progress, int regrasps);
// The paper's rule: stops once the time spent without improvement exceeds the time executing the
// best plan's remaining regrasps would take (regrasps x seconds_per_regrasp).
StopConditionPtr stop_on_regrasp_cost(std::shared_ptr<const PlannerProgress> progress,
                                      double seconds_per_regrasp);

// A grasp planner. solve() is the non-virtual front door: it starts the clock and the trace,
// combines the caller's stop condition with the planner's bookkeeping, and calls run().
class Planner {
 public:
  virtual ~Planner() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  [[nodiscard]] virtual bool is_anytime() const = 0;
  [[nodiscard]] virtual bool proves_optimality(const PlannerOptions& options) const = 0;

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
    // Offers a full assignment; becomes the best when it has fewer regrasps. Returns true then.
    bool offer(const csp::Assignment& assignment, int transfers_imposed);
    void progress(int transfers_imposed);
    [[nodiscard]] const std::optional<csp::Assignment>& best() const { return result.best; }

    PlannerResult result;

   private:
    StopConditionPtr stop_;
    PlannerObserver* observer_;
    std::shared_ptr<PlannerProgress> progress_;
    Stopwatch clock_;
  };

  virtual void run(Run& run) = 0;
};

std::unique_ptr<Planner> make_anytime_planner();
std::unique_ptr<Planner> make_naive_planner();
// "anytime" or "naive"; throws Error naming the choices otherwise.
std::unique_ptr<Planner> make_planner(std::string_view name);
std::vector<std::string> planner_names();

std::string_view to_string(LocalSearch local_search);

}  // namespace tenon::planners
