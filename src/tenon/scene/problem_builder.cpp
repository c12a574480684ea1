#include "tenon/scene/problem_builder.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <utility>

#include "tenon/core/math.h"
#include "tenon/core/text.h"
#include "tenon/scene/grasps.h"
#include "tenon/scene/scene_check.h"
#include "tenon/scene/work_estimate.h"

namespace tenon::scene {
namespace {

constexpr double kRigidTolerance = 1e-9;

bool known(const SourceLocation& where) {
  return !where.file.empty() || where.line > 0;
}

// A field's location when it was given, else its entity's.
const SourceLocation& at(const SourceLocation& field, const SourceLocation& entity) {
  return known(field) ? field : entity;
}

// " at file:line:column" for a known location; nothing for an entity made in code.
std::string at_text(const SourceLocation& where) {
  return known(where) ? " at " + where.str() : "";
}

[[noreturn]] void fail(const SourceLocation& where, const std::string& message) {
  throw InputError(where, message);
}

// Names must be unique within their kind; the first definition is cited in the message.
class NameTable {
 public:
  explicit NameTable(std::string kind) : kind_(std::move(kind)) {}
  void add(const std::string& name, const SourceLocation& where,
           const std::string& defined_as = "") {
    const auto [found, inserted] = first_.emplace(name, std::make_pair(where, defined_as));
    if (!inserted) {
      const auto& [earlier_where, earlier_as] = found->second;
      fail(where, "duplicate " + kind_ + " name " + in_quotes(name) + ": already defined" +
                      (earlier_as.empty() ? "" : " as " + earlier_as) + at_text(earlier_where) +
                      "; names must be unique");
    }
  }

 private:
  std::string kind_;
  std::map<std::string, std::pair<SourceLocation, std::string>> first_;
};

void check_pose(const Pose& pose, const std::string& what, const SourceLocation& where) {
  const Mat3 R = pose.linear();
  const bool rigid = pose.matrix().allFinite() &&
                     (R.transpose() * R - Mat3::Identity()).norm() <= kRigidTolerance &&
                     R.determinant() > 0.0;
  if (!rigid) fail(where, what + " is not a rigid transform (finite, with a proper rotation)");
}

void check_positive(double value, const std::string& what, const SourceLocation& where) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    fail(where, what + " must be positive, got " + number_text(value));
  }
}

void check_shape(const geometry::CompositeShape& shape, const MeshFiles& mesh_files,
                 const std::string& owner, const SourceLocation& where) {
  if (shape.primitives.empty()) fail(where, owner + " has no shapes");
  if (!mesh_files.empty() && mesh_files.size() != shape.primitives.size()) {
    fail(where, owner + " lists " + std::to_string(mesh_files.size()) + " mesh files for " +
                    std::to_string(shape.primitives.size()) +
                    " shapes; give one per shape or none");
  }
  for (std::size_t index = 0; index < shape.primitives.size(); ++index) {
    const geometry::Primitive& primitive = shape.primitives[index];
    const std::string what = "shape " + std::to_string(index + 1) + " of " + owner;
    if (!geometry::has_positive_size(primitive.shape)) {
      fail(where, what + " must have a positive size, got " + geometry::describe(primitive.shape));
    }
    const bool is_mesh =
        std::holds_alternative<std::shared_ptr<const geometry::TriangleMesh>>(primitive.shape);
    if (!mesh_files.empty() && mesh_files[index] && !is_mesh) {
      fail(where, what + " has a mesh file but is not a mesh");
    }
    check_pose(primitive.X_FS, "pose of " + what, where);
  }
}

std::vector<std::string> names_of(const std::vector<PartSpec>& parts) {
  std::vector<std::string> names;
  for (const PartSpec& part : parts) names.push_back(part.name);
  return names;
}

// One operation while the problem is modelled: what it is, and what it waits for.
struct Pending {
  const PickSpec* pick = nullptr;                // set for a pick
  const AssemblyOperationSpec* joins = nullptr;  // set for an assembly operation
  std::vector<std::size_t> needs;                // add-order indices producing its inputs

  [[nodiscard]] const std::string& name() const { return pick ? pick->name : joins->name; }
  [[nodiscard]] const SourceLocation& where() const { return pick ? pick->where : joins->where; }
};

}  // namespace

