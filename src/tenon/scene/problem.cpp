#include "tenon/scene/problem.h"

#include <map>
#include <set>

#include "tenon/scene/grasps.h"

namespace tenon::scene {
namespace {

template <typename Id, typename Item>
std::optional<Id> find_by_name(const std::vector<Item>& items, const std::string& name) {
  for (std::size_t index = 0; index < items.size(); ++index) {
    if (items[index].name == name) return Id(index);
  }
  return std::nullopt;
}

}  // namespace

std::optional<PartId> Problem::find_part(const std::string& name) const {
  return find_by_name<PartId>(parts, name);
}

std::optional<AssemblyId> Problem::find_assembly(const std::string& name) const {
  return find_by_name<AssemblyId>(assemblies, name);
}

std::optional<OperationId> Problem::find_operation(const std::string& name) const {
  return find_by_name<OperationId>(operations, name);
}

std::vector<AssemblyGrasp> assembly_grasps(const Problem& problem, AssemblyId assembly_id) {
  if (!problem.team.model) {
    throw Error("assembly_grasps: problem '" + problem.name + "' has no robot model");
  }
  const robot::GripperGeometry& gripper = problem.team.model->gripper();
  const double clearance = GraspGenerationOptions{}.clearance;
  const Assembly& assembly = problem.assembly(assembly_id);

  // Grasps of one part often share a width; the gripper body is built once per width.
  std::map<double, geometry::CollisionBody> gripper_by_width;
  const auto gripper_body = [&](double width) -> const geometry::CollisionBody& {
    auto found = gripper_by_width.find(width);
    if (found == gripper_by_width.end()) {
      found =
          gripper_by_width.emplace(width, clearance_gripper_body(gripper, width, clearance)).first;
    }
    return found->second;
  };

  std::vector<AssemblyGrasp> grasps;
  for (std::size_t held = 0; held < assembly.parts.size(); ++held) {
    const PartPlacement& placement = assembly.parts[held];
    const Part& part = problem.part(placement.part);
    for (std::size_t g = 0; g < part.grasps.size(); ++g) {
      const Grasp& grasp = part.grasps[g];
      const Pose X_AG = placement.X_AP * grasp.X_PG;
      bool blocked = false;
      for (std::size_t other = 0; other < assembly.parts.size() && !blocked; ++other) {
        if (other == held) continue;
        const PartPlacement& neighbour = assembly.parts[other];
        blocked = geometry::intersects(gripper_body(grasp.width), X_AG,
                                       problem.part(neighbour.part).body, neighbour.X_AP);
      }
      if (!blocked) {
        grasps.push_back(
            {.part = placement.part, .grasp = GraspId(g), .X_AG = X_AG, .width = grasp.width});
      }
    }
  }
  return grasps;
}

std::vector<PlacedPart> operation_parts(const Problem& problem, OperationId operation_id) {
  const Operation& operation = problem.operation(operation_id);
  std::vector<PlacedPart> placed;
  for (std::size_t input = 0; input < operation.inputs.size(); ++input) {
    const OperationInput& in = operation.inputs[input];
    const Pose X_WI = operation.X_WO * in.X_OI;
    for (const PartPlacement& placement : problem.assembly(in.assembly).parts) {
      placed.push_back(
          {.part = placement.part, .X_WP = X_WI * placement.X_AP, .input = InputIndex(input)});
    }
  }
  return placed;
}

}  // namespace tenon::scene

namespace tenon::scene {

namespace {

// "12 too wide, 3 palm collides": the nonzero counts with their reasons.
std::string counted_reasons(std::initializer_list<std::pair<std::size_t, const char*>> reasons) {
  std::string text;
  for (const auto& [count, reason] : reasons) {
    if (count == 0) continue;
    text += (text.empty() ? "" : ", ") + std::to_string(count) + " " + reason;
  }
  return text;
}

}  // namespace

std::string MeshGraspStats::summary() const {
  std::string text = "kept " + std::to_string(kept) + " grasps of " + std::to_string(poses) +
                     " poses from " + std::to_string(contacts) + " contacts";
  const std::string contacts_dropped =
      counted_reasons({{too_wide, "too wide for the gripper"},
                       {not_opposed, "normals not opposed within the friction cone"}});
  const std::string poses_dropped =
      counted_reasons({{pad_off_face, "finger pad off the surface's edge"},
                       {too_shallow, "surface too short along the approach"},
                       {duplicates, "duplicates within the grasp step"},
                       {fingers_collide, "fingers collide"},
                       {palm_collides, "palm collides"}});
  if (!contacts_dropped.empty()) text += "; contacts dropped: " + contacts_dropped;
  if (!poses_dropped.empty()) text += "; poses dropped: " + poses_dropped;
  return text;
}

std::vector<OperationInputRef> unproduced_inputs(const Problem& problem) {
  std::set<std::pair<std::size_t, std::size_t>> produced;  // (operation, input)
  for (const auto& pair : problem.sequential_pairs) {
    produced.insert({pair.consumer.index(), pair.consumer_input.index()});
  }
  std::vector<OperationInputRef> inputs;
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    for (std::size_t i = 0; i < problem.operations[o].inputs.size(); ++i) {
      if (produced.count({o, i}) == 0) inputs.push_back({OperationId(o), InputIndex(i)});
    }
  }
  return inputs;
}

}  // namespace tenon::scene
