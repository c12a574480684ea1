#include "tenon/planners/registry.h"

#include <algorithm>

#include "tenon/core/error.h"
#include "tenon/planners/planner.h"

namespace tenon::planners {

bool PlannerInfo::reads(std::string_view parameter) const {
  return std::find(parameters.begin(), parameters.end(), parameter) != parameters.end();
}

const std::vector<std::reference_wrapper<const PlannerInfo>>& planner_registry() {
  static const std::vector<std::reference_wrapper<const PlannerInfo>> registry{
      anytime_planner_info(), naive_planner_info(), exact_planner_info()};
  return registry;
}

const PlannerInfo& default_planner() {
  return planner_registry().front();
}

const PlannerInfo* find_planner(std::string_view name) {
  for (const PlannerInfo& info : planner_registry()) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

const PlannerInfo& planner_info(std::string_view name) {
  if (const PlannerInfo* info = find_planner(name)) return *info;
  std::string choices;
  const auto names = planner_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    choices += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  }
  throw Error("unknown planner '" + std::string(name) + "': choose " + choices, ErrorKind::kInput);
}

std::unique_ptr<Planner> make_planner(std::string_view name) {
  return planner_info(name).make();
}

std::vector<std::string> planner_names() {
  std::vector<std::string> names;
  for (const PlannerInfo& info : planner_registry()) names.emplace_back(info.name);
  return names;
}

bool is_anytime_planner(std::string_view name) {
  const PlannerInfo* info = find_planner(name);
  return info != nullptr && info->anytime;
}

}  // namespace tenon::planners
