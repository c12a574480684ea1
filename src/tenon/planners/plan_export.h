#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "tenon/plan/plan_document.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/planner.h"

namespace tenon::planners {

// The plan document of a planner's best plan (result.best must be set), by the problem's names:
// what the plan module writes and the validator checks without any solver state.
plan::PlanDocument make_plan_document(const GraspCsp& csp, const PlannerResult& result,
                                      const std::string& planner, std::uint64_t seed,
                                      std::map<std::string, std::string> options);

}  // namespace tenon::planners
