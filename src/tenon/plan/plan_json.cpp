#include "tenon/plan/plan_json.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <vector>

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
    if (!value.is_number())
      fail(file_, path, "expected a number, found " + std::string(value.type_name()));
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(file_, path, "expected a finite number");
    return x;
  }
  // A whole number in [lowest, highest], checked before any conversion so that nothing wraps.
  double non_negative(const json& value, const std::string& path) const {
    const double x = number(value, path);
    if (x < 0.0) fail(file_, path, "expected a number >= 0, found " + value.dump());
    return x;
  }

  int integer(const json& value, const std::string& path, int lowest = 0,
              int highest = std::numeric_limits<int>::max()) const {
    if (!value.is_number_integer()) fail(file_, path, "expected an integer");
    const bool in_range =
        value.is_number_unsigned()
            ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(highest)
            : value.get<std::int64_t>() >= lowest && value.get<std::int64_t>() <= highest;
    if (!in_range) {
      fail(file_, path,
           "expected an integer from " + std::to_string(lowest) + " to " + std::to_string(highest) +
               ", found " + value.dump());
    }
    return static_cast<int>(value.get<std::int64_t>());
  }
  // Refuses any key of `object` the format does not define there, so that a misspelt or
  // injected entry is not silently ignored.
  void only_fields(const json& object, const std::string& path,
                   std::initializer_list<const char*> known) const {
    if (!object.is_object()) fail(file_, path, "expected an object");
    for (const auto& [key, value] : object.items()) {
      bool found = false;
      for (const char* k : known) found = found || key == k;
      if (!found) fail(file_, path, "unknown field '" + key + "'");
    }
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
    only_fields(value, path, {"xyz", "quaternion"});
    const json& xyz = array(member(value, "xyz", path), path + ".xyz");
    const json& q = array(member(value, "quaternion", path), path + ".quaternion");
    if (xyz.size() != 3) fail(file_, path + ".xyz", "expected 3 numbers");
    if (q.size() != 4) fail(file_, path + ".quaternion", "expected 4 numbers [w, x, y, z]");
    const auto element = [&](const json& list, const std::string& name, int i) {
      return number(list[static_cast<std::size_t>(i)],
                    path + "." + name + "[" + std::to_string(i) + "]");
    };
    Quat rotation(element(q, "quaternion", 0), element(q, "quaternion", 1),
                  element(q, "quaternion", 2), element(q, "quaternion", 3));
    if (std::abs(rotation.norm() - 1.0) > 1e-6)
      fail(file_, path + ".quaternion", "not a unit quaternion");
    return make_pose(Vec3(element(xyz, "xyz", 0), element(xyz, "xyz", 1), element(xyz, "xyz", 2)),
                     rotation);
  }
  robot::RobotConfiguration configuration(const json& value, const std::string& path) const {
    robot::RobotConfiguration q;
    only_fields(value, path, {"base", "joints", "gripper_opening"});
    const json& base = member(value, "base", path);
    only_fields(base, path + ".base", {"x", "y", "yaw"});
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
      ordered entry = {{"assembly", input.assembly}};
      if (input.arm > 0) entry["arm"] = input.arm;  // fixed-base arms only: old plans unchanged
      entry["configuration"] = configuration_json(input.q);
      entry["grasp"] = {{"part", input.part},
                        {"index", input.grasp_index.value()},
                        {"X_PG", pose_json(input.X_PG)}};
      inputs.push_back(std::move(entry));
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
  if (!document.is_object()) {
    r.reject("$", "not a tenon plan file (expected an object with \"format\": \"tenon-plan\")");
  }
  const std::string format = r.text(r.member(document, "format", "$"), "$.format");
  if (format != "tenon-plan") {
    r.reject("$.format", "not a tenon plan file (expected \"format\": \"tenon-plan\")");
  }
  plan.format_version = r.integer(r.member(document, "version", "$"), "$.version");
  if (plan.format_version != 1) {
    r.reject("$.version", "unsupported plan format version " + std::to_string(plan.format_version) +
                              " (this tenon reads version 1)");
  }
  const json& problem = r.member(document, "problem", "$");
  r.only_fields(problem, "$.problem", {"file", "name", "sha256"});
  plan.problem_file = r.text(r.member(problem, "file", "$.problem"), "$.problem.file");
  plan.problem_name = r.text(r.member(problem, "name", "$.problem"), "$.problem.name");
  plan.problem_sha256 = r.text(r.member(problem, "sha256", "$.problem"), "$.problem.sha256");
  const json& planner = r.member(document, "planner", "$");
  r.only_fields(planner, "$.planner", {"name", "seed", "options"});
  plan.planner = r.text(r.member(planner, "name", "$.planner"), "$.planner.name");
  const json& seed = r.member(planner, "seed", "$.planner");
  // The parser keeps every integer >= 0 as unsigned: a signed one is negative.
  if (!seed.is_number_unsigned())
    r.reject("$.planner.seed", "expected an integer from 0 to 2^64 - 1");
  plan.seed = seed.get<std::uint64_t>();
  if (const auto options = planner.find("options"); options != planner.end()) {  // optional
    if (!options->is_object()) r.reject("$.planner.options", "expected an object");
    for (const auto& [key, value] : options->items()) {
      plan.options[key] = r.text(value, "$.planner.options." + key);
    }
  }
}

