#include "tenon/viewer/scene_document.h"

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "tenon/core/error.h"
#include "tenon/plan/files.h"
#include "tenon/robot/robot_in_world.h"

namespace tenon::viewer {
namespace {

using Json = nlohmann::ordered_json;

// Colours of the assemblies, so that the inputs of an operation can be told apart. None is near
// the robots' orange or the grippers' dark grey (viewer.js), so that a held part never looks like
// part of its robot.
constexpr std::array<const char*, 10> kAssemblyPalette = {
    "#2f6fdf", "#2ca25f", "#8e44ad", "#d6336c", "#16a3b8",
    "#c0392b", "#7cb518", "#5c6bc0", "#00897b", "#b8860b"};

[[noreturn]] void refuse(const std::string& what) {
  throw Error("the plan does not fit the problem: " + what, ErrorKind::kInput);
}

// Every shape drawn, listed once: primitives refer to it by index.
class ShapeTable {
 public:
  int add(const geometry::Shape& shape) {
    if (const auto* mesh = std::get_if<std::shared_ptr<const geometry::TriangleMesh>>(&shape)) {
      const auto found = mesh_index_.find(mesh->get());
      if (found != mesh_index_.end()) return found->second;
      mesh_index_[mesh->get()] = static_cast<int>(shapes_.size());
    }
    shapes_.push_back(shape_json(shape));
    return static_cast<int>(shapes_.size()) - 1;
  }
  [[nodiscard]] const Json& json() const { return shapes_; }

 private:
  static Json shape_json(const geometry::Shape& shape) {
    if (const auto* box = std::get_if<geometry::Box>(&shape)) {
      return {{"type", "box"}, {"size", {box->size.x(), box->size.y(), box->size.z()}}};
    }
    if (const auto* cylinder = std::get_if<geometry::Cylinder>(&shape)) {
      return {{"type", "cylinder"}, {"radius", cylinder->radius}, {"length", cylinder->length}};
    }
    if (const auto* sphere = std::get_if<geometry::Sphere>(&shape)) {
      return {{"type", "sphere"}, {"radius", sphere->radius}};
    }
    const auto& mesh = *std::get<std::shared_ptr<const geometry::TriangleMesh>>(shape);
    Json vertices = Json::array(), triangles = Json::array();
    for (const Vec3& v : mesh.vertices) {
      for (int k = 0; k < 3; ++k) vertices.push_back(v[k]);
    }
    for (const Eigen::Vector3i& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) triangles.push_back(t[k]);
    }
    return {{"type", "mesh"}, {"vertices", vertices}, {"triangles", triangles}};
  }

