#include "tenon/plan/plan_json.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "tenon/core/error.h"

namespace tenon::plan {
namespace {

using nlohmann::json;
using ordered = nlohmann::ordered_json;

ordered pose_json(const Pose& X) {
  const Quat q(X.linear());
  const Vec3 t = X.translation();
  return {{"xyz", {t.x(), t.y(), t.z()}}, {"quaternion", {q.w(), q.x(), q.y(), q.z()}}};
}

ordered configuration_json(const robot::RobotConfiguration& q) {
  ordered joints = ordered::array();
  for (int i = 0; i < q.arm.size; ++i) joints.push_back(q.arm[i]);
  return {{"base", {{"x", q.base.x}, {"y", q.base.y}, {"yaw", q.base.yaw}}},
          {"joints", joints},
          {"gripper_opening", q.gripper_opening}};
}

[[noreturn]] void fail(const std::string& file, const std::string& where, const std::string& what) {
  throw InputError({file, 0, 0}, where + ": " + what);
}

// Typed access that names the JSON path at fault.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void reject(const std::string& path, const std::string& what) const {
    fail(file_, path, what);
  }

  const json& member(const json& object, const std::string& key, const std::string& path) const {
    if (!object.is_object()) fail(file_, path, "expected an object");
    auto it = object.find(key);
    if (it == object.end()) fail(file_, path, "missing field '" + key + "'");
    return *it;
  }
  double number(const json& value, const std::string& path) const {
    if (!value.is_number()) fail(file_, path, "expected a number, found " + std::string(value.type_name()));
    return value.get<double>();
  }
  int integer(const json& value, const std::string& path) const {
    if (!value.is_number_integer()) fail(file_, path, "expected an integer");
    return value.get<int>();
  }
  std::string text(const json& value, const std::string& path) const {
    if (!value.is_string()) fail(file_, path, "expected a string");
    return value.get<std::string>();
  }
  bool boolean(const json& value, const std::string& path) const {
    if (!value.is_boolean()) fail(file_, path, "expected true or false");
    return value.get<bool>();
  }
  const json& array(const json& value, const std::string& path) const {
    if (!value.is_array()) fail(file_, path, "expected an array");
    return value;
  }
  Pose pose(const json& value, const std::string& path) const {
    const json& xyz = array(member(value, "xyz", path), path + ".xyz");
    const json& q = array(member(value, "quaternion", path), path + ".quaternion");
    if (xyz.size() != 3) fail(file_, path + ".xyz", "expected 3 numbers");
    if (q.size() != 4) fail(file_, path + ".quaternion", "expected 4 numbers [w, x, y, z]");
    Quat rotation(number(q[0], path), number(q[1], path), number(q[2], path), number(q[3], path));
    if (std::abs(rotation.norm() - 1.0) > 1e-6) fail(file_, path + ".quaternion", "not a unit quaternion");
    return make_pose(Vec3(number(xyz[0], path), number(xyz[1], path), number(xyz[2], path)), rotation);
  }
  robot::RobotConfiguration configuration(const json& value, const std::string& path) const {
    robot::RobotConfiguration q;
    const json& base = member(value, "base", path);
    q.base.x = number(member(base, "x", path + ".base"), path + ".base.x");
    q.base.y = number(member(base, "y", path + ".base"), path + ".base.y");
    q.base.yaw = number(member(base, "yaw", path + ".base"), path + ".base.yaw");
    const json& joints = array(member(value, "joints", path), path + ".joints");
    if (joints.size() > static_cast<std::size_t>(robot::kMaxArmJoints)) {
      fail(file_, path + ".joints", "too many joint values");
    }
    q.arm.size = static_cast<int>(joints.size());
    for (std::size_t i = 0; i < joints.size(); ++i) {
      q.arm[static_cast<int>(i)] = number(joints[i], path + ".joints[" + std::to_string(i) + "]");
    }
    q.gripper_opening = number(member(value, "gripper_opening", path), path + ".gripper_opening");
    return q;
  }

 private:
  std::string file_;
};

