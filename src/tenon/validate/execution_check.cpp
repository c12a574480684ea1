#include "tenon/validate/execution_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "tenon/core/error.h"
#include "tenon/geometry/collision.h"
#include "tenon/robot/robot_in_world.h"

// The execution check reads the file and steps the paths itself: it shares no code with the
// execution planner (src/tenon/execution), only the robot model, RobotInWorld and the collision
// layer, the description of the robot and the world.
namespace tenon::validate {
namespace {

using nlohmann::json;
using robot::BodyRole;
using robot::RobotConfiguration;

struct TimedConfiguration {
  double t = 0.0;
  RobotConfiguration q;
};

struct Track {
  PlanarPose start;
  std::vector<TimedConfiguration> waypoints;
};

struct Event {
  double t = 0.0;
  std::string kind;
  int robot = -1;
  std::string operation, input, assembly, part;
  int grasp_index = -1;
};

struct ExecutionFile {
  std::vector<Track> robots;
  std::vector<Event> events;
  std::vector<std::string> unplanned;
};

[[noreturn]] void refuse(const std::string& message) {
  throw Error("not an execution file: " + message, ErrorKind::kInput);
}

const json& field(const json& object, const char* key, const std::string& where) {
  if (!object.is_object() || !object.contains(key)) refuse(where + " has no \"" + key + "\"");
  return object.at(key);
}

double number(const json& object, const char* key, const std::string& where) {
  const json& value = field(object, key, where);
  if (!value.is_number() || !std::isfinite(value.get<double>())) {
    refuse(where + "." + key + " is not a finite number");
  }
  return value.get<double>();
}

std::string text(const json& object, const char* key, const std::string& where) {
  const json& value = field(object, key, where);
  if (!value.is_string()) refuse(where + "." + key + " is not a text");
  return value.get<std::string>();
}

PlanarPose planar(const json& object, const std::string& where) {
  return {number(object, "x", where), number(object, "y", where), number(object, "yaw", where)};
}

TimedConfiguration waypoint(const json& entry, const std::string& where, int joints) {
  TimedConfiguration w;
  w.t = number(entry, "t", where);
  w.q.base = planar(field(entry, "base", where), where + ".base");
  const json& values = field(entry, "joints", where);
  if (!values.is_array() || static_cast<int>(values.size()) != joints) {
    refuse(where + ".joints does not list " + std::to_string(joints) + " joints");
  }
  w.q.arm.size = joints;
  for (int j = 0; j < joints; ++j) {
    if (!values[static_cast<std::size_t>(j)].is_number()) refuse(where + ".joints: not a number");
    w.q.arm[j] = values[static_cast<std::size_t>(j)].get<double>();
  }
  w.q.gripper_opening = number(entry, "gripper_opening", where);
  return w;
}

Event event(const json& entry, const std::string& where) {
  Event e;
  e.t = number(entry, "t", where);
  e.kind = text(entry, "kind", where);
  if (e.kind != "grasp" && e.kind != "release" && e.kind != "assemble") {
    refuse(where + ".kind is \"" + e.kind + "\"; expected grasp, release or assemble");
  }
  e.operation = text(entry, "operation", where);
  e.assembly = text(entry, "assembly", where);
  if (e.kind == "assemble") return e;
  e.robot = static_cast<int>(number(entry, "robot", where));
  e.input = text(entry, "input", where);
  if (e.kind == "grasp") {
    const json& grasp = field(entry, "grasp", where);
    e.part = text(grasp, "part", where + ".grasp");
    e.grasp_index = static_cast<int>(number(grasp, "index", where + ".grasp"));
  }
  return e;
}

ExecutionFile read_execution(const std::string& text_in, int joints) {
  const json document = json::parse(text_in, nullptr, false);
  if (document.is_discarded()) refuse("the text is not JSON");
  if (!document.is_object() || document.value("format", "") != "tenon-execution") {
    refuse("\"format\" is not \"tenon-execution\"");
  }
  ExecutionFile file;
  const json& robots = field(document, "robots", "the file");
  if (!robots.is_array()) refuse("\"robots\" is not a list");
  for (std::size_t r = 0; r < robots.size(); ++r) {
    const std::string where = "robots[" + std::to_string(r) + "]";
    Track track;
    track.start = planar(field(robots[r], "start", where), where + ".start");
    const json& waypoints = field(robots[r], "waypoints", where);
    if (!waypoints.is_array() || waypoints.empty()) refuse(where + ".waypoints is empty");
    for (std::size_t k = 0; k < waypoints.size(); ++k) {
      track.waypoints.push_back(
          waypoint(waypoints[k], where + ".waypoints[" + std::to_string(k) + "]", joints));
    }
    file.robots.push_back(std::move(track));
  }
  const json& events = field(document, "events", "the file");
  if (!events.is_array()) refuse("\"events\" is not a list");
  for (std::size_t e = 0; e < events.size(); ++e) {
    file.events.push_back(event(events[e], "events[" + std::to_string(e) + "]"));
  }
  const json& unplanned = field(document, "unplanned", "the file");
  if (!unplanned.is_array()) refuse("\"unplanned\" is not a list");
  for (const json& motion : unplanned) file.unplanned.push_back(motion.dump());
  return file;
}

// Linear in x, y, joints and opening; yaw along the shorter arc (docs/execution-format.md).
RobotConfiguration between(const RobotConfiguration& a, const RobotConfiguration& b, double s) {
  RobotConfiguration q = a;
  const double turn = std::remainder(b.base.yaw - a.base.yaw, 2 * 3.14159265358979323846);
  q.base = {a.base.x + s * (b.base.x - a.base.x), a.base.y + s * (b.base.y - a.base.y),
            a.base.yaw + s * turn};
  for (int j = 0; j < a.arm.size; ++j) q.arm[j] = a.arm[j] + s * (b.arm[j] - a.arm[j]);
  q.gripper_opening = a.gripper_opening + s * (b.gripper_opening - a.gripper_opening);
  return q;
}

double yaw_gap(double a, double b) {
  return std::abs(std::remainder(a - b, 2 * 3.14159265358979323846));
}

bool same_place(const RobotConfiguration& a, const RobotConfiguration& b, double tolerance) {
  if (std::abs(a.base.x - b.base.x) > tolerance || std::abs(a.base.y - b.base.y) > tolerance ||
      yaw_gap(a.base.yaw, b.base.yaw) > tolerance || a.arm.size != b.arm.size) {
    return false;
  }
  for (int j = 0; j < a.arm.size; ++j) {
    if (std::abs(a.arm[j] - b.arm[j]) > tolerance) return false;
  }
  return true;
}

double rotation_gap(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

struct Item {
  std::vector<std::pair<PartId, Pose>> parts;  // X_WP
  std::set<int> holders;
};

// What a segment's robot may touch, and near which gripper pose (docs/execution-format.md).
struct Zones {
  std::set<std::string> gripper_items;  // grasped next or released last
  std::vector<Pose> gripper_near;
  std::optional<Pose> lift_off;           // carried may touch obstacles and floor
  std::set<std::string> insertion_items;  // carried may touch these
  std::optional<Pose> insertion_near;
};

class ExecutionChecker {
 public:
  ExecutionChecker(const scene::Problem& problem, const plan::PlanDocument& plan,
                   ExecutionFile file, const ExecutionCheckOptions& options)
      : problem_(problem),
        plan_(plan),
        file_(std::move(file)),
        options_(options),
        model_(*problem.team.model),
        world_(robot::RobotInWorld::on_floor(model_, problem.floor_height)),
        floor_(geometry::CollisionShape::half_space_below(problem.floor_height)),
        limits_(model_.velocity_limits()),
        held_(file_.robots.size()),
        carry_start_(file_.robots.size(), Pose::Identity()),
        last_release_(file_.robots.size()) {}

  ExecutionReport run() {
    check_team();
    place_raw_inputs();
    walk_timeline();
    for (std::size_t o = 0; o < problem_.operations.size(); ++o) {
      const auto& name = problem_.operations[o].name;
      if (assembled_.count(name) == 0) add("assemble", name, "", "the operation never happens");
    }
    for (const Track& track : file_.robots) {
      report_.makespan = std::max(report_.makespan, track.waypoints.back().t);
    }
    for (const auto& motion : file_.unplanned) {
      add("unplanned", "", "", "a motion the file lists as not planned: " + motion);
    }
    return std::move(report_);
  }

 private:
  void add(const std::string& kind, const std::string& operation, const std::string& input,
           const std::string& message) {
    // One message of each text is enough: a path through a wall is found at many states.
    if (!said_.insert(kind + operation + input + message).second) return;
    report_.violations.push_back({kind, operation, input, message});
  }
  static std::string robot_name(int r) { return "robot " + std::to_string(r); }
  // When the segment being checked starts, to find it in the file.
  std::string during_segment() const {
    char text[48];
    std::snprintf(text, sizeof text, " (on its path from t = %.3f s)", segment_start_);
    return text;
  }

  void check_team();
  void place_raw_inputs();
  void walk_timeline();
  void on_event(const Event& event);
  void on_grasp(const Event& event);
  void on_release(const Event& event);
  void on_assemble(const Event& event);
  void on_segment(int robot, std::size_t k);
  void check_velocity(int robot, const TimedConfiguration& a, const TimedConfiguration& b);
  void check_mount(int robot);
  Zones zones_for(int robot, double t0, double t1) const;
  struct Standing {
    const geometry::CollisionBody* body;
    Pose X_WB;
    geometry::Aabb box;
    std::string what;
    std::string item;  // the assembly it belongs to, or empty
    bool obstacle = false;
  };
  std::vector<Standing> standing(int robot, double t) const;
  void check_state(int robot, const RobotConfiguration& q,
                   const std::vector<std::pair<PartId, Pose>>& carried_X_GP, const Zones& zones,
                   const std::vector<Standing>& around);
  void check_carried(int robot, const RobotConfiguration& q, const robot::WorldBodies& bodies,
                     const std::vector<std::pair<PartId, Pose>>& carried_X_GP, const Zones& zones,
                     const std::vector<Standing>& around);
  RobotConfiguration at(int robot, double t) const;
  const plan::PlannedInput* planned(const std::string& operation, const std::string& input) const;

  const scene::Problem& problem_;
  const plan::PlanDocument& plan_;
  ExecutionFile file_;
  const ExecutionCheckOptions& options_;
  const robot::RobotModel& model_;
  const robot::RobotInWorld world_;
  geometry::CollisionShape floor_;
  robot::VelocityLimits limits_;
  std::map<std::string, Item> items_;
  std::vector<std::string> held_;  // per robot, the assembly it holds, or empty
  std::vector<Pose> carry_start_;  // gripper pose where the robot's current carry began
  std::vector<std::optional<std::pair<std::string, Pose>>> last_release_;
  std::map<int, std::pair<std::string, int>> grasp_of_;  // robot -> (part, grasp index)
  std::map<std::string, int> assembled_;
  std::set<std::string> said_;
  double segment_start_ = 0.0;
  ExecutionReport report_;
};

// An arm on a fixed mount: its start and every waypoint has its base on its own mount.
void ExecutionChecker::check_mount(int robot) {
  const auto mounts = model_.fixed_mounts();
  if (mounts.empty() || robot >= static_cast<int>(mounts.size())) return;
  const PlanarPose& mount = mounts[static_cast<std::size_t>(robot)];
  const auto off = [&](const PlanarPose& base) {
    return std::abs(base.x - mount.x) > options_.configuration_tolerance ||
           std::abs(base.y - mount.y) > options_.configuration_tolerance ||
           yaw_gap(base.yaw, mount.yaw) > options_.configuration_tolerance;
  };
  const Track& track = file_.robots[static_cast<std::size_t>(robot)];
  if (off(track.start)) {
    add("base", "", "",
        robot_name(robot) + " is an arm on a fixed mount but starts away from its mount");
  }
  for (const auto& waypoint : track.waypoints) {
    if (off(waypoint.q.base)) {
      add("base", "", "",
          robot_name(robot) + " is an arm on a fixed mount but its base leaves the mount at t = " +
              std::to_string(waypoint.t) + " s");
      return;
    }
  }
}

void ExecutionChecker::check_team() {
  if (static_cast<int>(file_.robots.size()) != problem_.team.count) {
    add("team", "", "",
        "the file moves " + std::to_string(file_.robots.size()) + " robots; the problem has " +
            std::to_string(problem_.team.count));
  }
  for (std::size_t r = 0; r < file_.robots.size(); ++r) {
    const Track& track = file_.robots[r];
    const auto& first = track.waypoints.front();
    if (first.t != 0.0 ||
        std::abs(first.q.base.x - track.start.x) > options_.configuration_tolerance ||
        std::abs(first.q.base.y - track.start.y) > options_.configuration_tolerance ||
        yaw_gap(first.q.base.yaw, track.start.yaw) > options_.configuration_tolerance) {
      add("continuity", "", "",
          robot_name(static_cast<int>(r)) + " does not begin at its start pose at t = 0");
    }
    check_mount(static_cast<int>(r));
    if (r < problem_.team.start.size()) {
      const PlanarPose& given = problem_.team.start[r];
      if (std::abs(given.x - track.start.x) > options_.configuration_tolerance ||
          std::abs(given.y - track.start.y) > options_.configuration_tolerance ||
          yaw_gap(given.yaw, track.start.yaw) > options_.configuration_tolerance) {
        add("continuity", "", "",
            robot_name(static_cast<int>(r)) +
                " starts elsewhere than the problem's robots.start says");
      }
    }
  }
}

// Every input that no sequential pair brings lies where its operation holds it.
void ExecutionChecker::place_raw_inputs() {
  std::set<std::pair<std::size_t, std::size_t>> brought;
  for (const auto& pair : problem_.sequential_pairs) {
    brought.insert({pair.consumer.index(), pair.consumer_input.index()});
  }
  for (std::size_t o = 0; o < problem_.operations.size(); ++o) {
    const auto& op = problem_.operations[o];
    for (std::size_t i = 0; i < op.inputs.size(); ++i) {
      if (brought.count({o, i}) != 0) continue;
      const auto& assembly = problem_.assembly(op.inputs[i].assembly);
      Item item;
      for (const auto& placed : assembly.parts) {
        item.parts.emplace_back(placed.part, op.X_WO * op.inputs[i].X_OI * placed.X_AP);
      }
      items_[assembly.name] = std::move(item);
    }
  }
}

RobotConfiguration ExecutionChecker::at(int robot, double t) const {
  const auto& waypoints = file_.robots[static_cast<std::size_t>(robot)].waypoints;
  std::size_t k = 0;
  while (k + 1 < waypoints.size() && waypoints[k + 1].t <= t) ++k;
  if (k + 1 < waypoints.size() && waypoints[k].t < t) {
    const double span = waypoints[k + 1].t - waypoints[k].t;
    return between(waypoints[k].q, waypoints[k + 1].q, span > 0 ? (t - waypoints[k].t) / span : 1);
  }
  return waypoints[k].q;
}

const plan::PlannedInput* ExecutionChecker::planned(const std::string& operation,
                                                    const std::string& input) const {
  for (const auto& op : plan_.operations) {
    if (op.name != operation) continue;
    for (const auto& entry : op.inputs) {
      if (entry.assembly == input) return &entry;
    }
  }
  return nullptr;
}

// Events and motions in time order: at one instant, events first (a grasp ends an approach and
// begins a carry), then the motions that start then. One robot moves at a time.
void ExecutionChecker::walk_timeline() {
  struct Entry {
    double t;
    int order;
    int robot;
    std::size_t index;
  };
  std::vector<Entry> entries;
  for (std::size_t e = 0; e < file_.events.size(); ++e) {
    entries.push_back({file_.events[e].t, 0, -1, e});
  }
  for (std::size_t r = 0; r < file_.robots.size(); ++r) {
    const auto& waypoints = file_.robots[r].waypoints;
    for (std::size_t k = 0; k + 1 < waypoints.size(); ++k) {
      entries.push_back({waypoints[k].t, 1, static_cast<int>(r), k});
    }
  }
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.t < b.t || (a.t == b.t && a.order < b.order);
  });
  double busy_until = 0.0;
  int busy_robot = -1;
  for (const Entry& entry : entries) {
    if (entry.order == 0) {
      on_event(file_.events[entry.index]);
      continue;
    }
    const auto& waypoints = file_.robots[static_cast<std::size_t>(entry.robot)].waypoints;
    const double t1 = waypoints[entry.index + 1].t;
    if (t1 > entry.t && !same_place(waypoints[entry.index].q, waypoints[entry.index + 1].q, 0.0)) {
      if (busy_robot >= 0 && busy_robot != entry.robot && entry.t < busy_until - 1e-9) {
        add("semantics", "", "",
            robot_name(entry.robot) + " and " + robot_name(busy_robot) +
                " move at once (from t = " + std::to_string(entry.t) +
                " s); one robot moves at a time");
      }
      if (t1 > busy_until) {
        busy_until = t1;
        busy_robot = entry.robot;
      }
    }
    on_segment(entry.robot, entry.index);
  }
}

void ExecutionChecker::on_event(const Event& event) {
  if (event.kind != "assemble" &&
      (event.robot < 0 || event.robot >= static_cast<int>(file_.robots.size()))) {
    add("team", event.operation, event.input,
        "an event names " + robot_name(event.robot) + ", not in the team");
    return;
  }
  if (event.kind == "grasp") on_grasp(event);
  if (event.kind == "release") on_release(event);
  if (event.kind == "assemble") on_assemble(event);
}

void ExecutionChecker::on_grasp(const Event& event) {
  const int r = event.robot;
  auto& held = held_[static_cast<std::size_t>(r)];
  if (!held.empty()) {
    add("team", event.operation, event.input,
        robot_name(r) + " grasps '" + event.assembly + "' while it holds '" + held +
            "': one robot in two places at once");
    return;
  }
  const auto found = items_.find(event.assembly);
  if (found == items_.end()) {
    add("grasp", event.operation, event.input,
        "'" + event.assembly + "' is nowhere to be grasped at t = " + std::to_string(event.t));
    return;
  }
  const plan::PlannedInput* entry = planned(event.operation, event.input);
  if (entry == nullptr || entry->part != event.part ||
      entry->grasp_index.value() != event.grasp_index) {
    add("grasp", event.operation, event.input,
        robot_name(r) + " grasps with another grasp than the plan's");
    return;
  }
  const RobotConfiguration q = at(r, event.t);
  const auto part = problem_.find_part(event.part);
  const Pose X_WG = world_.gripper_pose(q);
  bool on_grasp = false;
  for (const auto& [id, X_WP] : found->second.parts) {
    if (!part || id != *part) continue;
    const Pose X_WG_grasp = X_WP * entry->X_PG;
    on_grasp = translation_distance(X_WG, X_WG_grasp) <= options_.grasp_tolerance &&
               rotation_gap(X_WG, X_WG_grasp) <= options_.grasp_tolerance;
  }
  if (!on_grasp) {
    add("grasp", event.operation, event.input,
        robot_name(r) + "'s gripper is not on the grasp of '" + event.part + "' when it closes");
  }
  // A part where it lies is taken at the planned configuration; a hand-off, from another robot.
  if (found->second.holders.empty() && !same_place(q, entry->q, options_.configuration_tolerance)) {
    add("grasp", event.operation, event.input,
        robot_name(r) + " grasps '" + event.assembly + "' away from its planned configuration");
  }
  found->second.holders.insert(r);
  held = event.assembly;
  grasp_of_[r] = {event.part, event.grasp_index};
  carry_start_[static_cast<std::size_t>(r)] = X_WG;
}

void ExecutionChecker::on_release(const Event& event) {
  const int r = event.robot;
  auto& held = held_[static_cast<std::size_t>(r)];
  if (held != event.assembly) {
    add("release", event.operation, event.input,
        robot_name(r) + " releases '" + event.assembly + "', which it does not hold");
    return;
  }
  Item& item = items_[held];
  const RobotConfiguration q = at(r, event.t);
  const plan::PlannedInput* entry = planned(event.operation, event.input);
  const bool at_plan =
      entry != nullptr && same_place(q, entry->q, options_.configuration_tolerance);
  if (!at_plan && item.holders.size() < 2) {
    add("release", event.operation, event.input,
        robot_name(r) + " lets go of '" + held +
            "' away from its planned configuration, with no other robot holding it");
  }
  item.holders.erase(r);
  last_release_[static_cast<std::size_t>(r)] = std::make_pair(held, world_.gripper_pose(q));
  held.clear();
}

void ExecutionChecker::on_assemble(const Event& event) {
  const auto operation = problem_.find_operation(event.operation);
  if (!operation) {
    add("assemble", event.operation, "", "no such operation in the problem");
    return;
  }
  if (assembled_[event.operation]++ > 0)
    add("assemble", event.operation, "", "the operation happens twice");
  const scene::Operation& op = problem_.operation(*operation);
  Item output;
  std::set<int> robots;
  for (const auto& input : op.inputs) {
    const auto& name = problem_.assembly(input.assembly).name;
    const auto found = items_.find(name);
    const plan::PlannedInput* entry = planned(op.name, name);
    if (found == items_.end() || found->second.holders.size() != 1 || entry == nullptr) {
      add("assemble", op.name, name,
          "the input is not held by exactly one robot when the operation happens");
      continue;
    }
    const int r = *found->second.holders.begin();
    if (!robots.insert(r).second) {
      add("team", op.name, name,
          robot_name(r) + " holds two inputs of the operation: one robot in two places at once");
    }
    if (!same_place(at(r, event.t), entry->q, options_.configuration_tolerance)) {
      add("continuity", op.name, name,
          robot_name(r) + " is not at its planned configuration when the operation happens");
    }
    const auto grasp = grasp_of_.find(r);
    if (grasp == grasp_of_.end() ||
        grasp->second != std::make_pair(entry->part, entry->grasp_index.value())) {
      add("assemble", op.name, name,
          robot_name(r) + " does not hold the input with the plan's grasp");
    }
    items_.erase(found);
    output.holders.insert(r);
    for (const auto& placed : problem_.assembly(input.assembly).parts) {
      output.parts.emplace_back(placed.part, op.X_WO * input.X_OI * placed.X_AP);
    }
  }
  const std::string& out = problem_.assembly(op.output).name;
  for (int r : output.holders) {
    held_[static_cast<std::size_t>(r)] = out;
    carry_start_[static_cast<std::size_t>(r)] = world_.gripper_pose(at(r, event.t));
  }
  items_[out] = std::move(output);
}

void ExecutionChecker::check_velocity(int robot, const TimedConfiguration& a,
                                      const TimedConfiguration& b) {
  const double dt = b.t - a.t;
  const double slack = 1 + options_.velocity_tolerance;
  const bool fast = std::hypot(b.q.base.x - a.q.base.x, b.q.base.y - a.q.base.y) >
                        limits_.base_speed * dt * slack ||
                    yaw_gap(b.q.base.yaw, a.q.base.yaw) > limits_.base_yaw_rate * dt * slack;
  bool joints_fast = false;
  for (int j = 0; j < a.q.arm.size; ++j) {
    joints_fast =
        joints_fast || std::abs(b.q.arm[j] - a.q.arm[j]) > limits_.joint_speed[j] * dt * slack;
  }
  if (dt <= 0) {
    add("continuity", "", "",
        robot_name(robot) + " jumps at t = " + std::to_string(a.t) + " s (a teleport)");
  } else if (fast || joints_fast) {
    add("velocity", "", "",
        robot_name(robot) + " moves faster than its velocity limits between t = " +
            std::to_string(a.t) + " and " + std::to_string(b.t) + " s");
  }
}

Zones ExecutionChecker::zones_for(int robot, double t0, double t1) const {
  Zones zones;
  const auto& released = last_release_[static_cast<std::size_t>(robot)];
  if (released) {
    zones.gripper_items.insert(released->first);
    zones.gripper_near.push_back(released->second);
  }
  for (const Event& event : file_.events) {
    if (event.kind == "grasp" && event.robot == robot && event.t >= t1) {
      zones.gripper_items.insert(event.assembly);
      zones.gripper_near.push_back(world_.gripper_pose(at(robot, event.t)));
      break;
    }
  }
  const std::string& held = held_[static_cast<std::size_t>(robot)];
  if (held.empty()) return zones;
  zones.lift_off = carry_start_[static_cast<std::size_t>(robot)];
  const auto assembly = problem_.find_assembly(held);
  if (!assembly || !problem_.assembly(*assembly).consumer.valid()) return zones;
  const scene::Operation& consumer = problem_.operation(problem_.assembly(*assembly).consumer);
  for (const Event& event : file_.events) {
    if (event.kind == "assemble" && event.operation == consumer.name && event.t >= t0) {
      zones.insertion_near = world_.gripper_pose(at(robot, event.t));
      for (const auto& input : consumer.inputs) {
        zones.insertion_items.insert(problem_.assembly(input.assembly).name);
      }
    }
  }
  return zones;
}

void ExecutionChecker::on_segment(int robot, std::size_t k) {
  const auto& a = file_.robots[static_cast<std::size_t>(robot)].waypoints[k];
  const auto& b = file_.robots[static_cast<std::size_t>(robot)].waypoints[k + 1];
  if (b.t < a.t) {
    add("continuity", "", "",
        robot_name(robot) + "'s waypoints go back in time at t = " + std::to_string(a.t));
    return;
  }
  if (same_place(a.q, b.q, 0.0)) return;  // standing, or only the gripper opening changes
  check_velocity(robot, a, b);
  ++report_.motions;
  std::vector<std::pair<PartId, Pose>> carried;  // X_GP
  const std::string& held = held_[static_cast<std::size_t>(robot)];
  Item* item = held.empty() ? nullptr : &items_[held];
  if (item != nullptr && item->holders.size() > 1) {
    add("carried", "", held,
        robot_name(robot) + " moves while another robot also holds '" + held + "'");
  }
  const Pose X_GW = world_.gripper_pose(a.q).inverse();
  if (item != nullptr) {
    for (const auto& [id, X_WP] : item->parts) carried.emplace_back(id, X_GW * X_WP);
  }
  double steps = std::hypot(b.q.base.x - a.q.base.x, b.q.base.y - a.q.base.y) / options_.base_step;
  steps = std::max(steps, yaw_gap(b.q.base.yaw, a.q.base.yaw) / options_.angle_step);
  for (int j = 0; j < a.q.arm.size; ++j) {
    steps = std::max(steps, std::abs(b.q.arm[j] - a.q.arm[j]) / options_.angle_step);
  }
  const int n = std::max(1, static_cast<int>(std::ceil(steps)));
  const Zones zones = zones_for(robot, a.t, b.t);
  const std::vector<Standing> around = standing(robot, a.t);
  segment_start_ = a.t;
  for (int s = 0; s <= n; ++s) {
    check_state(robot, between(a.q, b.q, static_cast<double>(s) / n), carried, zones, around);
  }
  report_.states_checked += n + 1;
  if (item != nullptr) {
    const Pose X_WG = world_.gripper_pose(b.q);
    for (std::size_t p = 0; p < carried.size(); ++p)
      item->parts[p].second = X_WG * carried[p].second;
  }
}

// Everything that stands still while `robot` moves: obstacles, assemblies not carried by it,
// the other robots where they are at t.
std::vector<ExecutionChecker::Standing> ExecutionChecker::standing(int robot, double t) const {
  std::vector<Standing> around;
  for (const auto& obstacle : problem_.obstacles) {
    around.push_back({&obstacle.body, obstacle.X_WB,
                      obstacle.body.local_aabb().transformed(obstacle.X_WB),
                      "obstacle '" + obstacle.name + "'", "", true});
  }
  const std::string& held = held_[static_cast<std::size_t>(robot)];
  for (const auto& [name, item] : items_) {
    if (name == held) continue;
    for (const auto& [id, X_WP] : item.parts) {
      const auto& body = problem_.part(id).body;
      around.push_back({&body, X_WP, body.local_aabb().transformed(X_WP),
                        "part '" + problem_.part(id).name + "' of '" + name + "'", name, false});
    }
  }
  const auto bodies = model_.bodies();
  robot::WorldBodies posed;
  for (std::size_t r = 0; r < file_.robots.size(); ++r) {
    if (static_cast<int>(r) == robot) continue;
    world_.world_bodies(at(static_cast<int>(r), t), posed);
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      around.push_back({&bodies[b].geometry, posed.X_WB[b], posed.body_aabbs[b],
                        robot_name(static_cast<int>(r)) + "'s " + bodies[b].name, "", false});
    }
  }
  return around;
}

