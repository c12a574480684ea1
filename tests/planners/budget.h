#pragma once

// Planner runs in the tests stop on work the planner counts (solver calls), never on wall time:
// the same run stops at the same point on any machine, however loaded.

#include <memory>
#include <optional>
#include <vector>

#include "tenon/core/stop.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/planner.h"

namespace tenon::testing {

// Ends a run that has gone wrong (a planner that neither finishes nor counts its work). It is
// longer than the ctest timeout of a test program (1500 s), so under ctest it never decides an
// assertion: the budget, the target or the planner's own end does.
inline constexpr double kSafetyNetSeconds = 3600.0;

struct BudgetedRun {
  planners::PlannerBudget budget{};
  std::optional<int> target_regrasps{};
  std::vector<StopConditionPtr> also{};  // checked before the budget, e.g. a stop flag
  planners::PlannerObserver* observer = nullptr;
};

inline planners::PlannerResult solve_within(planners::Planner& planner, planners::GraspCsp& csp,
                                            const planners::PlannerOptions& options,
                                            const BudgetedRun& run) {
  auto progress = std::make_shared<planners::PlannerProgress>();
  std::vector<StopConditionPtr> stops = run.also;
  if (run.target_regrasps)
    stops.push_back(planners::stop_on_target(progress, *run.target_regrasps));
  stops.push_back(planners::stop_on_budget(progress, run.budget));
  stops.push_back(stop_after(kSafetyNetSeconds));
  return planner.solve(csp, options, stop_any(std::move(stops)), run.observer, progress);
}

}  // namespace tenon::testing