  Json shapes_ = Json::array();
  std::map<const geometry::TriangleMesh*, int> mesh_index_;
};

// Primitives in their body's own frame: name, shape and the pose under `pose_key` (X_BS, X_PS).
Json local_primitives(const std::vector<geometry::Primitive>& primitives, ShapeTable& shapes,
                      const char* pose_key) {
  Json result = Json::array();
  for (const auto& primitive : primitives) {
    result.push_back({{"name", primitive.name},
                      {"shape", shapes.add(primitive.shape)},
                      {pose_key, pose_array(primitive.X_FS)}});
  }
  return result;
}

// World poses of a body's primitives, in the body's primitive order.
Json world_primitives(const geometry::CollisionBody& body, const Pose& X_WB) {
  Json result = Json::array();
  for (const auto& primitive : body.primitives())
    result.push_back(pose_array(X_WB * primitive.X_FS));
  return result;
}

const char* role_name(robot::BodyRole role) {
  switch (role) {
    case robot::BodyRole::kBase:
      return "base";
    case robot::BodyRole::kArm:
      return "arm";
    case robot::BodyRole::kPalm:
      return "palm";
    case robot::BodyRole::kFinger:
      return "finger";
  }
  return "arm";
}

Json robot_model_json(const scene::Problem& problem, ShapeTable& shapes) {
  Json bodies = Json::array();
  for (const auto& body : problem.team.model->bodies()) {
    bodies.push_back(
        {{"name", body.name},
         {"role", role_name(body.role)},
         {"primitives", local_primitives(body.geometry.primitives(), shapes, "X_BS")}});
  }
  return {{"name", problem.team.model_name}, {"count", problem.team.count}, {"bodies", bodies}};
}

Json parts_json(const scene::Problem& problem, ShapeTable& shapes) {
  Json parts = Json::array();
  for (const auto& part : problem.parts) {
    parts.push_back({{"name", part.name},
                     {"grasps", part.grasps.size()},
                     {"primitives", local_primitives(part.body.primitives(), shapes, "X_PS")}});
  }
  return parts;
}

Json obstacles_json(const scene::Problem& problem, ShapeTable& shapes) {
  Json obstacles = Json::array();
  for (const auto& obstacle : problem.obstacles) {
    Json primitives = Json::array();
    for (const auto& primitive : obstacle.body.primitives()) {
      primitives.push_back({{"name", primitive.name},
                            {"shape", shapes.add(primitive.shape)},
                            {"X_WS", pose_array(obstacle.X_WB * primitive.X_FS)}});
    }
    obstacles.push_back(
        {{"name", obstacle.name}, {"X_WB", pose_array(obstacle.X_WB)}, {"primitives", primitives}});
  }
  return obstacles;
}

Json optional_index(OperationId id) {
  return id.valid() ? Json(id.value()) : Json(nullptr);
}

bool is_pick(const scene::Operation& operation) {
  return operation.inputs.size() == 1 && operation.inputs[0].assembly == operation.output;
}

// The k-th input of every assembly operation gets the k-th colour: an assembly is the input of one
// assembly operation at most, and the inputs of each operation differ in colour.
std::vector<std::size_t> assembly_colours(const scene::Problem& problem) {
  std::vector<std::size_t> colour(problem.assemblies.size(), 0);
  for (const auto& operation : problem.operations) {
    if (is_pick(operation)) continue;
    for (std::size_t k = 0; k < operation.inputs.size(); ++k) {
      colour[operation.inputs[k].assembly.index()] = k % kAssemblyPalette.size();
    }
  }
  return colour;
}

Json assemblies_json(const scene::Problem& problem) {
  Json assemblies = Json::array();
  const auto colours = assembly_colours(problem);
  for (std::size_t a = 0; a < problem.assemblies.size(); ++a) {
    const auto& assembly = problem.assemblies[a];
    Json parts = Json::array();
    for (const auto& placement : assembly.parts) parts.push_back(placement.part.value());
    assemblies.push_back({{"name", assembly.name},
                          {"colour", kAssemblyPalette[colours[a]]},
                          {"parts", parts},
                          {"producer", optional_index(assembly.producer)},
                          {"consumer", optional_index(assembly.consumer)}});
  }
  return assemblies;
}

Json operation_parts_json(const scene::Problem& problem, OperationId id) {
  Json parts = Json::array();
  for (const auto& placed : scene::operation_parts(problem, id)) {
    parts.push_back(
        {{"part", placed.part.value()},
         {"input", placed.input.value()},
         {"X_WP", pose_array(placed.X_WP)},
         {"primitives", world_primitives(problem.part(placed.part).body, placed.X_WP)}});
  }
  return parts;
}

Json configuration_json(const robot::RobotConfiguration& q) {
  Json joints = Json::array();
  for (int j = 0; j < q.arm.size; ++j) joints.push_back(q.arm[j]);
  return {{"base", {{"x", q.base.x}, {"y", q.base.y}, {"yaw", q.base.yaw}}},
          {"joints", joints},
          {"gripper_opening", q.gripper_opening}};
}

Json placed_robot_json(const scene::Problem& problem, const robot::RobotConfiguration& q) {
  const PlacedRobot placed = place_robot(*problem.team.model, q, problem.floor_height);
  Json primitives = Json::array();
  for (const Pose& X_WS : placed.X_WS) primitives.push_back(pose_array(X_WS));
  Json robot = configuration_json(q);
  robot["X_WG"] = pose_array(placed.X_WG);
  robot["primitives"] = primitives;
  return robot;
}

Json robot_json(const scene::Problem& problem, const plan::PlannedInput& planned) {
  Json robot = {{"part", problem.find_part(planned.part)->value()},
                {"grasp_index", planned.grasp_index.value()}};
  robot.update(placed_robot_json(problem, planned.q));
  return robot;
}

Json ghosts_json(const scene::Problem& problem, const domain::Variable& variable,
                 std::size_t limit) {
  Json ghosts = Json::array();
  const std::size_t size = variable.values.size();
  const std::size_t count = std::min(limit, size);
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t index = k * size / count;  // spread over the whole domain
    const auto& value = variable.values[index];
    Json ghost = {
        {"value", index}, {"part", value.part.value()}, {"grasp_index", value.grasp.value()}};
    ghost.update(placed_robot_json(problem, value.q));
    ghosts.push_back(std::move(ghost));
  }
  return ghosts;
}

