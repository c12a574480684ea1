#pragma once

#include <map>
#include <string>
#include <vector>

#include "tenon/plan/plan_document.h"
#include "tenon/scene/problem.h"

namespace tenon::validate {

// The paper's Fig. 7 failure: a configuration can be valid and yet unreachable. A configuration is
// reachable when a collision-free path leads to it from outside the operation's workspace, and
// away from it after the gripper opens, with the operation's parts and the robots that arrive
// earlier (or leave later) in place. The order (docs/execution-format.md, Reachability):
// - arrival in the operation's input order: input i arrives with inputs 0..i-1 held in place by
//   their robots; it carries its input when a sequential pair brings it, and else comes empty to
//   grasp it where it lies;
// - departure, once the output exists, in input order, the robot whose grasp a transfer keeps
//   last: a robot that lets go leaves with the whole output in place and the later ones
//   standing; the transfer's robot leaves carrying the output.
struct TrappedRobot {
  std::string operation;
  std::string input;
  std::string when;  // arrival or departure
  std::string reason;
};

struct ReachabilityOptions {
  double base_step = 0.05;                        // m between grid base poses
  double yaw_step = 15 * 3.14159265358979 / 180;  // rad between grid headings
  double check_step = 0.01;       // m and rad between checked states along a grid edge
  double workspace_margin = 2.0;  // m around the operation's parts: beyond it is outside
  double search_radius = 3.0;     // m: the grid's extent around the workspace
  int max_states = 60000;         // grid states per search before giving up
  double contact_zone = 0.05;     // m, as for executions
};

struct ReachabilityReport {
  std::vector<TrappedRobot> trapped;
  int configurations_checked = 0;  // searches run (not counting what the cache answered)
  int operations_cached = 0;       // operations the cache answered
  [[nodiscard]] bool reachable() const { return trapped.empty(); }
};

// What checks of earlier plans proved, per operation: its trapped robots given its planned
// configurations (base, joints, opening of every input) and which input's robot a transfer keeps.
// Nothing else enters an operation's check, so a later plan that keeps them gets the same answer
// without a search: `tenon plan --reachability` keeps one across its rounds.
class ReachabilityCache {
 public:
  [[nodiscard]] const std::vector<TrappedRobot>* find(const std::string& key) const {
    const auto found = results_.find(key);
    return found == results_.end() ? nullptr : &found->second;
  }
  void store(const std::string& key, std::vector<TrappedRobot> trapped) {
    results_[key] = std::move(trapped);
  }
  [[nodiscard]] std::size_t size() const { return results_.size(); }

 private:
  std::map<std::string, std::vector<TrappedRobot>> results_;
};

// Checks every configuration of the plan for reachability, with its own search (no motion planner
// of the execution module), gripper open: the gripper may first back out 0.1 m along its approach
// (the base still), the arm may then fold in a straight joint-space line to the middle of its
// joint ranges, and then the base searches a grid of (x, y, yaw), greedily away from the
// workspace, for a pose from which the robot and what it carries are clear of the operation's
// workspace (its parts' box, widened by workspace_margin). A robot is reported trapped when neither
// arm pose lets the search out; the search is resolution-complete only, so a very tight way out may
// be missed (reported as trapped).
// With a cache, operations it knows are answered from it and the others are added to it.
ReachabilityReport check_reachability(const scene::Problem& problem, const plan::PlanDocument& plan,
                                      const ReachabilityOptions& options = {},
                                      ReachabilityCache* cache = nullptr);

}  // namespace tenon::validate
