#include "tenon/io/plan_file.h"

#include <openssl/evp.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "tenon/core/error.h"

namespace tenon::io {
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

}  // namespace

PlanDocument make_plan_document(const planners::GraspCsp& csp, const planners::PlannerResult& result,
                                const std::string& planner, std::uint64_t seed,
                                std::map<std::string, std::string> options) {
  if (!result.best) throw Error("no plan to write: the planner found none");
  const auto& problem = csp.problem();
  const auto& domains = csp.domains();
  const auto& best = *result.best;
  PlanDocument plan;
  plan.problem_file = problem.source_file;
  plan.problem_name = problem.name;
  if (!problem.source_file.empty() && std::filesystem::exists(problem.source_file)) {
    plan.problem_sha256 = sha256_of_file(problem.source_file);
  }
  plan.planner = planner;
  plan.seed = seed;
  plan.options = std::move(options);
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    PlannedOperation operation;
    operation.name = problem.operations[o].name;
    for (const VariableId x : domains.of_operation[o]) {
      const auto& variable = domains.variable(x);
      const auto& value = variable.values.at(best.value(x).index());
      const auto& part = problem.part(value.part);
      PlannedInput input;
      input.assembly = problem.assembly(variable.assembly).name;
      input.q = value.q;
      input.part = part.name;
      input.grasp_index = value.grasp.value();
      input.X_PG = part.grasps.at(value.grasp.index()).X_PG;
      operation.inputs.push_back(std::move(input));
    }
    plan.operations.push_back(std::move(operation));
  }
  const auto via = csp.transfers(best);
  for (std::size_t s = 0; s < csp.slots().size(); ++s) {
    const auto& slot = csp.slots()[s];
    const auto& consumer = problem.operation(slot.pair.consumer);
    PlannedPair pair;
    pair.producer = problem.operation(slot.pair.producer).name;
    pair.consumer = consumer.name;
    pair.assembly =
        problem.assembly(consumer.inputs.at(static_cast<std::size_t>(slot.pair.consumer_input)).assembly).name;
    pair.transfer = via[s] >= 0;
    if (pair.transfer) {
      const auto& producer = problem.operation(slot.pair.producer);
      const int input = slot.candidates[static_cast<std::size_t>(via[s])].producer_input;
      pair.via_input = problem.assembly(producer.inputs.at(static_cast<std::size_t>(input)).assembly).name;
    }
    plan.pairs.push_back(std::move(pair));
  }
  plan.transfers = result.transfers;
  plan.potential_transfers = result.potential_transfers;
  plan.regrasps = result.regrasps;
  plan.optimal = result.optimal;
  plan.stopped_by = std::string(to_string(result.stopped_by));
  plan.trace = result.trace;
  plan.seconds = result.seconds;
  return plan;
}

