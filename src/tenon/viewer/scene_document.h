#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <vector>

#include "tenon/core/math.h"
#include "tenon/domain/domain.h"
#include "tenon/execution/execute.h"
#include "tenon/plan/plan_document.h"
#include "tenon/robot/robot_model.h"
#include "tenon/scene/problem.h"

namespace tenon::viewer {

// The scene document (docs/viewer.md): everything the viewer page draws, as JSON. The page never
// models a robot, a part or an obstacle itself: every collision primitive comes posed in the world
// from here, computed by the same model and floor placement the planner and the validator use.

// What is drawn besides the problem; either may be null.
struct SceneSources {
  const plan::PlanDocument* plan = nullptr;  // the robots of every operation, transfers, trace
  const domain::Domains* domains = nullptr;  // each variable's domain size, and ghosts
  // An execution of the plan (tenon execute), played with a time slider; needs the plan.
  const execution::ExecutionDocument* execution = nullptr;
};

struct SceneOptions {
  // Configurations of each variable exported as ghosts (taken evenly over its domain), when
  // domains are given. 0: none. Bounded so that a page stays small on large instances.
  std::size_t ghosts_per_variable = 0;
};

inline constexpr std::size_t kGhostsPerVariable = 8;

// Refuses (Error of kind ErrorKind::kInput, naming what differs) a plan that was not made for
// this problem: another problem name, another problem file (its SHA-256, when both are known), or
// operations, inputs, parts or sequential pairs that do not match the problem's.
void check_plan_fits(const scene::Problem& problem, const plan::PlanDocument& plan);

// The scene document of a problem with an optional plan, domains and execution. Checks the plan
// first (check_plan_fits), and the execution against it (check_execution_fits, playback.h).
nlohmann::ordered_json scene_document(const scene::Problem& problem, const SceneSources& sources,
                                      const SceneOptions& options = {});

// World poses X_WS of every collision primitive of a robot at configuration q, in the order of
// model.bodies() and then of each body's primitives, and the gripper pose X_WG. The viewer's one
// place that puts a robot on the problem's floor.
struct PlacedRobot {
  std::vector<Pose> X_WS;
  Pose X_WG = Pose::Identity();
};
PlacedRobot place_robot(const robot::RobotModel& model, const robot::RobotConfiguration& q,
                        double floor_height);

// A pose in the document: [x, y, z, qw, qx, qy, qz] (m; unit quaternion), and back.
nlohmann::ordered_json pose_array(const Pose& X);
Pose pose_from_array(const nlohmann::ordered_json& array);

}  // namespace tenon::viewer