Json variable_json(const scene::Problem& problem, const domain::Variable& variable,
                   const SceneOptions& options) {
  Json result = {{"name", variable.name},
                 {"domain_size", variable.values.size()},
                 {"summary", variable.stats.summary()}};
  if (options.ghosts_per_variable > 0) {
    result["ghosts"] = ghosts_json(problem, variable, options.ghosts_per_variable);
  }
  return result;
}

Json operation_json(const scene::Problem& problem, OperationId id, const SceneSources& sources,
                    const SceneOptions& options) {
  const auto& operation = problem.operation(id);
  Json inputs = Json::array();
  for (std::size_t i = 0; i < operation.inputs.size(); ++i) {
    Json input = {{"assembly", operation.inputs[i].assembly.value()},
                  {"X_WI", pose_array(operation.X_WO * operation.inputs[i].X_OI)}};
    if (sources.domains) {
      const VariableId x = sources.domains->variable_of(id, InputIndex(i));
      input["variable"] = variable_json(problem, sources.domains->variable(x), options);
    }
    if (sources.plan)
      input["robot"] = robot_json(problem, sources.plan->operations[id.index()].inputs[i]);
    inputs.push_back(std::move(input));
  }
  return {{"name", operation.name},
          {"kind", is_pick(operation) ? "pick" : "assembly"},
          {"output", operation.output.value()},
          {"X_WO", pose_array(operation.X_WO)},
          {"parts", operation_parts_json(problem, id)},
          {"inputs", inputs}};
}

const plan::PlannedPair* find_planned_pair(const scene::Problem& problem,
                                           const plan::PlanDocument& plan,
                                           const scene::SequentialPair& pair) {
  const std::string& producer = problem.operation(pair.producer).name;
  const std::string& consumer = problem.operation(pair.consumer).name;
  for (const auto& planned : plan.pairs) {
    if (planned.producer == producer && planned.consumer == consumer) return &planned;
  }
  return nullptr;
}

// The producer input whose robot keeps its grasp, if the producer has one by that name.
std::optional<InputIndex> via_input_index(const scene::Problem& problem,
                                          const scene::Operation& producer,
                                          const std::string& via_input) {
  for (std::size_t i = 0; i < producer.inputs.size(); ++i) {
    if (problem.assembly(producer.inputs[i].assembly).name == via_input) return InputIndex(i);
  }
  return std::nullopt;
}

