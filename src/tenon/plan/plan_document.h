#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tenon/core/ids.h"
#include "tenon/core/math.h"
#include "tenon/plan/trace_point.h"
#include "tenon/robot/robot_model.h"

namespace tenon::plan {

// A plan as written to and read from a plan file (docs/plan-format.md). It refers to the problem
// by names only, so that the validator can check it against the problem file alone, and it holds
// no solver state.
struct PlannedInput {
  std::string assembly;         // the input assembly held
  robot::RobotConfiguration q;  // base pose, arm joints, gripper opening
  // Fixed-base arms: the arm holding the input, from 1 in the order of the problem's mounts (its
  // base pose is that arm's mount); 0 for mobile robots, which are interchangeable.
  int arm = 0;
  std::string part;              // the part the gripper holds
  GraspId grasp_index;           // into that part's grasps
  Pose X_PG = Pose::Identity();  // the grasp: gripper frame in the part frame
};

struct PlannedOperation {
  std::string name;
  std::vector<PlannedInput> inputs;  // in the operation's input order
};

// A pair of sequential operations: a transfer (the robot holding `via_input` of the producer keeps
// its grasp into the consumer) or a regrasp.
struct PlannedPair {
  std::string producer;
  std::string consumer;
  std::string assembly;  // what moves from producer to consumer
  bool transfer = false;
  std::string via_input;  // producer input whose grasp is kept (transfer only)
};

struct PlanDocument {
  int format_version = 1;
  std::string problem_file;
  std::string problem_name;
  std::string problem_sha256;
  std::string planner;
  std::uint64_t seed = 0;
  std::map<std::string, std::string> options;  // every planner option, as given
  std::vector<PlannedOperation> operations;
  std::vector<PlannedPair> pairs;
  int regrasps = 0;
  // The sum of the regrasped pairs' costs (the number of regrasps when every cost is 1). Files
  // older than regrasp costs lack it.
  std::optional<double> regrasp_cost;
  int transfers = 0;
  int potential_transfers = 0;
  bool optimal = false;
  std::optional<double> lower_bound;  // proven: no plan costs less (planners that prove bounds)
  std::string stopped_by;             // completed, time_limit, interrupt, regrasp_cost, target
  std::vector<TracePoint> trace;
  double seconds = 0.0;
};

}  // namespace tenon::plan
