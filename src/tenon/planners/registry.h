#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tenon/planners/options.h"

namespace tenon::planners {

class Planner;

// The names of the planners, written here once; everything else asks the registry.
inline constexpr std::string_view kAnytimePlanner = "anytime";
inline constexpr std::string_view kNaivePlanner = "naive";
inline constexpr std::string_view kExactPlanner = "exact";

// What a planner is and can do, declared by the planner itself (anytime.cpp, naive.cpp).
struct PlannerInfo {
  std::string_view name;
  std::string help;  // one line, for --help and the options table
  // Offers better and better plans while it runs (true), or returns its one answer at the end.
  bool anytime = false;
  // Whether a run to its end proves that no plan with fewer regrasps exists, with these options.
  std::function<bool(const PlannerOptions&)> proves_optimality;
  // The PlannerOptions parameters it reads, by name (parameters.h); the seed is read by all.
  std::vector<std::string_view> parameters;
  std::function<std::unique_ptr<Planner>()> make;

  [[nodiscard]] bool reads(std::string_view parameter) const;
};

// Every planner, the default first: the planners' own PlannerInfo objects. Adding a planner:
// declare its PlannerInfo next to it and list it in registry.cpp.
const std::vector<std::reference_wrapper<const PlannerInfo>>& planner_registry();
const PlannerInfo& default_planner();
// Null when no planner has this name.
const PlannerInfo* find_planner(std::string_view name);
// Throws Error naming the choices when no planner has this name.
const PlannerInfo& planner_info(std::string_view name);
std::unique_ptr<Planner> make_planner(std::string_view name);
std::vector<std::string> planner_names();
// Whether `name` is a registered anytime planner (false for unknown names).
bool is_anytime_planner(std::string_view name);

// Declared by the planners; listed by the registry.
const PlannerInfo& anytime_planner_info();
const PlannerInfo& naive_planner_info();
const PlannerInfo& exact_planner_info();

}  // namespace tenon::planners