// build(), in the order a reader meets the mistakes: team, parts, obstacles, operations one by
// one, then how operations refer to each other, their order, and last the grasps.
class ProblemModelling {
 public:
  explicit ProblemModelling(const ProblemBuilder& spec) : spec_(spec) {}

  Problem run() {
    check_settings();
    check_parts();
    check_obstacles();
    check_operations();
    link_inputs();
    const std::vector<std::size_t> order = operation_order();
    Problem problem = problem_header();
    add_parts_and_obstacles(problem);
    add_assemblies_and_operations(order, problem);
    add_sequential_pairs(problem);
    check_work(problem);
    check_scene(problem);
    attach_grasps(problem);
    return problem;
  }

 private:
  void check_settings() const {
    const RobotTeam& team = spec_.team_;
    if (!team.model) {
      fail(spec_.team_where_, "problem " + in_quotes(spec_.name_) +
                                  " has no robot model; set a "
                                  "team with a model before building");
    }
    if (team.count <= 0) {
      fail(spec_.team_where_,
           "robot count must be a positive whole number, got " + std::to_string(team.count));
    }
    if (!team.start.empty() && static_cast<int>(team.start.size()) != team.count) {
      fail(spec_.team_where_, "the team's start poses list " + std::to_string(team.start.size()) +
                                  " poses for " + std::to_string(team.count) +
                                  " robots; give one per robot or none");
    }
    if (!std::isfinite(spec_.floor_height_)) {
      fail(spec_.floor_where_, "floor height must be a finite number (m)");
    }
    const Discretization& d = spec_.discretization_;
    const DiscretizationWhere& fields = spec_.discretization_fields_;
    const SourceLocation& where = spec_.discretization_where_;
    check_positive(d.base_distance_step, "base_distance_step (m)",
                   at(fields.base_distance_step, where));
    check_positive(d.base_yaw_step, "base_yaw_step (rad)", at(fields.base_yaw_step, where));
    check_positive(d.grasp_step, "grasp_step (m)", at(fields.grasp_step, where));
    check_positive(d.max_candidates, "max_candidates", at(fields.max_candidates, where));
    if (!std::isfinite(spec_.grasp_friction_) || spec_.grasp_friction_ <= 0.0) {
      fail(spec_.grasp_friction_where_,
           "grasp friction must be a finite number above zero (a Coulomb coefficient, e.g. 0.5), "
           "got " +
               number_text(spec_.grasp_friction_));
    }
  }

  // Refuses, before any grasp is generated, a discretization that asks for more candidates than
  // its cap, at the step that alone (the others at their defaults) asks for the most.
  void check_work(const Problem& problem) const {
    const Discretization& given = spec_.discretization_;
    std::vector<std::size_t> explicit_grasps;
    for (const PartSpec& part : spec_.parts_) explicit_grasps.push_back(part.grasps.size());
    const double estimate = candidate_bound(problem, explicit_grasps, given);
    if (estimate <= given.max_candidates) {
      check_samples_per_axis();
      return;
    }

    const Discretization defaults;
    if (candidate_bound(problem, explicit_grasps, defaults) > defaults.max_candidates) {
      fail_at_the_part_with_most_grasps(problem, explicit_grasps, estimate);
    }
    const DiscretizationWhere& fields = spec_.discretization_fields_;
    struct Field {
      const char* name;
      double value;
      SourceLocation where;
      Discretization alone;
    };
    std::vector<Field> steps = {
        {"base_distance_step (m)", given.base_distance_step, fields.base_distance_step, defaults},
        {"base_yaw_step (rad)", given.base_yaw_step, fields.base_yaw_step, defaults},
        {"grasp_step (m)", given.grasp_step, fields.grasp_step, defaults}};
    steps[0].alone.base_distance_step = given.base_distance_step;
    steps[1].alone.base_yaw_step = given.base_yaw_step;
    steps[2].alone.grasp_step = given.grasp_step;
    const Field* worst = &steps[0];
    double worst_estimate = -1;
    for (const Field& field : steps) {
      const double alone = candidate_bound(problem, explicit_grasps, field.alone);
      if (alone > worst_estimate) worst_estimate = alone, worst = &field;
    }
    fail(at(worst->where, spec_.discretization_where_),
         "the discretization asks for about " + rough_text(estimate) +
             " candidate base poses (grasps times base poses per grasp, an upper estimate), more "
             "than the cap of " +
             rough_text(given.max_candidates) + "; coarsen " + worst->name + " (now " +
             rough_text(worst->value) +
             "), or raise discretization.max_candidates "
             "if you mean it");
  }