PlannedInput read_input(const Reader& r, const json& value, const std::string& path) {
  PlannedInput input;
  r.only_fields(value, path, {"assembly", "arm", "configuration", "grasp"});
  input.assembly = r.text(r.member(value, "assembly", path), path + ".assembly");
  if (value.contains("arm")) {
    input.arm = r.integer(value.at("arm"), path + ".arm", 1);
  }
  input.q = r.configuration(r.member(value, "configuration", path), path + ".configuration");
  const json& grasp = r.member(value, "grasp", path);
  r.only_fields(grasp, path + ".grasp", {"part", "index", "X_PG"});
  input.part = r.text(r.member(grasp, "part", path + ".grasp"), path + ".grasp.part");
  input.grasp_index =
      GraspId(r.integer(r.member(grasp, "index", path + ".grasp"), path + ".grasp.index"));
  input.X_PG = r.pose(r.member(grasp, "X_PG", path + ".grasp"), path + ".grasp.X_PG");
  return input;
}

// Refuses a second entry under a name already seen in the same list: with two, a reader by name
// would take one and silently ignore the other.
class FirstSeen {
 public:
  void check(const Reader& r, const std::string& name, const std::string& path, const char* what) {
    const auto [it, inserted] = seen_.emplace(name, path);
    if (!inserted)
      r.reject(path, std::string(what) + " '" + name + "' appears twice, first at " + it->second);
  }

 private:
  std::map<std::string, std::string> seen_;
};

PlannedOperation read_operation(const Reader& r, const json& value, const std::string& path) {
  PlannedOperation operation;
  r.only_fields(value, path, {"name", "inputs"});
  operation.name = r.text(r.member(value, "name", path), path + ".name");
  const json& inputs = r.array(r.member(value, "inputs", path), path + ".inputs");
  FirstSeen assemblies;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const std::string input_path = path + ".inputs[" + std::to_string(i) + "]";
    operation.inputs.push_back(read_input(r, inputs[i], input_path));
    assemblies.check(r, operation.inputs.back().assembly, input_path + ".assembly", "input");
  }
  return operation;
}

void read_operations(const Reader& r, const json& document, PlanDocument& plan) {
  const json& operations = r.array(r.member(document, "operations", "$"), "$.operations");
  FirstSeen names;
  for (std::size_t o = 0; o < operations.size(); ++o) {
    const std::string path = "$.operations[" + std::to_string(o) + "]";
    plan.operations.push_back(read_operation(r, operations[o], path));
    names.check(r, plan.operations.back().name, path + ".name", "operation");
  }
}

PlannedPair read_pair(const Reader& r, const json& value, const std::string& path) {
  PlannedPair pair;
  r.only_fields(value, path, {"producer", "consumer", "assembly", "kind", "via_input"});
  pair.producer = r.text(r.member(value, "producer", path), path + ".producer");
  pair.consumer = r.text(r.member(value, "consumer", path), path + ".consumer");
  pair.assembly = r.text(r.member(value, "assembly", path), path + ".assembly");
  const std::string kind = r.text(r.member(value, "kind", path), path + ".kind");
  if (kind != "transfer" && kind != "regrasp") {
    r.reject(path + ".kind", "expected \"transfer\" or \"regrasp\", found \"" + kind + "\"");
  }
  pair.transfer = kind == "transfer";
  if (pair.transfer) {
    pair.via_input = r.text(r.member(value, "via_input", path), path + ".via_input");
  } else if (value.contains("via_input")) {
    r.reject(path + ".via_input", "a regrasp keeps no grasp: via_input belongs to a transfer only");
  }
  return pair;
}

void read_pairs(const Reader& r, const json& document, PlanDocument& plan) {
  const json& pairs = r.array(r.member(document, "sequential_pairs", "$"), "$.sequential_pairs");
  FirstSeen seen;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const std::string path = "$.sequential_pairs[" + std::to_string(p) + "]";
    plan.pairs.push_back(read_pair(r, pairs[p], path));
    const auto& pair = plan.pairs.back();
    seen.check(r, pair.producer + "' -> '" + pair.consumer, path, "the pair");
  }
}

