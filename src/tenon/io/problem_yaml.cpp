#include "tenon/io/problem_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "tenon/geometry/mesh.h"
#include "tenon/robot/youbot.h"
#include "tenon/scene/grasps.h"

namespace tenon::io {
namespace {

namespace fs = std::filesystem;

constexpr int kFormatVersion = 1;
constexpr double kUnitQuaternionTolerance = 1e-6;
constexpr const char* kKnownRobotModels = "youbot";

std::string in_quotes(const std::string& name) { return "'" + name + "'"; }

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string join(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : ", ") + item;
  return text.empty() ? "(none)" : text;
}

// What a YAML node holds, for "expected ...; got ..." messages.
std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Null: return "nothing";
    default: return "an undefined value";
  }
}

// Where the input is, and how to complain about it.
class Source {
 public:
  Source(std::string file, fs::path base_dir) : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] SourceLocation where(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();  // 0-based; -1 when unknown
    return {file_, mark.line + 1, mark.column + 1};
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const {
    throw InputError(where(node), message);
  }
  [[nodiscard]] fs::path resolve(const std::string& path) const {
    const fs::path given(path);
    return given.is_absolute() ? given : base_dir_ / given;
  }

 private:
  std::string file_;
  fs::path base_dir_;
};

// A YAML map whose keys were checked against the allowed ones.
class MapView {
 public:
  MapView(const Source& source, const YAML::Node& node, std::string what,
          std::initializer_list<const char*> allowed)
      : source_(source), node_(node), what_(std::move(what)) {
    if (!node.IsMap()) source.fail(node, "expected a map for " + what_ + ", got " + describe(node));
    std::vector<std::string> allowed_names(allowed.begin(), allowed.end());
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) {
        source.fail(key, "expected a key name in " + what_ + ", got " + describe(key));
      }
      const std::string& name = key.Scalar();
      if (std::find(allowed_names.begin(), allowed_names.end(), name) == allowed_names.end()) {
        source.fail(key, "unknown key " + in_quotes(name) + " in " + what_ +
                             "; allowed keys: " + join(allowed_names));
      }
      if (fields_.count(name) != 0) {
        source.fail(key, "duplicate key " + in_quotes(name) + " in " + what_);
      }
      fields_.emplace(name, it->second);
    }
  }

  [[nodiscard]] std::optional<YAML::Node> get(const std::string& key) const {
    const auto found = fields_.find(key);
    if (found == fields_.end()) return std::nullopt;
    return found->second;
  }
  [[nodiscard]] YAML::Node require(const std::string& key) const {
    const auto found = fields_.find(key);
    if (found == fields_.end()) {
      source_.fail(node_, "missing required field " + in_quotes(key) + " in " + what_);
    }
    return found->second;
  }
  [[nodiscard]] bool has(const std::string& key) const { return fields_.count(key) != 0; }
  [[nodiscard]] const YAML::Node& node() const { return node_; }
  [[nodiscard]] const std::string& what() const { return what_; }

 private:
  const Source& source_;
  YAML::Node node_;
  std::string what_;
  std::map<std::string, YAML::Node> fields_;
};

// Quoted YAML scalars are text, even when they spell a number.
bool is_plain_scalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() != "!"; }

double read_number(const Source& source, const YAML::Node& node, const std::string& what) {
  double value = 0.0;
  if (!is_plain_scalar(node) || !YAML::convert<double>::decode(node, value) ||
      !std::isfinite(value)) {
    source.fail(node, "expected a number for " + what + ", got " + describe(node));
  }
  return value;
}

double read_positive(const Source& source, const YAML::Node& node, const std::string& what) {
  const double value = read_number(source, node, what);
  if (!(value > 0.0)) {
    source.fail(node, what + " must be positive, got " + number_text(value));
  }
  return value;
}

int read_positive_integer(const Source& source, const YAML::Node& node, const std::string& what) {
  long long value = 0;
  if (!is_plain_scalar(node) || !YAML::convert<long long>::decode(node, value)) {
    source.fail(node, "expected a whole number for " + what + ", got " + describe(node));
  }
  if (value <= 0 || value > 1000000) {
    source.fail(node, what + " must be a positive whole number, got " + std::to_string(value));
  }
  return static_cast<int>(value);
}

