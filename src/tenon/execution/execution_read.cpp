// Reading an execution file back (docs/execution-format.md), for whatever shows or replays one.
// The independent execution check (validate/execution_check.cpp) reads the file with its own
// reader, on purpose: it shares no code with this module.
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "tenon/core/error.h"
#include "tenon/execution/execution_json.h"

namespace tenon::execution {
namespace {

using nlohmann::json;

// Typed access that names the file and the JSON path at fault.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void reject(const std::string& path, const std::string& what) const {
    throw InputError({file_, 0, 0}, path + ": " + what);
  }
  const json& member(const json& object, const std::string& key, const std::string& path) const {
    if (!object.is_object()) reject(path, "expected an object");
    const auto it = object.find(key);
    if (it == object.end()) reject(path, "missing field '" + key + "'");
    return *it;
  }
  double number(const json& value, const std::string& path) const {
    if (!value.is_number())
      reject(path, "expected a number, found " + std::string(value.type_name()));
    const double x = value.get<double>();
    if (!std::isfinite(x)) reject(path, "expected a finite number");
    return x;
  }
  double number(const json& object, const std::string& key, const std::string& path) const {
    return number(member(object, key, path), path + "." + key);
  }
  int integer(const json& object, const std::string& key, const std::string& path,
              int lowest = 0) const {
    const json& value = member(object, key, path);
    const bool in_range = value.is_number_integer() && value.get<std::int64_t>() >= lowest &&
                          value.get<std::int64_t>() <= std::numeric_limits<int>::max();
    if (!in_range) {
      reject(path + "." + key,
             "expected a whole number >= " + std::to_string(lowest) + ", found " + value.dump());
    }
    return static_cast<int>(value.get<std::int64_t>());
  }
  std::string text(const json& object, const std::string& key, const std::string& path) const {
    const json& value = member(object, key, path);
    if (!value.is_string()) reject(path + "." + key, "expected a string");
    return value.get<std::string>();
  }
  const json& array(const json& object, const std::string& key, const std::string& path) const {
    const json& value = member(object, key, path);
    if (!value.is_array()) reject(path + "." + key, "expected an array");
    return value;
  }
  PlanarPose planar(const json& value, const std::string& path) const {
    return {number(value, "x", path), number(value, "y", path), number(value, "yaw", path)};
  }
  Pose pose(const json& value, const std::string& path) const {
    const json& xyz = array(value, "xyz", path);
    const json& q = array(value, "quaternion", path);
    if (xyz.size() != 3) reject(path + ".xyz", "expected 3 numbers");
    if (q.size() != 4) reject(path + ".quaternion", "expected 4 numbers [w, x, y, z]");
    const auto element = [&](const json& list, const char* name, std::size_t i) {
      return number(list[i], path + "." + name + "[" + std::to_string(i) + "]");
    };
    const Quat rotation(element(q, "quaternion", 0), element(q, "quaternion", 1),
                        element(q, "quaternion", 2), element(q, "quaternion", 3));
    if (std::abs(rotation.norm() - 1.0) > 1e-6)
      reject(path + ".quaternion", "not a unit quaternion");
    return make_pose(Vec3(element(xyz, "xyz", 0), element(xyz, "xyz", 1), element(xyz, "xyz", 2)),
                     rotation.normalized());
  }
  robot::RobotConfiguration configuration(const json& value, const std::string& path) const {
    robot::RobotConfiguration q;
    q.base = planar(member(value, "base", path), path + ".base");
    const json& joints = array(value, "joints", path);
    if (joints.size() > static_cast<std::size_t>(robot::kMaxArmJoints)) {
      reject(path + ".joints", "more than " + std::to_string(robot::kMaxArmJoints) + " joints");
    }
    q.arm.size = static_cast<int>(joints.size());
    for (std::size_t j = 0; j < joints.size(); ++j) {
      q.arm[static_cast<int>(j)] = number(joints[j], path + ".joints[" + std::to_string(j) + "]");
    }
    q.gripper_opening = number(value, "gripper_opening", path);
    return q;
  }

 private:
  std::string file_;
};

void read_robots(const Reader& r, const json& document, ExecutionDocument& execution) {
  const json& robots = r.array(document, "robots", "$");
  for (std::size_t k = 0; k < robots.size(); ++k) {
    const std::string path = "$.robots[" + std::to_string(k) + "]";
    if (r.integer(robots[k], "robot", path) != static_cast<int>(k)) {
      r.reject(path + ".robot", "expected " + std::to_string(k) + ": robots are listed by index");
    }
    RobotTrack track;
    track.start = r.planar(r.member(robots[k], "start", path), path + ".start");
    const json& waypoints = r.array(robots[k], "waypoints", path);
    if (waypoints.empty()) r.reject(path + ".waypoints", "expected at least the start");
    for (std::size_t w = 0; w < waypoints.size(); ++w) {
      const std::string at = path + ".waypoints[" + std::to_string(w) + "]";
      track.waypoints.push_back(
          {r.number(waypoints[w], "t", at), r.configuration(waypoints[w], at)});
    }
    execution.robots.push_back(std::move(track));
  }
}