  // With the work cap raised, a grasp step can still ask for more samples along one length of a
  // part than an axis takes. Refused before any grasp is generated, at the step's line.
  void check_samples_per_axis() const {
    const double step = spec_.discretization_.grasp_step;
    for (const PartSpec& part : spec_.parts_) {
      if (!part.grasps.empty()) continue;
      const double length = longest_sampled_length(part.shape);
      const double samples = std::ceil(length / step);
      if (samples <= static_cast<double>(kMaxSamplesPerAxis)) continue;
      fail(at(spec_.discretization_fields_.grasp_step, spec_.discretization_where_),
           "part " + in_quotes(part.name) + ": a grasp_step of " + rough_text(step) + " m puts " +
               rough_text(samples) + " grasp samples along its " + rough_text(length) +
               " m length, more than the " + std::to_string(kMaxSamplesPerAxis) +
               " allowed along one axis; use a coarser grasp_step");
    }
  }

  // Even the default steps ask for more than the default cap: the parts are too large for a step
  // to be the cause (a size in millimetres read as metres, say), so the error points at the
  // largest of them.
  [[noreturn]] void fail_at_the_part_with_most_grasps(
      const Problem& problem, const std::vector<std::size_t>& explicit_grasps,
      double estimate) const {
    const Discretization& given = spec_.discretization_;
    std::size_t largest = 0;
    double most = -1;
    for (std::size_t p = 0; p < spec_.parts_.size(); ++p) {
      const double grasps =
          explicit_grasps[p] > 0
              ? static_cast<double>(explicit_grasps[p])
              : grasp_count_bound(spec_.parts_[p].shape, problem.team.model->gripper(),
                                  given.grasp_step);
      if (grasps > most) most = grasps, largest = p;
    }
    const PartSpec& part = spec_.parts_[largest];
    fail(part.where, "part " + in_quotes(part.name) + " alone would get about " + rough_text(most) +
                         " grasps, and the problem about " + rough_text(estimate) +
                         " candidate base poses, more than the cap of " +
                         rough_text(given.max_candidates) +
                         " even at the default steps: check the part's size and units (metres), "
                         "or raise discretization.max_candidates if you mean it");
  }

  void check_parts() {
    NameTable names("part");
    for (std::size_t index = 0; index < spec_.parts_.size(); ++index) {
      const PartSpec& part = spec_.parts_[index];
      if (part.name.empty()) fail(part.where, "part " + std::to_string(index + 1) + " has no name");
      names.add(part.name, at(part.name_where, part.where));
      const std::string what = "part " + in_quotes(part.name);
      check_shape(part.shape, part.mesh_files, what, part.where);
      for (std::size_t g = 0; g < part.grasps.size(); ++g) {
        check_pose(part.grasps[g], "grasp " + std::to_string(g + 1) + " of " + what,
                   grasp_where(part, g));
      }
      part_index_.emplace(part.name, index);
    }
  }

  void check_obstacles() const {
    NameTable names("obstacle");
    for (std::size_t index = 0; index < spec_.obstacles_.size(); ++index) {
      const ObstacleSpec& obstacle = spec_.obstacles_[index];
      if (obstacle.name.empty()) {
        fail(obstacle.where, "obstacle " + std::to_string(index + 1) + " has no name");
      }
      names.add(obstacle.name, at(obstacle.name_where, obstacle.where));
      const std::string what = "obstacle " + in_quotes(obstacle.name);
      check_shape(obstacle.shape, obstacle.mesh_files, what, obstacle.where);
      check_pose(obstacle.X_WB, "pose of " + what, obstacle.where);
    }
  }

  void check_operations() {
    NameTable operation_names("operation");
    NameTable assembly_names("assembly");
    for (const PartSpec& part : spec_.parts_) {
      assembly_names.add(part.name, part.where, "part " + in_quotes(part.name));
    }
    for (std::size_t index = 0; index < spec_.operations_.size(); ++index) {
      Pending op;
      if (const auto* pick = std::get_if<PickSpec>(&spec_.operations_[index])) {
        op.pick = pick;
        check_operation_name(pick->name, pick->name_where, pick->where, index, operation_names);
        check_pick(*pick, index);
      } else {
        op.joins = &std::get<AssemblyOperationSpec>(spec_.operations_[index]);
        check_operation_name(op.joins->name, op.joins->name_where, op.joins->where, index,
                             operation_names);
        check_assembly_operation(*op.joins, index, assembly_names);
      }
      operations_.push_back(std::move(op));
    }
  }