TracePoint read_trace_point(const Reader& r, const json& value, const std::string& path) {
  TracePoint point;
  r.only_fields(value, path, {"t", "regrasps", "transfers_imposed"});
  point.seconds = r.non_negative(r.member(value, "t", path), path + ".t");
  point.regrasps = r.integer(r.member(value, "regrasps", path), path + ".regrasps");
  if (value.contains("transfers_imposed")) {
    point.transfers_imposed = r.integer(value["transfers_imposed"], path + ".transfers_imposed");
  }
  return point;
}

// The trace lists improvements of the best plan in the order they were found.
void check_trace_order(const Reader& r, const TracePoint& earlier, const TracePoint& later,
                       const std::string& path) {
  if (later.seconds < earlier.seconds)
    r.reject(path + ".t", "an improvement is dated before the one listed above it");
  if (later.regrasps >= earlier.regrasps)
    r.reject(path + ".regrasps", "an improvement has no fewer regrasps than the one above it");
}

void read_outcome(const Reader& r, const json& document, PlanDocument& plan) {
  plan.regrasps = r.integer(r.member(document, "regrasps", "$"), "$.regrasps");
  plan.transfers = r.integer(r.member(document, "transfers", "$"), "$.transfers");
  plan.potential_transfers =
      r.integer(r.member(document, "potential_transfers", "$"), "$.potential_transfers");
  plan.optimal = r.boolean(r.member(document, "optimal", "$"), "$.optimal");
  if (document.contains("regrasp_cost")) {
    plan.regrasp_cost = r.number(document["regrasp_cost"], "$.regrasp_cost");
    if (*plan.regrasp_cost < 0) r.reject("$.regrasp_cost", "a cost cannot be negative");
  }
  if (document.contains("lower_bound")) {
    plan.lower_bound = r.number(document["lower_bound"], "$.lower_bound");
    if (*plan.lower_bound < 0) r.reject("$.lower_bound", "a cost cannot be negative");
  }
  plan.stopped_by = r.text(r.member(document, "stopped_by", "$"), "$.stopped_by");
  static const std::set<std::string> kStopReasons{"completed",    "time_limit", "interrupt",
                                                  "regrasp_cost", "target",     "budget"};
  if (!kStopReasons.contains(plan.stopped_by)) {
    r.reject("$.stopped_by", "unknown reason \"" + plan.stopped_by + "\"");
  }
  if (document.contains("seconds")) plan.seconds = r.non_negative(document["seconds"], "$.seconds");
  const json& trace = r.array(r.member(document, "trace", "$"), "$.trace");
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const std::string path = "$.trace[" + std::to_string(i) + "]";
    plan.trace.push_back(read_trace_point(r, trace[i], path));
    if (i > 0) check_trace_order(r, plan.trace[i - 1], plan.trace[i], path);
  }
  if (!plan.trace.empty() && plan.trace.back().regrasps != plan.regrasps) {
    r.reject("$.regrasps", std::to_string(plan.regrasps) + " regrasps, but the last improvement " +
                               "of the trace ($.trace[" + std::to_string(plan.trace.size() - 1) +
                               "]) has " + std::to_string(plan.trace.back().regrasps) +
                               ": the trace ends with the plan it led to");
  }
}

// Builds the document as nlohmann's own DOM parser does, keeping the JSON path of the value being
// parsed, so that a number the parser refuses (1e999 overflows a double) and a key given twice in
// one object (the parser would keep the last) are reported where they are.
class PathTrackingParser : public nlohmann::detail::json_sax_dom_parser<json> {
  using Base = nlohmann::detail::json_sax_dom_parser<json>;

 public:
  explicit PathTrackingParser(json& result) : Base(result, false) {}