void read_events(const Reader& r, const json& document, ExecutionDocument& execution) {
  const json& events = r.array(document, "events", "$");
  for (std::size_t k = 0; k < events.size(); ++k) {
    const std::string path = "$.events[" + std::to_string(k) + "]";
    const json& entry = events[k];
    ExecutionEvent event;
    event.t = r.number(entry, "t", path);
    event.kind = r.text(entry, "kind", path);
    if (event.kind != "grasp" && event.kind != "release" && event.kind != "assemble") {
      r.reject(path + ".kind", "expected grasp, release or assemble, found '" + event.kind + "'");
    }
    event.operation = r.text(entry, "operation", path);
    event.assembly = r.text(entry, "assembly", path);
    if (event.kind != "assemble") {
      event.robot = r.integer(entry, "robot", path);
      event.input = r.text(entry, "input", path);
    }
    if (event.kind == "grasp") {
      const json& grasp = r.member(entry, "grasp", path);
      event.part = r.text(grasp, "part", path + ".grasp");
      event.grasp_index = r.integer(grasp, "index", path + ".grasp");
      event.X_PG = r.pose(r.member(grasp, "X_PG", path + ".grasp"), path + ".grasp.X_PG");
    }
    execution.events.push_back(std::move(event));
  }
}

void read_motions(const Reader& r, const json& document, ExecutionDocument& execution) {
  const json& motions = r.array(document, "motions", "$");
  for (std::size_t k = 0; k < motions.size(); ++k) {
    const std::string path = "$.motions[" + std::to_string(k) + "]";
    const json& entry = motions[k];
    MotionRecord motion;
    motion.robot = r.integer(entry, "robot", path);
    motion.purpose = r.text(entry, "purpose", path);
    motion.operation = r.text(entry, "operation", path);
    motion.input = r.text(entry, "input", path);
    motion.start_time = r.number(entry, "start", path);
    motion.end_time = r.number(entry, "end", path);
    const json& planned = r.member(entry, "planned", path);
    if (!planned.is_boolean()) r.reject(path + ".planned", "expected true or false");
    motion.planned = planned.get<bool>();
    if (!motion.planned) motion.reason = r.text(entry, "reason", path);
    motion.iterations = static_cast<std::size_t>(r.integer(entry, "iterations", path));
    motion.waypoints = static_cast<std::size_t>(r.integer(entry, "waypoints", path));
    execution.motions.push_back(std::move(motion));
  }
}

}  // namespace

ExecutionDocument parse_execution(const std::string& text, const std::string& source) {
  const Reader r(source);
  const json document = json::parse(text, nullptr, false);
  if (document.is_discarded()) throw InputError({source, 0, 0}, "not valid JSON");
  if (!document.is_object() || !document.contains("format") ||
      document.at("format") != "tenon-execution") {
    r.reject("$.format", "not a tenon execution file (expected \"format\": \"tenon-execution\")");
  }
  ExecutionDocument execution;
  execution.format_version = r.integer(document, "version", "$", 1);
  if (execution.format_version != 1) {
    r.reject("$.version", "version " + std::to_string(execution.format_version) +
                              " is not known; this tenon reads version 1");
  }
  const json& problem = r.member(document, "problem", "$");
  execution.problem_name = r.text(problem, "name", "$.problem");
  execution.problem_sha256 = r.text(problem, "sha256", "$.problem");
  execution.plan_sha256 = r.text(r.member(document, "plan", "$"), "sha256", "$.plan");
  const json& seed = r.member(document, "seed", "$");
  if (!seed.is_number_unsigned()) r.reject("$.seed", "expected a whole number >= 0");
  execution.seed = seed.get<std::uint64_t>();
  const json& limits = r.member(document, "velocity_limits", "$");
  execution.velocity_limits.base_speed = r.number(limits, "base_speed", "$.velocity_limits");
  execution.velocity_limits.base_yaw_rate = r.number(limits, "base_yaw_rate", "$.velocity_limits");
  const json& joint_speed = r.array(limits, "joint_speed", "$.velocity_limits");
  if (joint_speed.size() > static_cast<std::size_t>(robot::kMaxArmJoints)) {
    r.reject("$.velocity_limits.joint_speed", "too many joints");
  }
  execution.velocity_limits.joint_speed.size = static_cast<int>(joint_speed.size());
  for (std::size_t j = 0; j < joint_speed.size(); ++j) {
    execution.velocity_limits.joint_speed[static_cast<int>(j)] =
        r.number(joint_speed[j], "$.velocity_limits.joint_speed[" + std::to_string(j) + "]");
  }
  execution.makespan = r.number(document, "makespan", "$");
  read_robots(r, document, execution);
  read_events(r, document, execution);
  read_motions(r, document, execution);
  return execution;
}

ExecutionDocument read_execution_file(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError({path, 0, 0},
                     "cannot read the execution file: no such file (tenon execute "
                     "writes one)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "cannot open the execution file: check its permissions");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_execution(text.str(), path);
}

}  // namespace tenon::execution