  static void check_operation_name(const std::string& name, const SourceLocation& name_where,
                                   const SourceLocation& where, std::size_t index,
                                   NameTable& names) {
    if (name.empty()) fail(where, "operation " + std::to_string(index + 1) + " has no name");
    names.add(name, at(name_where, where));
  }

  void check_pick(const PickSpec& pick, std::size_t index) {
    const std::string what = "operation " + in_quotes(pick.name);
    const SourceLocation& where = at(pick.part_where, pick.where);
    if (part_index_.count(pick.part) == 0) {
      fail(where, "unknown part " + in_quotes(pick.part) + " picked by " + what +
                      "; parts in this problem: " + join(names_of(spec_.parts_)));
    }
    const auto [earlier, inserted] = picked_by_.emplace(pick.part, index);
    if (!inserted) {
      const Pending& first = operations_[earlier->second];
      fail(where, "part " + in_quotes(pick.part) + " is picked twice: already by operation " +
                      in_quotes(first.name()) + at_text(first.where()) +
                      "; a part is grasped where it lies once");
    }
    check_pose(pick.X_WP, "pose of " + what, pick.where);
  }

  void check_assembly_operation(const AssemblyOperationSpec& op, std::size_t index,
                                NameTable& assembly_names) {
    const std::string what = "operation " + in_quotes(op.name);
    if (op.output.empty()) fail(op.where, what + " has no output name");
    assembly_names.add(op.output, at(op.output_where, op.where), "the output of " + what);
    produced_by_.emplace(op.output, index);

    const SourceLocation& inputs_where = at(op.inputs_where, op.where);
    if (op.inputs.empty())
      fail(inputs_where, "inputs of " + what + " must list at least one entry");
    const int robots = spec_.team_.count;
    if (static_cast<int>(op.inputs.size()) > robots) {
      fail(inputs_where, what + " has " + std::to_string(op.inputs.size()) +
                             " inputs but the team has only " + std::to_string(robots) +
                             " robots; every input needs a robot to hold it (raise "
                             "robots.count or split the operation)");
    }
    check_pose(op.X_WO, "pose of " + what, op.where);
    for (std::size_t k = 0; k < op.inputs.size(); ++k) {
      check_pose(op.inputs[k].X_OI, "pose of input " + std::to_string(k + 1) + " of " + what,
                 at(op.inputs[k].assembly_where, op.where));
    }
  }

  // Every input names a known assembly, used by one operation only; what each operation needs.
  void link_inputs() {
    std::map<std::string, std::size_t> used_by;
    for (std::size_t index = 0; index < operations_.size(); ++index) {
      Pending& op = operations_[index];
      if (op.joins == nullptr) continue;
      for (std::size_t k = 0; k < op.joins->inputs.size(); ++k) {
        const InputSpec& input = op.joins->inputs[k];
        const SourceLocation& where = at(input.assembly_where, op.where());
        const bool is_part = part_index_.count(input.assembly) != 0;
        const bool is_output = produced_by_.count(input.assembly) != 0;
        if (!is_part && !is_output) fail(where, unknown_input_message(op, k));
        const auto [earlier, inserted] = used_by.emplace(input.assembly, index);
        if (!inserted) {
          const Pending& first = operations_[earlier->second];
          fail(where, "assembly " + in_quotes(input.assembly) + " is an input of operation " +
                          in_quotes(op.name()) + " but already an input of operation " +
                          in_quotes(first.name()) + at_text(first.where()) +
                          "; an assembly can be used by one operation only (after that it is "
                          "part of that operation's output)");
        }
        if (is_output) {
          op.needs.push_back(produced_by_.at(input.assembly));
        } else if (auto picker = picked_by_.find(input.assembly); picker != picked_by_.end()) {
          op.needs.push_back(picker->second);
        }
      }
    }
  }