std::string to_json(const PlanDocument& plan) {
  ordered options = ordered::object();
  for (const auto& [key, value] : plan.options) options[key] = value;
  ordered operations = ordered::array();
  for (const auto& operation : plan.operations) {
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
  ordered pairs = ordered::array();
  for (const auto& pair : plan.pairs) {
    ordered entry = {{"producer", pair.producer},
                  {"consumer", pair.consumer},
                  {"assembly", pair.assembly},
                  {"kind", pair.transfer ? "transfer" : "regrasp"}};
    if (pair.transfer) entry["via_input"] = pair.via_input;
    pairs.push_back(entry);
  }
  ordered trace = ordered::array();
  for (const auto& point : plan.trace) {
    trace.push_back({{"t", point.seconds},
                     {"regrasps", point.regrasps},
                     {"transfers_imposed", point.transfers_imposed}});
  }
  const ordered document = {
      {"format", "tenon-plan"},
      {"version", plan.format_version},
      {"problem", {{"file", plan.problem_file}, {"name", plan.problem_name}, {"sha256", plan.problem_sha256}}},
      {"planner", {{"name", plan.planner}, {"seed", plan.seed}, {"options", options}}},
      {"operations", operations},
      {"sequential_pairs", pairs},
      {"regrasps", plan.regrasps},
      {"transfers", plan.transfers},
      {"potential_transfers", plan.potential_transfers},
      {"optimal", plan.optimal},
      {"stopped_by", plan.stopped_by},
      {"seconds", plan.seconds},
      {"trace", trace}};
  return document.dump(2) + "\n";
}

PlanDocument parse_plan(const std::string& text, const std::string& name) {
  json document;
  try {
    document = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError({name, 0, 0}, std::string("not valid JSON: ") + e.what());
  }
  const Reader r(name);
  PlanDocument plan;
  if (!document.is_object() || document.value("format", "") != "tenon-plan") {
    fail(name, "$", "not a tenon plan file (expected \"format\": \"tenon-plan\")");
  }
  plan.format_version = r.integer(r.member(document, "version", "$"), "$.version");
  if (plan.format_version != 1) fail(name, "$.version", "unsupported plan format version " + std::to_string(plan.format_version) + " (this tenon reads version 1)");
  const json& problem = r.member(document, "problem", "$");
  plan.problem_file = r.text(r.member(problem, "file", "$.problem"), "$.problem.file");
  plan.problem_name = r.text(r.member(problem, "name", "$.problem"), "$.problem.name");
  plan.problem_sha256 = r.text(r.member(problem, "sha256", "$.problem"), "$.problem.sha256");
  const json& planner = r.member(document, "planner", "$");
  plan.planner = r.text(r.member(planner, "name", "$.planner"), "$.planner.name");
  const json& seed = r.member(planner, "seed", "$.planner");
  if (!seed.is_number_unsigned() && !seed.is_number_integer()) fail(name, "$.planner.seed", "expected an integer");
  plan.seed = seed.get<std::uint64_t>();
  if (const auto options = planner.find("options"); options != planner.end()) {  // optional
    if (!options->is_object()) fail(name, "$.planner.options", "expected an object");
    for (const auto& [key, value] : options->items()) {
      plan.options[key] = r.text(value, "$.planner.options." + key);
    }
  }
  const json& operations = r.array(r.member(document, "operations", "$"), "$.operations");
  for (std::size_t o = 0; o < operations.size(); ++o) {
    const std::string path = "$.operations[" + std::to_string(o) + "]";
    PlannedOperation operation;
    operation.name = r.text(r.member(operations[o], "name", path), path + ".name");
    const json& inputs = r.array(r.member(operations[o], "inputs", path), path + ".inputs");
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const std::string ipath = path + ".inputs[" + std::to_string(i) + "]";
      PlannedInput input;
      input.assembly = r.text(r.member(inputs[i], "assembly", ipath), ipath + ".assembly");
      input.q = r.configuration(r.member(inputs[i], "configuration", ipath), ipath + ".configuration");
      const json& grasp = r.member(inputs[i], "grasp", ipath);
      input.part = r.text(r.member(grasp, "part", ipath + ".grasp"), ipath + ".grasp.part");
      input.grasp_index = r.integer(r.member(grasp, "index", ipath + ".grasp"), ipath + ".grasp.index");
      input.X_PG = r.pose(r.member(grasp, "X_PG", ipath + ".grasp"), ipath + ".grasp.X_PG");
      operation.inputs.push_back(std::move(input));
    }
    plan.operations.push_back(std::move(operation));
  }
  const json& pairs = r.array(r.member(document, "sequential_pairs", "$"), "$.sequential_pairs");
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const std::string path = "$.sequential_pairs[" + std::to_string(p) + "]";
    PlannedPair pair;
    pair.producer = r.text(r.member(pairs[p], "producer", path), path + ".producer");
    pair.consumer = r.text(r.member(pairs[p], "consumer", path), path + ".consumer");
    pair.assembly = r.text(r.member(pairs[p], "assembly", path), path + ".assembly");
    const std::string kind = r.text(r.member(pairs[p], "kind", path), path + ".kind");
    if (kind != "transfer" && kind != "regrasp") fail(name, path + ".kind", "expected \"transfer\" or \"regrasp\", found \"" + kind + "\"");
    pair.transfer = kind == "transfer";
    if (pair.transfer) pair.via_input = r.text(r.member(pairs[p], "via_input", path), path + ".via_input");
    plan.pairs.push_back(std::move(pair));
  }
  plan.regrasps = r.integer(r.member(document, "regrasps", "$"), "$.regrasps");
  plan.transfers = r.integer(r.member(document, "transfers", "$"), "$.transfers");
  plan.potential_transfers = r.integer(r.member(document, "potential_transfers", "$"), "$.potential_transfers");
  plan.optimal = r.boolean(r.member(document, "optimal", "$"), "$.optimal");
  plan.stopped_by = r.text(r.member(document, "stopped_by", "$"), "$.stopped_by");
  if (document.contains("seconds")) plan.seconds = r.number(document["seconds"], "$.seconds");
  const json& trace = r.array(r.member(document, "trace", "$"), "$.trace");
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const std::string path = "$.trace[" + std::to_string(i) + "]";
    planners::TracePoint point;
    point.seconds = r.number(r.member(trace[i], "t", path), path + ".t");
    point.regrasps = r.integer(r.member(trace[i], "regrasps", path), path + ".regrasps");
    if (trace[i].contains("transfers_imposed")) point.transfers_imposed = r.integer(trace[i]["transfers_imposed"], path + ".transfers_imposed");
    plan.trace.push_back(point);
  }
  return plan;
}

PlanDocument read_plan_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "cannot open the plan file: check the path");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_plan(text.str(), path);
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  const std::filesystem::path target(path);
  std::filesystem::path temporary = target;
  temporary += ".partial";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot write '" + temporary.string() + "': check that the folder exists and is writable");
    out << contents;
    out.flush();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw Error("writing '" + temporary.string() + "' failed");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, target, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw Error("cannot replace '" + path + "'");
  }
}

std::string sha256_of_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read '" + path + "' to hash it");
  EVP_MD_CTX* context = EVP_MD_CTX_new();
  EVP_DigestInit_ex(context, EVP_sha256(), nullptr);
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    EVP_DigestUpdate(context, buffer, static_cast<std::size_t>(in.gcount()));
  }
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_DigestFinal_ex(context, digest, &length);
  EVP_MD_CTX_free(context);
  std::ostringstream hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(digest[i]);
  }
  return hex.str();
}

}  // namespace tenon::io