// The JSON of each part of the document, in the file's order.
ordered operations_json(const std::vector<PlannedOperation>& planned) {
  ordered operations = ordered::array();
  for (const auto& operation : planned) {
    ordered inputs = ordered::array();
    for (const auto& input : operation.inputs) {
      inputs.push_back({{"assembly", input.assembly},
                        {"configuration", configuration_json(input.q)},
                        {"grasp", {{"part", input.part},
                                   {"index", input.grasp_index},
                                   {"X_PG", pose_json(input.X_PG)}}}});
    }
    operations.push_back({{"name", operation.name}, {"inputs", inputs}});
  }
  return operations;
}

ordered pairs_json(const std::vector<PlannedPair>& planned) {
  ordered pairs = ordered::array();
  for (const auto& pair : planned) {
    ordered entry = {{"producer", pair.producer},
                     {"consumer", pair.consumer},
                     {"assembly", pair.assembly},
                     {"kind", pair.transfer ? "transfer" : "regrasp"}};
    if (pair.transfer) entry["via_input"] = pair.via_input;
    pairs.push_back(entry);
  }
  return pairs;
}

ordered trace_json(const std::vector<TracePoint>& points) {
  ordered trace = ordered::array();
  for (const auto& point : points) {
    trace.push_back({{"t", point.seconds},
                     {"regrasps", point.regrasps},
                     {"transfers_imposed", point.transfers_imposed}});
  }
  return trace;
}

// The sections of a plan file, read in the file's order so that the first entry at fault is the
// one reported.
void read_header(const Reader& r, const json& document, PlanDocument& plan) {
  if (!document.is_object() || document.value("format", "") != "tenon-plan") {
    r.reject("$", "not a tenon plan file (expected \"format\": \"tenon-plan\")");
  }
  plan.format_version = r.integer(r.member(document, "version", "$"), "$.version");
  if (plan.format_version != 1) {
    r.reject("$.version", "unsupported plan format version " + std::to_string(plan.format_version) +
                            " (this tenon reads version 1)");
  }
  const json& problem = r.member(document, "problem", "$");
  plan.problem_file = r.text(r.member(problem, "file", "$.problem"), "$.problem.file");
  plan.problem_name = r.text(r.member(problem, "name", "$.problem"), "$.problem.name");
  plan.problem_sha256 = r.text(r.member(problem, "sha256", "$.problem"), "$.problem.sha256");
  const json& planner = r.member(document, "planner", "$");
  plan.planner = r.text(r.member(planner, "name", "$.planner"), "$.planner.name");
  const json& seed = r.member(planner, "seed", "$.planner");
  if (!seed.is_number_unsigned() && !seed.is_number_integer()) r.reject("$.planner.seed", "expected an integer");
  plan.seed = seed.get<std::uint64_t>();
}

PlannedInput read_input(const Reader& r, const json& value, const std::string& path) {
  PlannedInput input;
  input.assembly = r.text(r.member(value, "assembly", path), path + ".assembly");
  input.q = r.configuration(r.member(value, "configuration", path), path + ".configuration");
  const json& grasp = r.member(value, "grasp", path);
  input.part = r.text(r.member(grasp, "part", path + ".grasp"), path + ".grasp.part");
  input.grasp_index = r.integer(r.member(grasp, "index", path + ".grasp"), path + ".grasp.index");
  input.X_PG = r.pose(r.member(grasp, "X_PG", path + ".grasp"), path + ".grasp.X_PG");
  return input;
}

void read_operations(const Reader& r, const json& document, PlanDocument& plan) {
  const json& operations = r.array(r.member(document, "operations", "$"), "$.operations");
  for (std::size_t o = 0; o < operations.size(); ++o) {
    const std::string path = "$.operations[" + std::to_string(o) + "]";
    PlannedOperation operation;
    operation.name = r.text(r.member(operations[o], "name", path), path + ".name");
    const json& inputs = r.array(r.member(operations[o], "inputs", path), path + ".inputs");
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      operation.inputs.push_back(read_input(r, inputs[i], path + ".inputs[" + std::to_string(i) + "]"));
    }
    plan.operations.push_back(std::move(operation));
  }
}