  std::string unknown_input_message(const Pending& op, std::size_t k) const {
    std::vector<std::string> outputs;
    for (const Pending& other : operations_) {
      if (other.joins != nullptr) outputs.push_back(other.joins->output);
    }
    return "unknown assembly " + in_quotes(op.joins->inputs[k].assembly) + " in input " +
           std::to_string(k + 1) + " of operation " + in_quotes(op.name()) +
           "; an input is a part (" + join(names_of(spec_.parts_)) +
           ") or the output of an operation (" + join(outputs) + ")";
  }

  // Operations in an order where each comes after the operations producing its inputs; among
  // operations free to go, add order decides.
  std::vector<std::size_t> operation_order() const {
    const std::size_t n = operations_.size();
    std::vector<int> waiting_on(n, 0);
    std::vector<std::vector<std::size_t>> needed_by(n);
    for (std::size_t index = 0; index < n; ++index) {
      for (const std::size_t producer : operations_[index].needs) {
        ++waiting_on[index];
        needed_by[producer].push_back(index);
      }
    }
    std::set<std::size_t> ready;
    for (std::size_t index = 0; index < n; ++index) {
      if (waiting_on[index] == 0) ready.insert(index);
    }
    std::vector<std::size_t> order;
    while (!ready.empty()) {
      const std::size_t next = *ready.begin();
      ready.erase(ready.begin());
      order.push_back(next);
      for (const std::size_t consumer : needed_by[next]) {
        if (--waiting_on[consumer] == 0) ready.insert(consumer);
      }
    }
    if (order.size() != n) fail_cycle(order);
    return order;
  }

  // Every operation not placed waits on another one not placed: walk back until one repeats.
  [[noreturn]] void fail_cycle(const std::vector<std::size_t>& order) const {
    const std::size_t n = operations_.size();
    std::vector<bool> placed(n, false);
    for (const std::size_t index : order) placed[index] = true;
    std::size_t current = 0;
    while (placed[current]) ++current;
    std::vector<std::size_t> walk;
    std::vector<int> position(n, -1);
    while (position[current] < 0) {
      position[current] = static_cast<int>(walk.size());
      walk.push_back(current);
      for (const std::size_t producer : operations_[current].needs) {
        if (!placed[producer]) {
          current = producer;
          break;
        }
      }
    }
    std::string cycle;
    for (std::size_t step = static_cast<std::size_t>(position[current]); step < walk.size();
         ++step) {
      cycle += in_quotes(operations_[walk[step]].name()) +
               (cycle.empty() ? " needs the output of " : ", which needs the output of ");
    }
    cycle += in_quotes(operations_[current].name());
    fail(operations_[current].where(), "operations form a cycle: " + cycle +
                                           "; every assembly must be produced before it is used");
  }

  Problem problem_header() const {
    Problem problem;
    problem.name = spec_.name_;
    problem.source_file = spec_.source_file_;
    problem.team = spec_.team_;
    problem.floor_height = spec_.floor_height_;
    problem.grasp_friction = spec_.grasp_friction_;
    problem.discretization = spec_.discretization_;
    return problem;
  }

  void add_parts_and_obstacles(Problem& problem) const {
    for (const PartSpec& spec : spec_.parts_) {
      Part part;
      part.name = spec.name;
      part.shape = spec.shape;
      part.body = geometry::CollisionBody(part.name, part.shape.primitives);
      part.where = spec.where;
      part.mesh_files = one_per_primitive(spec.mesh_files, spec.shape);
      problem.parts.push_back(std::move(part));
    }
    for (const ObstacleSpec& spec : spec_.obstacles_) {
      problem.obstacles.push_back(
          {.name = spec.name,
           .body = geometry::CollisionBody(spec.name, spec.shape.primitives),
           .X_WB = spec.X_WB,
           .where = spec.where,
           .mesh_files = one_per_primitive(spec.mesh_files, spec.shape)});
    }
  }

  static MeshFiles one_per_primitive(const MeshFiles& given,
                                     const geometry::CompositeShape& shape) {
    return given.empty() ? MeshFiles(shape.primitives.size()) : given;
  }

  // One assembly per part first (AssemblyId = PartId), then each operation's output in order.
  void add_assemblies_and_operations(const std::vector<std::size_t>& order,
                                     Problem& problem) const {
    std::map<std::string, AssemblyId> assembly_by_name;
    for (std::size_t p = 0; p < problem.parts.size(); ++p) {
      const Part& part = problem.parts[p];
      Assembly assembly;
      assembly.name = part.name;
      assembly.parts.push_back({.part = PartId(p), .X_AP = Pose::Identity()});
      assembly.simple_part = PartId(p);
      assembly.where = part.where;
      assembly_by_name.emplace(part.name, AssemblyId(p));
      problem.assemblies.push_back(std::move(assembly));
    }
    for (const std::size_t index : order) {
      const Pending& pending = operations_[index];
      if (pending.pick != nullptr) {
        add_pick(*pending.pick, assembly_by_name.at(pending.pick->part), problem);
      } else {
        add_assembly_operation(*pending.joins, assembly_by_name, problem);
      }
    }
  }