bool read_bool(const Source& source, const YAML::Node& node, const std::string& what) {
  bool value = false;
  if (!is_plain_scalar(node) || !YAML::convert<bool>::decode(node, value)) {
    source.fail(node, "expected true or false for " + what + ", got " + describe(node));
  }
  return value;
}

std::string read_text(const Source& source, const YAML::Node& node, const std::string& what) {
  if (!node.IsScalar() || node.Scalar().empty()) {
    source.fail(node, "expected a non-empty text for " + what + ", got " + describe(node));
  }
  return node.Scalar();
}

Vec3 read_vec3(const Source& source, const YAML::Node& node, const std::string& what) {
  if (!node.IsSequence() || node.size() != 3) {
    source.fail(node, "expected a list of 3 numbers for " + what + ", got " + describe(node) +
                          (node.IsSequence() ? " of " + std::to_string(node.size()) : ""));
  }
  return {read_number(source, node[0], what + "[0]"), read_number(source, node[1], what + "[1]"),
          read_number(source, node[2], what + "[2]")};
}

const YAML::Node& require_list(const Source& source, const YAML::Node& node,
                               const std::string& what) {
  if (!node.IsSequence()) {
    source.fail(node, "expected a list for " + what + ", got " + describe(node));
  }
  return node;
}

const YAML::Node& require_nonempty_list(const Source& source, const YAML::Node& node,
                                        const std::string& what) {
  require_list(source, node, what);
  if (node.size() == 0) source.fail(node, what + " must list at least one entry");
  return node;
}

// xyz (m) plus at most one of rpy (rad), rpy_deg (degrees), quaternion [w, x, y, z].
Pose read_pose(const Source& source, const YAML::Node& node, const std::string& what) {
  const MapView map(source, node, what, {"xyz", "rpy", "rpy_deg", "quaternion"});
  Vec3 xyz = Vec3::Zero();
  if (auto value = map.get("xyz")) xyz = read_vec3(source, *value, "xyz of " + what);

  int rotations = 0;
  for (const char* key : {"rpy", "rpy_deg", "quaternion"}) rotations += map.has(key) ? 1 : 0;
  if (rotations > 1) {
    source.fail(node, what + " gives more than one rotation; use only one of rpy (rad), rpy_deg "
                             "(degrees) or quaternion [w, x, y, z]");
  }
  Mat3 rotation = Mat3::Identity();
  if (auto value = map.get("rpy")) {
    const Vec3 rpy = read_vec3(source, *value, "rpy of " + what);
    rotation = rot_rpy(rpy[0], rpy[1], rpy[2]);
  } else if (auto value = map.get("rpy_deg")) {
    const Vec3 rpy = read_vec3(source, *value, "rpy_deg of " + what) * (kPi / 180.0);
    rotation = rot_rpy(rpy[0], rpy[1], rpy[2]);
  } else if (auto value = map.get("quaternion")) {
    const std::string field = "quaternion of " + what;
    if (!value->IsSequence() || value->size() != 4) {
      source.fail(*value, "expected a list of 4 numbers [w, x, y, z] for " + field + ", got " +
                              describe(*value));
    }
    const Quat q(read_number(source, (*value)[0], field + "[0]"),
                 read_number(source, (*value)[1], field + "[1]"),
                 read_number(source, (*value)[2], field + "[2]"),
                 read_number(source, (*value)[3], field + "[3]"));
    if (std::abs(q.norm() - 1.0) > kUnitQuaternionTolerance) {
      source.fail(*value, field + " has norm " + number_text(q.norm()) +
                              "; expected a unit quaternion [w, x, y, z] (norm 1 within 1e-6)");
    }
    rotation = q.normalized().toRotationMatrix();
  }
  return make_pose(xyz, rotation);
}

Pose read_optional_pose(const Source& source, const MapView& map, const std::string& what) {
  if (auto value = map.get("pose")) return read_pose(source, *value, what);
  return Pose::Identity();
}