  bool null() { return begin_value() && Base::null(); }
  bool boolean(bool value) { return begin_value() && Base::boolean(value); }
  bool number_integer(json::number_integer_t value) {
    return begin_value() && Base::number_integer(value);
  }
  bool number_unsigned(json::number_unsigned_t value) {
    return begin_value() && Base::number_unsigned(value);
  }
  bool number_float(json::number_float_t value, const std::string& text) {
    return begin_value() && Base::number_float(value, text);
  }
  bool string(std::string& value) { return begin_value() && Base::string(value); }
  bool binary(json::binary_t& value) { return begin_value() && Base::binary(value); }
  bool start_object(std::size_t size) {
    if (!begin_value() || !Base::start_object(size)) return false;
    frames_.push_back({false, 0, "", {}});
    return true;
  }
  bool key(std::string& name) {
    Frame& frame = frames_.back();
    frame.key = name;
    if (!frame.keys.insert(name).second)
      return refuse(path(), "the field appears twice in one object");
    return Base::key(name);
  }
  bool end_object() {
    frames_.pop_back();
    return Base::end_object();
  }
  bool start_array(std::size_t size) {
    if (!begin_value() || !Base::start_array(size)) return false;
    frames_.push_back({true, 0, "", {}});
    return true;
  }
  bool end_array() {
    frames_.pop_back();
    return Base::end_array();
  }
  template <class Exception>
  bool parse_error(std::size_t /*position*/, const std::string& token, const Exception& error) {
    // 406: a number out of range, found before its value begins.
    if (error.id == 406)
      return refuse(path(true), "number " + token + " is out of range of a double");
    return refuse("", std::string("not valid JSON: ") + error.what());
  }

  // The path and message of the first refusal; the path is empty when the text is not JSON.
  [[nodiscard]] bool refused() const { return refused_; }
  [[nodiscard]] const std::string& refused_at() const { return refused_at_; }
  [[nodiscard]] const std::string& reason() const { return reason_; }

 private:
  struct Frame {
    bool array;
    std::size_t next_index;  // arrays: the index the next element takes
    std::string key;         // objects: the key of the value being read
    std::set<std::string> keys;
  };
  bool begin_value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().next_index;
    return true;
  }
  // The path of the value being read; with `pending`, of the one about to begin.
  [[nodiscard]] std::string path(bool pending = false) const {
    std::string text = "$";
    for (std::size_t f = 0; f < frames_.size(); ++f) {
      const Frame& frame = frames_[f];
      const bool last = f + 1 == frames_.size();
      const std::size_t index = pending && last ? frame.next_index : frame.next_index - 1;
      if (frame.array) {
        text.append("[").append(std::to_string(index)).append("]");
      } else {
        text.append(".").append(frame.key);
      }
    }
    return text;
  }
  bool refuse(std::string at, std::string reason) {
    if (!refused_) {
      refused_ = true;
      refused_at_ = std::move(at);
      reason_ = std::move(reason);
    }
    return false;
  }

  std::vector<Frame> frames_;
  bool refused_ = false;
  std::string refused_at_;
  std::string reason_;
};

json parse_json(const std::string& text, const std::string& name) {
  json document;
  PathTrackingParser parser(document);
  const bool parsed = json::sax_parse(text, &parser);
  if (parser.refused()) {
    if (parser.refused_at().empty()) throw InputError({name, 0, 0}, parser.reason());
    fail(name, parser.refused_at(), parser.reason());
  }
  if (!parsed) throw InputError({name, 0, 0}, "not valid JSON");
  return document;
}

}  // namespace

std::string to_json(const PlanDocument& plan) {
  ordered options = ordered::object();
  for (const auto& [key, value] : plan.options) options[key] = value;
  ordered document = {
      {"format", "tenon-plan"},
      {"version", plan.format_version},
      {"problem",
       {{"file", plan.problem_file}, {"name", plan.problem_name}, {"sha256", plan.problem_sha256}}},
      {"planner", {{"name", plan.planner}, {"seed", plan.seed}, {"options", options}}},
      {"operations", operations_json(plan.operations)},
      {"sequential_pairs", pairs_json(plan.pairs)},
      {"regrasps", plan.regrasps}};
  if (plan.regrasp_cost) document["regrasp_cost"] = *plan.regrasp_cost;
  document["transfers"] = plan.transfers;
  document["potential_transfers"] = plan.potential_transfers;
  document["optimal"] = plan.optimal;
  if (plan.lower_bound) document["lower_bound"] = *plan.lower_bound;
  document["stopped_by"] = plan.stopped_by;
  document["seconds"] = plan.seconds;
  document["trace"] = trace_json(plan.trace);
  return document.dump(2) + "\n";
}

PlanDocument parse_plan(const std::string& text, const std::string& name) {
  const json document = parse_json(text, name);
  const Reader r(name);
  PlanDocument plan;
  read_header(r, document, plan);
  read_operations(r, document, plan);
  read_pairs(r, document, plan);
  read_outcome(r, document, plan);
  // Last, so that a misspelt required key is reported as the key missing.
  r.only_fields(document, "$",
                {"format", "version", "problem", "planner", "operations", "sequential_pairs",
                 "regrasps", "regrasp_cost", "transfers", "potential_transfers", "optimal",
                 "lower_bound", "stopped_by", "seconds", "trace"});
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