  static void add_pick(const PickSpec& pick, AssemblyId part_assembly, Problem& problem) {
    const OperationId id(problem.operations.size());
    problem.assemblies[part_assembly.index()].producer = id;
    problem.operations.push_back({.name = pick.name,
                                  .inputs = {{.assembly = part_assembly, .X_OI = Pose::Identity()}},
                                  .output = part_assembly,
                                  .X_WO = pick.X_WP,
                                  .where = pick.where});
  }

  static void add_assembly_operation(const AssemblyOperationSpec& spec,
                                     std::map<std::string, AssemblyId>& assembly_by_name,
                                     Problem& problem) {
    const OperationId id(problem.operations.size());
    Operation op;
    op.name = spec.name;
    op.X_WO = spec.X_WO;
    op.where = spec.where;
    Assembly output;
    output.name = spec.output;
    output.producer = id;
    output.where = at(spec.output_where, spec.where);
    for (const InputSpec& input : spec.inputs) {
      const AssemblyId input_id = assembly_by_name.at(input.assembly);
      problem.assemblies[input_id.index()].consumer = id;
      check_regrasp_cost(spec, input, problem.assemblies[input_id.index()].producer.valid());
      op.inputs.push_back(
          {.assembly = input_id, .X_OI = input.X_OI, .regrasp_cost = input.regrasp_cost});
      for (const PartPlacement& placement : problem.assemblies[input_id.index()].parts) {
        output.parts.push_back({.part = placement.part, .X_AP = input.X_OI * placement.X_AP});
      }
    }
    op.output = AssemblyId(problem.assemblies.size());
    assembly_by_name.emplace(output.name, op.output);
    problem.assemblies.push_back(std::move(output));
    problem.operations.push_back(std::move(op));
  }

  static void check_regrasp_cost(const AssemblyOperationSpec& spec, const InputSpec& input,
                                 bool produced) {
    if (!input.regrasp_cost) return;
    const SourceLocation& where = at(input.regrasp_cost_where, spec.where);
    const std::string what = "regrasp_cost of input " + in_quotes(input.assembly) +
                             " of operation " + in_quotes(spec.name);
    if (!std::isfinite(*input.regrasp_cost) || *input.regrasp_cost < 0.0) {
      fail(where, what + " must be a finite number, zero or more, got " +
                      number_text(*input.regrasp_cost));
    }
    if (!produced) {
      fail(where, what + ": no operation produces " + in_quotes(input.assembly) +
                      ", so there is no regrasp to cost; pick the part first or drop the key");
    }
  }

  static void add_sequential_pairs(Problem& problem) {
    for (std::size_t o = 0; o < problem.operations.size(); ++o) {
      const Operation& op = problem.operations[o];
      const bool is_pick = op.inputs.size() == 1 && op.inputs[0].assembly == op.output;
      if (is_pick) continue;
      for (std::size_t k = 0; k < op.inputs.size(); ++k) {
        const OperationId producer = problem.assembly(op.inputs[k].assembly).producer;
        if (producer.valid()) {
          problem.sequential_pairs.push_back(
              {.producer = producer,
               .consumer = OperationId(o),
               .consumer_input = InputIndex(k),
               .regrasp_cost = op.inputs[k].regrasp_cost.value_or(1.0)});
        }
      }
    }
  }