geometry::Primitive read_primitive(const Source& source, const YAML::Node& node,
                                   const std::string& what) {
  const MapView map(source, node, what, {"box", "cylinder", "mesh", "pose", "name"});
  int kinds = 0;
  for (const char* key : {"box", "cylinder", "mesh"}) kinds += map.has(key) ? 1 : 0;
  if (kinds != 1) {
    source.fail(node, what + " must have exactly one of box, cylinder or mesh, got " +
                          std::to_string(kinds));
  }
  geometry::Primitive primitive;
  primitive.X_FS = read_optional_pose(source, map, "pose of " + what);
  if (auto name = map.get("name")) primitive.name = read_text(source, *name, "name of " + what);

  if (auto box = map.get("box")) {
    const Vec3 size = read_vec3(source, *box, "box size of " + what);
    if ((size.array() <= 0.0).any()) {
      source.fail(*box, "box size of " + what + " must be positive along x, y and z, got [" +
                            number_text(size.x()) + ", " + number_text(size.y()) + ", " +
                            number_text(size.z()) + "] (m)");
    }
    primitive.shape = geometry::Box{size};
  } else if (auto cylinder = map.get("cylinder")) {
    const MapView fields(source, *cylinder, "cylinder of " + what, {"radius", "length"});
    primitive.shape = geometry::Cylinder{
        .radius = read_positive(source, fields.require("radius"), "cylinder radius of " + what),
        .length = read_positive(source, fields.require("length"), "cylinder length of " + what)};
  } else {
    const YAML::Node mesh_node = *map.get("mesh");
    const MapView fields(source, mesh_node, "mesh of " + what, {"file", "scale"});
    const YAML::Node file_node = fields.require("file");
    const std::string file = read_text(source, file_node, "mesh file of " + what);
    double scale = 1.0;
    if (auto value = fields.get("scale")) {
      scale = read_positive(source, *value, "mesh scale of " + what);
    }
    const fs::path path = source.resolve(file);
    std::error_code error;
    if (!fs::is_regular_file(path, error)) {
      source.fail(file_node, "mesh file " + in_quotes(file) + " of " + what + " not found (looked for " +
                                 path.string() + "); mesh paths are relative to the problem file");
    }
    try {
      primitive.shape = geometry::load_mesh(path.string(), scale);
    } catch (const Error& e) {
      source.fail(file_node, std::string(e.what()) + " (mesh of " + what + ")");
    }
  }
  return primitive;
}

std::vector<geometry::Primitive> read_shapes(const Source& source, const YAML::Node& node,
                                             const std::string& owner) {
  require_nonempty_list(source, node, "shapes of " + owner);
  std::vector<geometry::Primitive> primitives;
  for (std::size_t index = 0; index < node.size(); ++index) {
    primitives.push_back(read_primitive(
        source, node[index], "shape " + std::to_string(index + 1) + " of " + owner));
  }
  return primitives;
}

// Names must be unique within their kind; the first definition is cited in the message.
class NameRegistry {
 public:
  NameRegistry(const Source& source, std::string kind) : source_(source), kind_(std::move(kind)) {}
  void add(const std::string& name, const YAML::Node& node, const std::string& defined_as = "") {
    const auto [found, inserted] = first_.emplace(name, std::make_pair(source_.where(node), defined_as));
    if (!inserted) {
      const std::string earlier = found->second.second.empty() ? "" : " as " + found->second.second;
      source_.fail(node, "duplicate " + kind_ + " name " + in_quotes(name) + ": already defined" +
                             earlier + " at " + found->second.first.str() + "; names must be unique");
    }
  }

 private:
  const Source& source_;
  std::string kind_;
  std::map<std::string, std::pair<SourceLocation, std::string>> first_;
};

struct ParsedPart {
  scene::Part part;
  YAML::Node node;
  std::vector<std::pair<Pose, YAML::Node>> explicit_grasps;  // X_PG and where it was given
};

struct ParsedInput {
  std::string assembly;
  YAML::Node assembly_node;
  Pose X_OI = Pose::Identity();
};

struct ParsedOperation {
  std::string name;
  YAML::Node node;
  std::optional<std::string> pick;  // the part, for a pick operation
  YAML::Node pick_node;
  std::string output;  // the new assembly, for an assembly operation
  YAML::Node output_node;
  Pose X_WO = Pose::Identity();
  std::vector<ParsedInput> inputs;
  std::vector<std::size_t> needs;  // file indices of operations producing its inputs
};

