#include "tenon/execution/execution_json.h"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace tenon::execution {

using nlohmann::ordered_json;

namespace {

ordered_json configuration_json(const robot::RobotConfiguration& q) {
  ordered_json joints = ordered_json::array();
  for (int j = 0; j < q.arm.size; ++j) joints.push_back(q.arm[j]);
  return {{"base", {{"x", q.base.x}, {"y", q.base.y}, {"yaw", q.base.yaw}}},
          {"joints", joints},
          {"gripper_opening", q.gripper_opening}};
}

ordered_json pose_json(const Pose& X) {
  const Eigen::Quaterniond quaternion(X.linear());
  return {{"xyz", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quaternion", {quaternion.w(), quaternion.x(), quaternion.y(), quaternion.z()}}};
}

ordered_json robots_json(const ExecutionDocument& execution) {
  ordered_json robots = ordered_json::array();
  for (std::size_t r = 0; r < execution.robots.size(); ++r) {
    const RobotTrack& track = execution.robots[r];
    ordered_json waypoints = ordered_json::array();
    for (const Waypoint& waypoint : track.waypoints) {
      ordered_json entry = configuration_json(waypoint.q);
      entry["t"] = waypoint.t;
      waypoints.push_back(entry);
    }
    robots.push_back(
        {{"robot", r},
         {"start", {{"x", track.start.x}, {"y", track.start.y}, {"yaw", track.start.yaw}}},
         {"waypoints", waypoints}});
  }
  return robots;
}

ordered_json events_json(const ExecutionDocument& execution) {
  ordered_json events = ordered_json::array();
  for (const ExecutionEvent& event : execution.events) {
    ordered_json entry{{"t", event.t}, {"kind", event.kind}};
    if (event.robot >= 0) entry["robot"] = event.robot;
    entry["operation"] = event.operation;
    if (!event.input.empty()) entry["input"] = event.input;
    entry["assembly"] = event.assembly;
    if (event.kind == "grasp") {
      entry["grasp"] = {
          {"part", event.part}, {"index", event.grasp_index}, {"X_PG", pose_json(event.X_PG)}};
    }
    events.push_back(entry);
  }
  return events;
}

ordered_json motions_json(const ExecutionDocument& execution) {
  ordered_json motions = ordered_json::array();
  for (const MotionRecord& motion : execution.motions) {
    ordered_json entry{{"robot", motion.robot},          {"purpose", motion.purpose},
                       {"operation", motion.operation},  {"input", motion.input},
                       {"start", motion.start_time},     {"end", motion.end_time},
                       {"planned", motion.planned},      {"waypoints", motion.waypoints},
                       {"iterations", motion.iterations}};
    if (!motion.planned) entry["reason"] = motion.reason;
    motions.push_back(entry);
  }
  return motions;
}

}  // namespace

std::string to_json_text(const ExecutionDocument& execution) {
  const auto& limits = execution.velocity_limits;
  ordered_json joint_speed = ordered_json::array();
  for (int j = 0; j < limits.joint_speed.size; ++j) joint_speed.push_back(limits.joint_speed[j]);
  ordered_json unplanned = ordered_json::array();
  for (const auto& motion : motions_json(execution)) {
    if (!motion["planned"].get<bool>()) unplanned.push_back(motion);
  }
  const ordered_json document{
      {"format", "tenon-execution"},
      {"version", execution.format_version},
      {"problem", {{"name", execution.problem_name}, {"sha256", execution.problem_sha256}}},
      {"plan", {{"sha256", execution.plan_sha256}}},
      {"seed", execution.seed},
      {"semantics", kSemantics},
      {"velocity_limits",
       {{"base_speed", limits.base_speed},
        {"base_yaw_rate", limits.base_yaw_rate},
        {"joint_speed", joint_speed}}},
      {"makespan", execution.makespan},
      {"robots", robots_json(execution)},
      {"events", events_json(execution)},
      {"motions", motions_json(execution)},
      {"unplanned", unplanned}};
  return document.dump(1) + "\n";
}

}  // namespace tenon::execution