Json pairs_json(const scene::Problem& problem, const plan::PlanDocument* plan) {
  Json pairs = Json::array();
  for (const auto& pair : problem.sequential_pairs) {
    const auto& consumer = problem.operation(pair.consumer);
    Json entry = {{"producer", pair.producer.value()},
                  {"consumer", pair.consumer.value()},
                  {"consumer_input", pair.consumer_input.value()},
                  {"assembly", consumer.input(pair.consumer_input).assembly.value()}};
    if (plan) {
      const plan::PlannedPair& planned = *find_planned_pair(problem, *plan, pair);
      entry["kind"] = planned.transfer ? "transfer" : "regrasp";
      if (planned.transfer) {
        // check_pairs refused a plan whose transfer names no input of the producer.
        entry["via_input"] =
            via_input_index(problem, problem.operation(pair.producer), planned.via_input)->value();
      }
    }
    pairs.push_back(std::move(entry));
  }
  return pairs;
}

Json plan_json(const plan::PlanDocument& plan) {
  Json trace = Json::array();
  for (const auto& point : plan.trace) {
    trace.push_back({{"t", point.seconds},
                     {"regrasps", point.regrasps},
                     {"transfers_imposed", point.transfers_imposed}});
  }
  return {{"planner", plan.planner},
          {"seed", plan.seed},
          {"regrasps", plan.regrasps},
          {"transfers", plan.transfers},
          {"potential_transfers", plan.potential_transfers},
          {"optimal", plan.optimal},
          {"stopped_by", plan.stopped_by},
          {"seconds", plan.seconds},
          {"trace", trace}};
}

Json domains_json(const domain::Domains& domains, const SceneOptions& options) {
  return {{"complete", domains.complete},
          {"total_values", domains.total_values()},
          {"ghosts_per_variable", options.ghosts_per_variable}};
}

void check_identity(const scene::Problem& problem, const plan::PlanDocument& plan) {
  if (plan.problem_name != problem.name) {
    refuse("it was made for problem '" + plan.problem_name + "', not '" + problem.name +
           "'; view it with its own problem file");
  }
  if (plan.problem_sha256.empty() || problem.source_file.empty() ||
      !std::filesystem::exists(problem.source_file)) {
    return;
  }
  const std::string actual = plan::sha256_of_file(problem.source_file);
  if (actual != plan.problem_sha256) {
    refuse("the problem file has changed since the plan was made (sha256 " + actual +
           ", the plan records " + plan.problem_sha256 + "); plan again");
  }
}

void check_input(const scene::Problem& problem, const scene::Operation& operation, std::size_t i,
                 const plan::PlannedInput& planned) {
  const auto& assembly = problem.assembly(operation.inputs[i].assembly);
  const std::string where = "operation '" + operation.name + "', input " + std::to_string(i + 1);
  if (planned.assembly != assembly.name) {
    refuse(where + " is '" + assembly.name + "', the plan holds '" + planned.assembly + "'");
  }
  const auto part = problem.find_part(planned.part);
  bool in_assembly = false;
  for (const auto& placement : assembly.parts) in_assembly |= part && placement.part == *part;
  if (!in_assembly)
    refuse(where + ": part '" + planned.part + "' is not in '" + assembly.name + "'");
  const auto grasps = problem.part(*part).grasps.size();
  if (!planned.grasp_index.valid() || planned.grasp_index.index() >= grasps) {
    refuse(where + ": part '" + planned.part + "' has no grasp " +
           std::to_string(planned.grasp_index.value()));
  }
  if (planned.q.arm.size != problem.team.model->num_arm_joints()) {
    refuse(where + ": " + std::to_string(planned.q.arm.size) + " joint values, the robot has " +
           std::to_string(problem.team.model->num_arm_joints()));
  }
}