bool near_any(const Pose& X_WG, const std::vector<Pose>& poses, double zone) {
  return std::any_of(poses.begin(), poses.end(),
                     [&](const Pose& X) { return translation_distance(X_WG, X) <= zone; });
}

std::string kind_of(const std::string& what) {
  if (what.rfind("obstacle", 0) == 0) return "obstacle";
  if (what.rfind("part", 0) == 0) return "part";
  return "robot_robot";
}

void ExecutionChecker::check_state(int robot, const RobotConfiguration& q,
                                   const std::vector<std::pair<PartId, Pose>>& carried_X_GP,
                                   const Zones& zones, const std::vector<Standing>& around) {
  const std::string who = robot_name(robot);
  if (!model_.within_limits(q.arm))
    add("joint_limits", "", "", who + " leaves its joint limits" + during_segment());
  if (model_.self_collides(q))
    add("self_collision", "", "", who + " collides with itself" + during_segment());
  robot::WorldBodies posed;
  world_.world_bodies(q, posed);
  const auto bodies = model_.bodies();
  const bool gripper_zone =
      near_any(world_.gripper_pose(q), zones.gripper_near, options_.contact_zone);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto role = bodies[b].role;
    if (role != BodyRole::kBase &&
        geometry::intersects(bodies[b].geometry, posed.X_WB[b], floor_, Pose::Identity())) {
      add("floor", "", "",
          who + "'s " + bodies[b].name + " reaches into the floor" + during_segment());
    }
    const bool gripper = role == BodyRole::kPalm || role == BodyRole::kFinger;
    for (const Standing& other : around) {
      if (!posed.body_aabbs[b].overlaps(other.box)) continue;
      if (gripper && gripper_zone && zones.gripper_items.count(other.item) != 0) continue;
      if (geometry::intersects(bodies[b].geometry, posed.X_WB[b], *other.body, other.X_WB)) {
        add(kind_of(other.what), "", "",
            who + "'s " + bodies[b].name + " collides with " + other.what + during_segment());
      }
    }
  }
  if (!carried_X_GP.empty()) check_carried(robot, q, posed, carried_X_GP, zones, around);
}

