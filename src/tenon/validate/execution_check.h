#pragma once

#include <string>
#include <vector>

#include "tenon/plan/plan_document.h"
#include "tenon/scene/problem.h"
#include "tenon/validate/validate.h"

namespace tenon::validate {

struct ExecutionCheckOptions {
  // The finest steps between checked states along a path: base travel (m), and base turn or
  // joint motion (rad).
  double base_step = 0.01;
  double angle_step = 3.14159265358979323846 / 180;
  double configuration_tolerance = 1e-6;  // m and rad: "at the planned configuration"
  double grasp_tolerance = 1e-3;          // m and rad: the gripper on its grasp
  double velocity_tolerance = 1e-6;       // relative, over the robot's velocity limits
  double contact_zone = 0.05;             // m, see docs/execution-format.md (contact zones)
};

struct ExecutionReport {
  std::vector<Violation> violations;
  long long states_checked = 0;
  int motions = 0;
  double makespan = 0.0;
  [[nodiscard]] bool valid() const { return violations.empty(); }
};

// Checks an execution file (docs/execution-format.md, given as its JSON text) against the problem
// and the plan from first principles, sharing no code with the execution planner (N-version
// checking): every robot's path, stepped at the options' resolution, against the floor, the
// obstacles, the assemblies where they lie or are held, every other robot as it stands, itself,
// and with what it carries; joint and velocity limits; continuity (paths start where the robot
// is, no jumps, one robot moving at a time); grasps and releases only at the planned
// configurations (or, for a hand-off, while another robot holds the assembly, the gripper on the
// plan's grasp); every operation assembled once with each input held at its planned
// configuration, by a robot holding nothing else. `kind` is one of: format, continuity,
// velocity, semantics, joint_limits, self_collision, floor, obstacle, part, robot_robot, carried,
// grasp, release, assemble, team, unplanned. Throws an Error of kind kInput when the text is not an
// execution file at all.
ExecutionReport validate_execution(const scene::Problem& problem, const plan::PlanDocument& plan,
                                   const std::string& execution_json,
                                   const ExecutionCheckOptions& options = {});

}  // namespace tenon::validate