void check_operations(const scene::Problem& problem, const plan::PlanDocument& plan) {
  if (plan.operations.size() != problem.operations.size()) {
    refuse("the plan has " + std::to_string(plan.operations.size()) + " operations, the problem " +
           std::to_string(problem.operations.size()));
  }
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    const auto& operation = problem.operations[o];
    const auto& planned = plan.operations[o];
    if (planned.name != operation.name) {
      refuse("operation " + std::to_string(o + 1) + " is '" + operation.name +
             "', the plan's is '" + planned.name + "'");
    }
    if (planned.inputs.size() != operation.inputs.size()) {
      refuse("operation '" + operation.name + "' has " + std::to_string(operation.inputs.size()) +
             " inputs, the plan " + std::to_string(planned.inputs.size()));
    }
    for (std::size_t i = 0; i < operation.inputs.size(); ++i) {
      check_input(problem, operation, i, planned.inputs[i]);
    }
  }
}

void check_pairs(const scene::Problem& problem, const plan::PlanDocument& plan) {
  for (const auto& pair : problem.sequential_pairs) {
    const auto& producer = problem.operation(pair.producer);
    const std::string names =
        "'" + producer.name + "' -> '" + problem.operation(pair.consumer).name + "'";
    const plan::PlannedPair* planned = find_planned_pair(problem, plan, pair);
    if (!planned) refuse("the sequential pair " + names + " is missing");
    if (planned->transfer && !via_input_index(problem, producer, planned->via_input)) {
      refuse("the transfer " + names + " is via '" + planned->via_input +
             "', which is not an input of '" + producer.name + "'");
    }
  }
}

}  // namespace

Json pose_array(const Pose& X) {
  const Quat q(X.linear());
  const Vec3 p = X.translation();
  return {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
}

Pose pose_from_array(const Json& array) {
  const Quat q(array.at(3).get<double>(), array.at(4).get<double>(), array.at(5).get<double>(),
               array.at(6).get<double>());
  return make_pose(
      Vec3(array.at(0).get<double>(), array.at(1).get<double>(), array.at(2).get<double>()),
      q.normalized());
}

PlacedRobot place_robot(const robot::RobotModel& model, const robot::RobotConfiguration& q,
                        double floor_height) {
  const auto in_world = robot::RobotInWorld::on_floor(model, floor_height);
  std::vector<Pose> X_WB;
  in_world.body_poses(q, X_WB);
  PlacedRobot placed;
  placed.X_WG = in_world.gripper_pose(q);
  const auto bodies = model.bodies();
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    for (const auto& primitive : bodies[b].geometry.primitives()) {
      placed.X_WS.push_back(X_WB[b] * primitive.X_FS);
    }
  }
  return placed;
}

void check_plan_fits(const scene::Problem& problem, const plan::PlanDocument& plan) {
  check_identity(problem, plan);
  check_operations(problem, plan);
  check_pairs(problem, plan);
}

Json scene_document(const scene::Problem& problem, const SceneSources& sources,
                    const SceneOptions& options) {
  if (sources.plan) check_plan_fits(problem, *sources.plan);
  if (sources.domains && sources.domains->of_operation.size() != problem.operations.size()) {
    throw Error("scene_document: the domains were built for another problem");
  }
  ShapeTable shapes;
  Json document = {{"format", "tenon-scene"},
                   {"version", 1},
                   {"problem", {{"name", problem.name}, {"file", problem.source_file}}},
                   {"floor", {{"height", problem.floor_height}}}};
  document["robot_model"] = robot_model_json(problem, shapes);
  document["parts"] = parts_json(problem, shapes);
  document["assemblies"] = assemblies_json(problem);
  document["obstacles"] = obstacles_json(problem, shapes);
  Json operations = Json::array();
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    operations.push_back(operation_json(problem, OperationId(o), sources, options));
  }
  document["operations"] = std::move(operations);
  document["sequential_pairs"] = pairs_json(problem, sources.plan);
  document["plan"] = sources.plan ? plan_json(*sources.plan) : Json(nullptr);
  document["domains"] = sources.domains ? domains_json(*sources.domains, options) : Json(nullptr);
  document["shapes"] = shapes.json();
  return document;
}

}  // namespace tenon::viewer