void ExecutionChecker::check_carried(int robot, const RobotConfiguration& q,
                                     const robot::WorldBodies& posed,
                                     const std::vector<std::pair<PartId, Pose>>& carried_X_GP,
                                     const Zones& zones, const std::vector<Standing>& around) {
  const std::string who = robot_name(robot);
  const Pose X_WG = world_.gripper_pose(q);
  const bool lifting =
      zones.lift_off && translation_distance(X_WG, *zones.lift_off) <= options_.contact_zone;
  const bool inserting = zones.insertion_near &&
                         translation_distance(X_WG, *zones.insertion_near) <= options_.contact_zone;
  const auto bodies = model_.bodies();
  for (const auto& [id, X_GP] : carried_X_GP) {
    const auto& part = problem_.part(id);
    const Pose X_WP = X_WG * X_GP;
    const geometry::Aabb box = part.body.local_aabb().transformed(X_WP);
    if (!lifting && geometry::intersects(part.body, X_WP, floor_, Pose::Identity())) {
      add("carried", "", "",
          "part '" + part.name + "' carried by " + who + " reaches into the floor" +
              during_segment());
    }
    for (const Standing& other : around) {
      if (!box.overlaps(other.box)) continue;
      if (lifting && other.obstacle) continue;
      if (inserting && zones.insertion_items.count(other.item) != 0) continue;
      if (geometry::intersects(part.body, X_WP, *other.body, other.X_WB)) {
        add("carried", "", "",
            "part '" + part.name + "' carried by " + who + " collides with " + other.what +
                during_segment());
      }
    }
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const auto role = bodies[b].role;
      if (role == BodyRole::kPalm || role == BodyRole::kFinger) continue;
      if (box.overlaps(posed.body_aabbs[b]) &&
          geometry::intersects(part.body, X_WP, bodies[b].geometry, posed.X_WB[b])) {
        add("carried", "", "",
            "part '" + part.name + "' carried by " + who + " collides with its " + bodies[b].name +
                during_segment());
      }
    }
  }
}

}  // namespace

ExecutionReport validate_execution(const scene::Problem& problem, const plan::PlanDocument& plan,
                                   const std::string& execution_json,
                                   const ExecutionCheckOptions& options) {
  ExecutionFile file = read_execution(execution_json, problem.team.model->num_arm_joints());
  return ExecutionChecker(problem, plan, std::move(file), options).run();
}

}  // namespace tenon::validate
