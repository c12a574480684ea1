#include "tenon/planners/planner.h"

#include <utility>

#include "tenon/core/error.h"

namespace tenon::planners {

std::string_view to_string(LocalSearch local_search) {
  switch (local_search) {
    case LocalSearch::kMinConflicts:
      return "min-conflicts";
    case LocalSearch::kComplete:
      return "complete";
    case LocalSearch::kDecomposed:
      return "decomposed";
  }
  return "unknown";
}

StopConditionPtr stop_on_target(std::shared_ptr<const PlannerProgress> progress, int regrasps) {
  return stop_when([progress = std::move(progress), regrasps] {
    return progress->has_plan() && progress->best_regrasps() <= regrasps ? StopReason::kTarget
                                                                         : StopReason::kNone;
  });
}

StopConditionPtr stop_on_regrasp_cost(std::shared_ptr<const PlannerProgress> progress,
                                      double seconds_per_regrasp) {
  return stop_when([progress = std::move(progress), seconds_per_regrasp] {
    if (!progress->has_plan()) return StopReason::kNone;
    const double idle = progress->seconds() - progress->last_improvement_seconds();
    const double remaining_cost = progress->best_regrasps() * seconds_per_regrasp;
    return idle > remaining_cost ? StopReason::kRegraspCost : StopReason::kNone;
  });
}

StopConditionPtr stop_on_budget(std::shared_ptr<const PlannerProgress> progress,
                                PlannerBudget budget) {
  return stop_when([progress = std::move(progress), budget] {
    const bool calls_spent =
        budget.solver_calls && progress->solver_calls() >= *budget.solver_calls;
    const bool nodes_spent =
        budget.search_nodes && progress->search_nodes() >= *budget.search_nodes;
    return calls_spent || nodes_spent ? StopReason::kBudget : StopReason::kNone;
  });
}

Planner::Run::Run(GraspCsp& csp_in, const PlannerOptions& options_in, StopConditionPtr stop,
                  PlannerObserver* observer, std::shared_ptr<PlannerProgress> progress)
    : csp(csp_in),
      options(options_in),
      rng(options_in.seed),
      stop_(stop ? std::move(stop) : stop_never()),
      observer_(observer),
      progress_(std::move(progress)) {
  result.potential_transfers = csp.potential_transfers();
}

bool Planner::Run::offer(const csp::Assignment& assignment, int transfers_imposed) {
  const int regrasps = csp.regrasps(assignment);
  const double cost = csp.regrasp_cost(assignment);
  if (result.best && cost >= result.regrasp_cost) return false;
  result.best = assignment;
  result.regrasps = regrasps;
  result.regrasp_cost = cost;
  result.status = PlannerResult::Status::kPlanFound;
  const plan::TracePoint point{seconds(), regrasps, transfers_imposed};
  result.trace.push_back(point);
  if (progress_) progress_->record_best(regrasps, progress_->seconds());
  if (observer_) observer_->on_new_best(point, assignment);
  return true;
}

void Planner::Run::raise_lower_bound(double bound) {
  if (result.lower_bound && bound <= *result.lower_bound) return;
  result.lower_bound = bound;
  if (observer_) observer_->on_lower_bound(bound, seconds());
}

void Planner::Run::progress(int transfers_imposed) {
  if (observer_) observer_->on_progress(result.regrasps, transfers_imposed, seconds());
}

void Planner::Run::count_solver_calls(std::uint64_t calls, std::uint64_t nodes) {
  result.solver_calls += calls;
  if (progress_) progress_->record_solver_calls(calls, nodes);
}

PlannerResult Planner::solve(GraspCsp& csp, const PlannerOptions& options,
                             const StopConditionPtr& stop, PlannerObserver* observer,
                             std::shared_ptr<PlannerProgress> progress) {
  if (!csp.domains().complete) {
    throw Error("planner " + std::string(name()) +
                ": the domains are incomplete (their building was stopped); build them to the end "
                "before planning");
  }
  if (!progress) progress = std::make_shared<PlannerProgress>();
  progress->start();
  Run state(csp, options, stop, observer, progress);
  run(state);
  PlannerResult result = std::move(state.result);
  result.seconds = state.seconds();
  if (result.stopped_by == StopReason::kNone) result.stopped_by = StopReason::kCompleted;
  if (result.best) {
    result.transfer_via = csp.transfers(*result.best);
    result.transfers = csp.transfer_count(*result.best);
    result.regrasps = result.potential_transfers - result.transfers;
    result.regrasp_cost = csp.regrasp_cost(*result.best);
    // Nothing is cheaper than no cost (costs are never negative).
    if (result.regrasp_cost == 0.0) result.optimal = true;
    if (result.optimal) result.lower_bound = result.regrasp_cost;
  }
  return result;
}

}  // namespace tenon::planners
