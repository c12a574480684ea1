#pragma once

#include <string>
#include <variant>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/core/math.h"
#include "tenon/geometry/shape.h"
#include "tenon/scene/problem.h"

namespace tenon::scene {

// What a problem is made of, as its author states it. Every SourceLocation is optional: a reader
// gives the entity's location and each field's, so that an error points at the field at fault
// (falling back to the entity's location when a field's is unknown); a problem built in code
// leaves them unknown and its errors name the entity only. Every member has a default, so that
// designated initializers may leave any of them out.

struct PartSpec {
  std::string name{};
  geometry::CompositeShape shape{};  // in the part frame P
  std::vector<Pose> grasps{};        // explicit grasps X_PG; empty: grasps are generated
  MeshFiles mesh_files{};            // empty, or one per primitive of shape
  SourceLocation where{};
  SourceLocation name_where{};
  std::vector<SourceLocation> grasp_where{};  // one per explicit grasp, or empty
};

struct ObstacleSpec {
  std::string name{};
  geometry::CompositeShape shape{};  // in the obstacle frame B
  Pose X_WB = Pose::Identity();
  MeshFiles mesh_files{};  // empty, or one per primitive of shape
  SourceLocation where{};
  SourceLocation name_where{};
};

// A part grasped where it lies: the operation ({part}, part, X_WP).
struct PickSpec {
  std::string name{};
  std::string part{};
  Pose X_WP = Pose::Identity();  // the part in the world
  SourceLocation where{};
  SourceLocation name_where{};
  SourceLocation part_where{};
};

// One input of an assembly operation.
struct InputSpec {
  std::string assembly{};        // a part, or the output of an assembly operation
  Pose X_OI = Pose::Identity();  // the input assembly's frame I in the output frame O
  SourceLocation assembly_where{};
  // What a regrasp of this input after the operation that made it costs (1 when not given):
  // finite, zero or more, and only for an input some operation produces.
  std::optional<double> regrasp_cost{};
  SourceLocation regrasp_cost_where{};
};

// Robots hold every input at X_WO * X_OI; the output is a new assembly of all their parts.
struct AssemblyOperationSpec {
  std::string name{};
  std::string output{};
  std::vector<InputSpec> inputs{};
  Pose X_WO = Pose::Identity();  // the output frame O in the world
  SourceLocation where{};
  SourceLocation name_where{};
  SourceLocation output_where{};
  SourceLocation inputs_where{};
};

// Where each field of the discretization was given; unknown for a field left at its default.
struct DiscretizationWhere {
  SourceLocation base_distance_step{};
  SourceLocation base_yaw_step{};
  SourceLocation grasp_step{};
  SourceLocation max_candidates{};
};

// Makes a consistent Problem (see problem.h) from its parts, obstacles and operations, in any
// order of the add_* calls. build() does the modelling:
//   - names are unique among parts, among obstacles, among operations, and among assemblies
//     (parts and operation outputs);
//   - a pick names a known part, picked once; an input names a part or an operation's output,
//     used by one assembly operation only; no operation has more inputs than the team has robots;
//   - operations are ordered so that each comes after the operations producing its inputs (a
//     part's pick produces the part); among operations free to go, the order of the add_* calls
//     decides; a cycle is an error naming it;
//   - assemblies with their producer and consumer, and the sequential pairs, are derived;
//   - the scene can exist: at every operation no part penetrates an obstacle, the floor or
//     another part of the operation deeper than kPenetrationTolerance (scene_check.h);
//   - the work is bounded: the candidate base poses the discretization asks for (an upper
//     estimate, work_estimate.h) are at most discretization.max_candidates, else an error at the
//     field that asks for the most;
//   - grasps are generated for parts without explicit grasps (at the discretization's
//     grasp_step, for the team's gripper), and explicit grasps are measured (closing width,
//     primitive); a part must end up with a grasp.
// Errors are InputError at the location given for the entity or field at fault, naming it.
class ProblemBuilder {
 public:
  explicit ProblemBuilder(std::string name);

  void set_source_file(std::string file);
  void set_team(RobotTeam team, SourceLocation where = {});
  void set_floor_height(double height, SourceLocation where = {});  // world z (m)
  void set_discretization(const Discretization& discretization, SourceLocation where = {},
                          DiscretizationWhere fields = {});
  // Friction coefficient for grasps generated on meshes (see kDefaultGraspFriction); must be a
  // finite number above zero.
  void set_grasp_friction(double friction, SourceLocation where = {});
  // Replaces the given steps of the discretization set so far; their errors then name no place
  // in the file.
  void override_resolution(const ResolutionOverride& resolution);

  void add_part(PartSpec part);
  void add_obstacle(ObstacleSpec obstacle);
  void add_pick(PickSpec pick);
  void add_assembly_operation(AssemblyOperationSpec operation);

  [[nodiscard]] Problem build() const;

 private:
  friend class ProblemModelling;  // does the work of build()

  std::string name_;
  std::string source_file_;
  RobotTeam team_;
  SourceLocation team_where_;
  double floor_height_ = 0.0;
  SourceLocation floor_where_;
  Discretization discretization_;
  SourceLocation discretization_where_;
  DiscretizationWhere discretization_fields_;
  double grasp_friction_ = kDefaultGraspFriction;
  SourceLocation grasp_friction_where_;
  std::vector<PartSpec> parts_;
  std::vector<ObstacleSpec> obstacles_;
  std::vector<std::variant<PickSpec, AssemblyOperationSpec>> operations_;  // in add order
};

}  // namespace tenon::scene