class ProblemLoader {
 public:
  explicit ProblemLoader(const Source& source) : source_(source) {}

  scene::Problem load(const std::string& text) {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw InputError({source_.file(), e.mark.line + 1, e.mark.column + 1},
                       "YAML syntax error: " + e.msg);
    }
    if (root.IsNull()) {
      source_.fail(root, "the problem file is empty; it must be a map starting with 'tenon: " +
                             std::to_string(kFormatVersion) + "'");
    }
    try {
      return load_root(root);
    } catch (const YAML::Exception& e) {
      // Anything yaml-cpp still objects to is malformed input at its mark.
      throw InputError({source_.file(), e.mark.line + 1, e.mark.column + 1}, e.msg);
    }
  }

 private:
  scene::Problem load_root(const YAML::Node& root) {
    const MapView top(source_, root, "the problem file",
                      {"tenon", "name", "robots", "floor", "discretization", "parts", "obstacles",
                       "operations"});
    const YAML::Node version = top.require("tenon");
    if (read_positive_integer(source_, version, "format version 'tenon'") != kFormatVersion) {
      source_.fail(version, "unsupported format version " + version.Scalar() +
                                "; this build reads 'tenon: " + std::to_string(kFormatVersion) + "'");
    }

    scene::Problem problem;
    problem.source_file = source_.file();
    problem.name = fs::path(source_.file()).stem().string();
    if (auto name = top.get("name")) problem.name = read_text(source_, *name, "problem name");

    read_robots(top.require("robots"), problem);
    if (auto floor = top.get("floor")) {
      const MapView map(source_, *floor, "floor", {"height"});
      if (auto height = map.get("height")) {
        problem.floor_height = read_number(source_, *height, "floor height");
      }
    }
    if (auto discretization = top.get("discretization")) {
      read_discretization(*discretization, problem.discretization);
    }

    std::vector<ParsedPart> parts = read_parts(top.require("parts"));
    if (auto obstacles = top.get("obstacles"); obstacles && !obstacles->IsNull()) {
      problem.obstacles = read_obstacles(*obstacles);
    }
    std::vector<ParsedOperation> operations =
        read_operations(top.require("operations"), parts, problem.team.count);
    const std::vector<std::size_t> order = operation_order(operations);

    for (ParsedPart& parsed : parts) problem.parts.push_back(std::move(parsed.part));
    build_assemblies_and_operations(operations, order, problem);
    attach_grasps(parts, problem);
    return problem;
  }

  void read_robots(const YAML::Node& node, scene::Problem& problem) const {
    const MapView map(source_, node, "robots",
                      {"model", "count", "max_gripper_opening", "hardware_joint_limits",
                       "collision_padding"});
    std::string model = "youbot";
    YAML::Node model_node = node;
    if (auto value = map.get("model")) {
      model_node = *value;
      model = read_text(source_, model_node, "robot model");
    }
    if (model != "youbot") {
      source_.fail(model_node, "unknown robot model " + in_quotes(model) + "; known models: " +
                                   kKnownRobotModels);
    }
    problem.team.count = read_positive_integer(source_, map.require("count"), "robot count");

    robot::YouBotOptions options;
    if (auto value = map.get("max_gripper_opening")) {
      options.max_gripper_opening = read_positive(source_, *value, "max_gripper_opening (m)");
    }
    if (auto value = map.get("hardware_joint_limits")) {
      options.hardware_joint_limits = read_bool(source_, *value, "hardware_joint_limits");
    }
    if (auto value = map.get("collision_padding")) {
      options.collision_padding = read_number(source_, *value, "collision_padding (m)");
      if (options.collision_padding < 0.0) {
        source_.fail(*value, "collision_padding must be zero or positive, got " +
                                 number_text(options.collision_padding));
      }
    }
    problem.team.model = robot::make_youbot(options);
    problem.team.model_name = model;
  }

  void read_discretization(const YAML::Node& node, scene::Discretization& discretization) const {
    const MapView map(source_, node, "discretization",
                      {"base_distance_step", "base_yaw_step", "base_yaw_step_deg", "grasp_step"});
    if (auto value = map.get("base_distance_step")) {
      discretization.base_distance_step = read_positive(source_, *value, "base_distance_step (m)");
    }
    if (map.has("base_yaw_step") && map.has("base_yaw_step_deg")) {
      source_.fail(node, "discretization gives both base_yaw_step (rad) and base_yaw_step_deg; "
                         "use only one");
    }
    if (auto value = map.get("base_yaw_step")) {
      discretization.base_yaw_step = read_positive(source_, *value, "base_yaw_step (rad)");
    }
    if (auto value = map.get("base_yaw_step_deg")) {
      discretization.base_yaw_step =
          read_positive(source_, *value, "base_yaw_step_deg (degrees)") * kPi / 180.0;
    }
    if (auto value = map.get("grasp_step")) {
      discretization.grasp_step = read_positive(source_, *value, "grasp_step (m)");
    }
  }

  std::vector<ParsedPart> read_parts(const YAML::Node& node) const {
    require_nonempty_list(source_, node, "parts");
    NameRegistry names(source_, "part");
    std::vector<ParsedPart> parts;
    for (std::size_t index = 0; index < node.size(); ++index) {
      const YAML::Node entry = node[index];
      const MapView map(source_, entry, "part " + std::to_string(index + 1),
                        {"name", "shapes", "grasps"});
      ParsedPart parsed;
      parsed.node = entry;
      scene::Part& part = parsed.part;
      const YAML::Node name_node = map.require("name");
      part.name = read_text(source_, name_node, "part name");
      names.add(part.name, name_node);
      const std::string what = "part " + in_quotes(part.name);
      part.where = source_.where(entry);
      part.shape.primitives = read_shapes(source_, map.require("shapes"), what);
      part.body = geometry::CollisionBody(part.name, part.shape.primitives);

      if (auto grasps = map.get("grasps")) {
        if (grasps->IsScalar()) {
          if (grasps->Scalar() != "generated") {
            source_.fail(*grasps, "grasps of " + what + " must be 'generated' or a list of "
                                  "explicit grasps [{pose: ...}], got " + describe(*grasps));
          }
        } else {
          require_nonempty_list(source_, *grasps, "grasps of " + what);
          for (std::size_t g = 0; g < grasps->size(); ++g) {
            const YAML::Node grasp = (*grasps)[g];
            const std::string grasp_what = "grasp " + std::to_string(g + 1) + " of " + what;
            const MapView grasp_map(source_, grasp, grasp_what, {"pose"});
            parsed.explicit_grasps.emplace_back(
                read_pose(source_, grasp_map.require("pose"), "pose of " + grasp_what), grasp);
          }
        }
      }
      parts.push_back(std::move(parsed));
    }
    return parts;
  }

  std::vector<scene::Obstacle> read_obstacles(const YAML::Node& node) const {
    require_list(source_, node, "obstacles");
    NameRegistry names(source_, "obstacle");
    std::vector<scene::Obstacle> obstacles;
    for (std::size_t index = 0; index < node.size(); ++index) {
      const YAML::Node entry = node[index];
      const MapView map(source_, entry, "obstacle " + std::to_string(index + 1),
                        {"name", "shapes", "pose"});
      scene::Obstacle obstacle;
      const YAML::Node name_node = map.require("name");
      obstacle.name = read_text(source_, name_node, "obstacle name");
      names.add(obstacle.name, name_node);
      const std::string what = "obstacle " + in_quotes(obstacle.name);
      obstacle.body = geometry::CollisionBody(obstacle.name,
                                              read_shapes(source_, map.require("shapes"), what));
      obstacle.X_WB = read_optional_pose(source_, map, "pose of " + what);
      obstacle.where = source_.where(entry);
      obstacles.push_back(std::move(obstacle));
    }
    return obstacles;
  }

  std::vector<ParsedOperation> read_operations(const YAML::Node& node,
                                               const std::vector<ParsedPart>& parts,
                                               int robot_count) const {
    require_nonempty_list(source_, node, "operations");
    NameRegistry operation_names(source_, "operation");
    NameRegistry assembly_names(source_, "assembly");
    std::map<std::string, std::size_t> part_index;
    for (std::size_t p = 0; p < parts.size(); ++p) {
      part_index.emplace(parts[p].part.name, p);
      assembly_names.add(parts[p].part.name, parts[p].node, "part " + in_quotes(parts[p].part.name));
    }

    std::vector<ParsedOperation> operations;
    std::map<std::string, std::size_t> picked_by;    // part name -> operation
    std::map<std::string, std::size_t> produced_by;  // output name -> operation
    for (std::size_t index = 0; index < node.size(); ++index) {
      const YAML::Node entry = node[index];
      const MapView map(source_, entry, "operation " + std::to_string(index + 1),
                        {"name", "pick", "output", "inputs", "pose"});
      ParsedOperation op;
      op.node = entry;
      const YAML::Node name_node = map.require("name");
      op.name = read_text(source_, name_node, "operation name");
      operation_names.add(op.name, name_node);
      const std::string what = "operation " + in_quotes(op.name);
      op.X_WO = read_optional_pose(source_, map, "pose of " + what);

      if (auto pick = map.get("pick")) {
        if (map.has("inputs") || map.has("output")) {
          source_.fail(entry, what + " has 'pick' together with 'inputs'/'output'; a pick "
                                 "operation names one part, an assembly operation lists its "
                                 "inputs and its output");
        }
        op.pick = read_text(source_, *pick, "part picked by " + what);
        op.pick_node = *pick;
        if (part_index.count(*op.pick) == 0) {
          source_.fail(*pick, "unknown part " + in_quotes(*op.pick) + " picked by " + what +
                                  "; parts in this file: " + join(names_of(parts)));
        }
        const auto [earlier, inserted] = picked_by.emplace(*op.pick, index);
        if (!inserted) {
          source_.fail(*pick, "part " + in_quotes(*op.pick) + " is picked twice: already by operation " +
                                  in_quotes(operations[earlier->second].name) + " at " +
                                  source_.where(operations[earlier->second].node).str() +
                                  "; a part is grasped where it lies once");
        }
      } else {
        if (!map.has("inputs")) {
          source_.fail(entry, what + " has neither 'pick' (a part grasped where it lies) nor "
                                 "'inputs' (assemblies joined into 'output')");
        }
        op.output_node = map.require("output");
        op.output = read_text(source_, op.output_node, "output of " + what);
        assembly_names.add(op.output, op.output_node, "the output of " + what);
        produced_by.emplace(op.output, index);

        const YAML::Node inputs = map.get("inputs").value();
        require_nonempty_list(source_, inputs, "inputs of " + what);
        if (static_cast<int>(inputs.size()) > robot_count) {
          source_.fail(inputs, what + " has " + std::to_string(inputs.size()) +
                                   " inputs but the team has only " + std::to_string(robot_count) +
                                   " robots; every input needs a robot to hold it (raise "
                                   "robots.count or split the operation)");
        }
        for (std::size_t k = 0; k < inputs.size(); ++k) {
          const std::string input_what = "input " + std::to_string(k + 1) + " of " + what;
          const MapView input_map(source_, inputs[k], input_what, {"assembly", "pose"});
          ParsedInput input;
          input.assembly_node = input_map.require("assembly");
          input.assembly = read_text(source_, input.assembly_node, "assembly of " + input_what);
          input.X_OI = read_optional_pose(source_, input_map, "pose of " + input_what);
          op.inputs.push_back(std::move(input));
        }
      }
      operations.push_back(std::move(op));
    }

    // Every input names a known assembly, used by one operation only.
    std::map<std::string, std::size_t> used_by;
    for (std::size_t index = 0; index < operations.size(); ++index) {
      ParsedOperation& op = operations[index];
      for (std::size_t k = 0; k < op.inputs.size(); ++k) {
        const ParsedInput& input = op.inputs[k];
        const bool is_part = part_index.count(input.assembly) != 0;
        const bool is_output = produced_by.count(input.assembly) != 0;
        if (!is_part && !is_output) {
          std::vector<std::string> outputs;
          for (const ParsedOperation& other : operations) {
            if (!other.pick) outputs.push_back(other.output);
          }
          source_.fail(input.assembly_node,
                       "unknown assembly " + in_quotes(input.assembly) + " in input " +
                           std::to_string(k + 1) + " of operation " + in_quotes(op.name) +
                           "; an input is a part (" + join(names_of(parts)) +
                           ") or the output of an operation (" + join(outputs) + ")");
        }
        const auto [earlier, inserted] = used_by.emplace(input.assembly, index);
        if (!inserted) {
          const ParsedOperation& first = operations[earlier->second];
          source_.fail(input.assembly_node,
                       "assembly " + in_quotes(input.assembly) + " is an input of operation " +
                           in_quotes(op.name) + " but already an input of operation " +
                           in_quotes(first.name) + " at " + source_.where(first.node).str() +
                           "; an assembly can be used by one operation only (after that it is "
                           "part of that operation's output)");
        }
        if (is_output) {
          op.needs.push_back(produced_by.at(input.assembly));
        } else if (auto picker = picked_by.find(input.assembly); picker != picked_by.end()) {
          op.needs.push_back(picker->second);
        }
      }
    }
    return operations;
  }

  static std::vector<std::string> names_of(const std::vector<ParsedPart>& parts) {
    std::vector<std::string> names;
    for (const ParsedPart& part : parts) names.push_back(part.part.name);
    return names;
  }

  // Operations in an order where each comes after the operations producing its inputs; among
  // operations free to go, file order decides.
  std::vector<std::size_t> operation_order(const std::vector<ParsedOperation>& operations) const {
    const std::size_t n = operations.size();
    std::vector<int> waiting_on(n, 0);
    std::vector<std::vector<std::size_t>> needed_by(n);
    for (std::size_t index = 0; index < n; ++index) {
      for (const std::size_t producer : operations[index].needs) {
        ++waiting_on[index];
        needed_by[producer].push_back(index);
      }
    }
    std::set<std::size_t> ready;
    for (std::size_t index = 0; index < n; ++index) {
      if (waiting_on[index] == 0) ready.insert(index);
    }
    std::vector<std::size_t> order;
    std::vector<bool> placed(n, false);
    while (!ready.empty()) {
      const std::size_t next = *ready.begin();
      ready.erase(ready.begin());
      order.push_back(next);
      placed[next] = true;
      for (const std::size_t consumer : needed_by[next]) {
        if (--waiting_on[consumer] == 0) ready.insert(consumer);
      }
    }
    if (order.size() == n) return order;

    // Every operation left waits on another one left: walk back until an operation repeats.
    std::size_t current = 0;
    while (placed[current]) ++current;
    std::vector<std::size_t> walk;
    std::vector<int> position(n, -1);
    while (position[current] < 0) {
      position[current] = static_cast<int>(walk.size());
      walk.push_back(current);
      for (const std::size_t producer : operations[current].needs) {
        if (!placed[producer]) {
          current = producer;
          break;
        }
      }
    }
    std::string cycle;
    for (std::size_t step = static_cast<std::size_t>(position[current]); step < walk.size(); ++step) {
      cycle += in_quotes(operations[walk[step]].name) +
               (cycle.empty() ? " needs the output of " : ", which needs the output of ");
    }
    cycle += in_quotes(operations[current].name);
    source_.fail(operations[current].node,
                 "operations form a cycle: " + cycle +
                     "; every assembly must be produced before it is used");
  }

  void build_assemblies_and_operations(const std::vector<ParsedOperation>& parsed,
                                       const std::vector<std::size_t>& order,
                                       scene::Problem& problem) const {
    std::map<std::string, AssemblyId> assembly_by_name;
    for (std::size_t p = 0; p < problem.parts.size(); ++p) {
      const scene::Part& part = problem.parts[p];
      scene::Assembly assembly;
      assembly.name = part.name;
      assembly.parts.push_back({.part = PartId(p), .X_AP = Pose::Identity()});
      assembly.simple_part = PartId(p);
      assembly.where = part.where;
      assembly_by_name.emplace(part.name, AssemblyId(p));
      problem.assemblies.push_back(std::move(assembly));
    }

    for (const std::size_t file_index : order) {
      const ParsedOperation& source_op = parsed[file_index];
      const OperationId id(problem.operations.size());
      scene::Operation op;
      op.name = source_op.name;
      op.X_WO = source_op.X_WO;
      op.where = source_.where(source_op.node);
      if (source_op.pick) {
        const AssemblyId part_assembly = assembly_by_name.at(*source_op.pick);
        op.inputs.push_back({.assembly = part_assembly, .X_OI = Pose::Identity()});
        op.output = part_assembly;
        problem.assemblies[part_assembly.index()].producer = id;
      } else {
        scene::Assembly output;
        output.name = source_op.output;
        output.producer = id;
        output.where = source_.where(source_op.output_node);
        for (const ParsedInput& input : source_op.inputs) {
          const AssemblyId input_id = assembly_by_name.at(input.assembly);
          problem.assemblies[input_id.index()].consumer = id;
          op.inputs.push_back({.assembly = input_id, .X_OI = input.X_OI});
          for (const scene::PartPlacement& placement :
               problem.assemblies[input_id.index()].parts) {
            output.parts.push_back({.part = placement.part, .X_AP = input.X_OI * placement.X_AP});
          }
        }
        op.output = AssemblyId(problem.assemblies.size());
        assembly_by_name.emplace(output.name, op.output);
        problem.assemblies.push_back(std::move(output));
      }
      problem.operations.push_back(std::move(op));
    }

    for (std::size_t o = 0; o < problem.operations.size(); ++o) {
      const scene::Operation& op = problem.operations[o];
      const bool is_pick = op.inputs.size() == 1 && op.inputs[0].assembly == op.output;
      if (is_pick) continue;
      for (std::size_t k = 0; k < op.inputs.size(); ++k) {
        const OperationId producer = problem.assembly(op.inputs[k].assembly).producer;
        if (producer.valid()) {
          problem.sequential_pairs.push_back(
              {.producer = producer, .consumer = OperationId(o), .consumer_input = static_cast<int>(k)});
        }
      }
    }
  }

  void attach_grasps(const std::vector<ParsedPart>& parsed, scene::Problem& problem) const {
    const robot::GripperGeometry& gripper = problem.team.model->gripper();
    scene::GraspGenerationOptions options;
    options.step = problem.discretization.grasp_step;
    for (std::size_t p = 0; p < parsed.size(); ++p) {
      scene::Part& part = problem.parts[p];
      const std::string what = "part " + in_quotes(part.name);
      if (parsed[p].explicit_grasps.empty()) {
        part.grasps = scene::generate_grasps(part.shape, part.body, gripper, options);
        if (part.grasps.empty()) {
          source_.fail(parsed[p].node,
                       what + " has no grasps: no box or cylinder of it has two opposite faces at "
                              "most " + number_text(gripper.max_opening) +
                           " m apart (the gripper's opening) with room for the fingers; list "
                           "explicit grasps under 'grasps:' or change the shapes");
        }
        continue;
      }
      for (std::size_t g = 0; g < parsed[p].explicit_grasps.size(); ++g) {
        const auto& [X_PG, node] = parsed[p].explicit_grasps[g];
        const scene::GraspMeasurement measured =
            scene::measure_grasp(X_PG, part.body, gripper, options);
        if (!measured.problem.empty()) {
          source_.fail(node, "grasp " + std::to_string(g + 1) + " of " + what +
                                 " cannot be executed: " + measured.problem);
        }
        part.grasps.push_back({.X_PG = X_PG,
                               .width = measured.width,
                               .primitive = measured.primitive,
                               .explicit_grasp = true});
      }
    }
  }

  const Source& source_;
};

scene::Problem load_with_source(const std::string& text, const std::string& file) {
  const fs::path parent = fs::path(file).parent_path();
  const Source source(file, parent.empty() ? fs::path(".") : parent);
  return ProblemLoader(source).load(text);
}

}  // namespace

scene::Problem load_problem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code error;
  if (!in || fs::is_directory(path, error)) {
    throw InputError({path, 0, 0}, "cannot read the problem file " + in_quotes(path) +
                                       ": it does not exist or is not a readable file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return load_with_source(text.str(), path);
}

scene::Problem load_problem_from_string(const std::string& text, const std::string& name) {
  return load_with_source(text, name);
}

}  // namespace tenon::io