void read_pairs(const Reader& r, const json& document, PlanDocument& plan) {
  const json& pairs = r.array(r.member(document, "sequential_pairs", "$"), "$.sequential_pairs");
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const std::string path = "$.sequential_pairs[" + std::to_string(p) + "]";
    PlannedPair pair;
    pair.producer = r.text(r.member(pairs[p], "producer", path), path + ".producer");
    pair.consumer = r.text(r.member(pairs[p], "consumer", path), path + ".consumer");
    pair.assembly = r.text(r.member(pairs[p], "assembly", path), path + ".assembly");
    const std::string kind = r.text(r.member(pairs[p], "kind", path), path + ".kind");
    if (kind != "transfer" && kind != "regrasp") {
      r.reject(path + ".kind", "expected \"transfer\" or \"regrasp\", found \"" + kind + "\"");
    }
    pair.transfer = kind == "transfer";
    if (pair.transfer) pair.via_input = r.text(r.member(pairs[p], "via_input", path), path + ".via_input");
    plan.pairs.push_back(std::move(pair));
  }
}

void read_outcome(const Reader& r, const json& document, PlanDocument& plan) {
  plan.regrasps = r.integer(r.member(document, "regrasps", "$"), "$.regrasps");
  plan.transfers = r.integer(r.member(document, "transfers", "$"), "$.transfers");
  plan.potential_transfers = r.integer(r.member(document, "potential_transfers", "$"), "$.potential_transfers");
  plan.optimal = r.boolean(r.member(document, "optimal", "$"), "$.optimal");
  plan.stopped_by = r.text(r.member(document, "stopped_by", "$"), "$.stopped_by");
  if (document.contains("seconds")) plan.seconds = r.number(document["seconds"], "$.seconds");
  const json& trace = r.array(r.member(document, "trace", "$"), "$.trace");
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const std::string path = "$.trace[" + std::to_string(i) + "]";
    TracePoint point;
    point.seconds = r.number(r.member(trace[i], "t", path), path + ".t");
    point.regrasps = r.integer(r.member(trace[i], "regrasps", path), path + ".regrasps");
    if (trace[i].contains("transfers_imposed")) point.transfers_imposed = r.integer(trace[i]["transfers_imposed"], path + ".transfers_imposed");
    plan.trace.push_back(point);
  }
}

}  // namespace

std::string to_json(const PlanDocument& plan) {
  ordered options = ordered::object();
  for (const auto& [key, value] : plan.options) options[key] = value;
  const ordered document = {
      {"format", "tenon-plan"},
      {"version", plan.format_version},
      {"problem", {{"file", plan.problem_file}, {"name", plan.problem_name}, {"sha256", plan.problem_sha256}}},
      {"planner", {{"name", plan.planner}, {"seed", plan.seed}, {"options", options}}},
      {"operations", operations_json(plan.operations)},
      {"sequential_pairs", pairs_json(plan.pairs)},
      {"regrasps", plan.regrasps},
      {"transfers", plan.transfers},
      {"potential_transfers", plan.potential_transfers},
      {"optimal", plan.optimal},
      {"stopped_by", plan.stopped_by},
      {"seconds", plan.seconds},
      {"trace", trace_json(plan.trace)}};
  return document.dump(2) + "\n";
}

PlanDocument parse_plan(const std::string& text, const std::string& name) {
  json document;
  try {
    document = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError({name, 0, 0}, std::string("not valid JSON: ") + e.what());
  } catch (const json::out_of_range& e) {  // 1e999: valid JSON, but no double holds it
    throw InputError({name, 0, 0}, std::string("a number is out of range: ") + e.what());
  }
  const Reader r(name);
  PlanDocument plan;
  read_header(r, document, plan);
  read_operations(r, document, plan);
  read_pairs(r, document, plan);
  read_outcome(r, document, plan);
  return plan;
}

PlanDocument read_plan_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "cannot open the plan file: check the path");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_plan(text.str(), path);
}

}  // namespace tenon::plan