  // With the work cap raised, a grasp step can still ask for more samples along one edge than
  // an axis takes. That is the step's fault: the error names the part and points at the field.
  std::vector<Grasp> generate_part_grasps(Part& part, const robot::GripperGeometry& gripper,
                                          const GraspGenerationOptions& options) const {
    try {
      return generate_grasps(part.shape, part.body, gripper, options, &part.mesh_grasp_stats);
    } catch (const InputError&) {
      throw;
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::kInput) throw;
      fail(at(spec_.discretization_fields_.grasp_step, spec_.discretization_where_),
           "part " + in_quotes(part.name) + ": " + e.what());
    }
  }

  void attach_grasps(Problem& problem) const {
    const robot::GripperGeometry& gripper = problem.team.model->gripper();
    GraspGenerationOptions options;
    options.step = problem.discretization.grasp_step;
    options.friction = problem.grasp_friction;
    for (std::size_t p = 0; p < spec_.parts_.size(); ++p) {
      const PartSpec& spec = spec_.parts_[p];
      Part& part = problem.parts[p];
      if (spec.grasps.empty()) {
        part.grasps = generate_part_grasps(part, gripper, options);
        if (part.grasps.empty()) fail_without_grasps(spec, part, gripper);
        continue;
      }
      for (std::size_t g = 0; g < spec.grasps.size(); ++g) {
        const GraspMeasurement measured =
            measure_grasp(spec.grasps[g], part.body, gripper, options);
        if (!measured.problem.empty()) {
          fail(grasp_where(spec, g), "grasp " + std::to_string(g + 1) + " of part " +
                                         in_quotes(part.name) +
                                         " cannot be executed: " + measured.problem);
        }
        part.grasps.push_back({.X_PG = spec.grasps[g],
                               .width = measured.width,
                               .primitive = measured.primitive,
                               .explicit_grasp = true});
      }
    }
  }

  static void fail_without_grasps(const PartSpec& spec, const Part& part,
                                  const robot::GripperGeometry& gripper) {
    const std::string meshes = part.mesh_grasp_stats.contacts == 0
                                   ? std::string()
                                   : " (on its meshes: " + part.mesh_grasp_stats.summary() + ")";
    fail(spec.where, "part " + in_quotes(part.name) +
                         " has no grasps: no shape of it has two opposite faces at most " +
                         number_text(gripper.max_opening) +
                         " m apart (the gripper's opening) with room for the fingers" + meshes +
                         "; list explicit grasps under 'grasps:' or change the shapes");
  }

  static const SourceLocation& grasp_where(const PartSpec& part, std::size_t g) {
    return g < part.grasp_where.size() ? at(part.grasp_where[g], part.where) : part.where;
  }

  const ProblemBuilder& spec_;
  std::map<std::string, std::size_t> part_index_;
  std::map<std::string, std::size_t> picked_by_;    // part name -> operation (add order)
  std::map<std::string, std::size_t> produced_by_;  // output name -> operation (add order)
  std::vector<Pending> operations_;                 // in add order
};

ProblemBuilder::ProblemBuilder(std::string name) : name_(std::move(name)) {}

void ProblemBuilder::set_source_file(std::string file) {
  source_file_ = std::move(file);
}

void ProblemBuilder::set_team(RobotTeam team, SourceLocation where) {
  team_ = std::move(team);
  team_where_ = std::move(where);
}

void ProblemBuilder::set_floor_height(double height, SourceLocation where) {
  floor_height_ = height;
  floor_where_ = std::move(where);
}

void ProblemBuilder::set_discretization(const Discretization& discretization, SourceLocation where,
                                        DiscretizationWhere fields) {
  discretization_ = discretization;
  discretization_where_ = std::move(where);
  discretization_fields_ = std::move(fields);
}

void ProblemBuilder::set_grasp_friction(double friction, SourceLocation where) {
  grasp_friction_ = friction;
  grasp_friction_where_ = std::move(where);
}

void ProblemBuilder::override_resolution(const ResolutionOverride& resolution) {
  resolution.apply_to(discretization_);
  if (resolution.base_distance_step) discretization_fields_.base_distance_step = {};
  if (resolution.base_yaw_step) discretization_fields_.base_yaw_step = {};
  if (resolution.grasp_step) discretization_fields_.grasp_step = {};
}

void ProblemBuilder::add_part(PartSpec part) {
  parts_.push_back(std::move(part));
}

void ProblemBuilder::add_obstacle(ObstacleSpec obstacle) {
  obstacles_.push_back(std::move(obstacle));
}

void ProblemBuilder::add_pick(PickSpec pick) {
  operations_.emplace_back(std::move(pick));
}

void ProblemBuilder::add_assembly_operation(AssemblyOperationSpec operation) {
  operations_.emplace_back(std::move(operation));
}

Problem ProblemBuilder::build() const {
  return ProblemModelling(*this).run();
}

}  // namespace tenon::scene
