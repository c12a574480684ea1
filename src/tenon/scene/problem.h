#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/core/ids.h"
#include "tenon/core/math.h"
#include "tenon/geometry/collision.h"
#include "tenon/robot/registry.h"
#include "tenon/robot/robot_model.h"

namespace tenon::scene {

// A parallel-jaw grasp of one part: the gripper frame G in the part frame P, and the finger
// opening when closed on the part.
struct Grasp {
  Pose X_PG = Pose::Identity();
  double width = 0.0;           // distance between the finger inner faces when closed (m)
  int primitive = -1;           // index of the part primitive the fingers close on
  bool explicit_grasp = false;  // given in the problem file rather than generated
};

// Which grasp of which part, and for fixed-base arms by which arm. Two robots hold an assembly the
// same way when they hold the same grasp identity, so transfer constraints compare these: a fixed
// arm keeps a grasp only by staying the same arm, while mobile robots are interchangeable (arm -1).
struct GraspIdentity {
  PartId part;
  GraspId grasp;  // into the part's grasps
  int arm = -1;   // robot::RobotModel::arm_of the base pose; -1 for mobile robots

  friend auto operator<=>(const GraspIdentity&, const GraspIdentity&) = default;
  friend std::ostream& operator<<(std::ostream& out, const GraspIdentity& identity) {
    out << "part " << identity.part << " grasp " << identity.grasp;
    if (identity.arm >= 0) out << " arm " << identity.arm;
    return out;
  }
};

// The file a mesh primitive was read from, as the problem gave it (relative to the problem
// file's folder, or absolute), so that a writer can refer to the file instead of the triangles.
struct MeshFile {
  std::string path{};
  double scale = 1.0;  // every vertex of the file was multiplied by it

  friend bool operator==(const MeshFile&, const MeshFile&) = default;
};

// Per primitive of a shape: the mesh file it came from, if it is a mesh read from a file. In a
// built Problem, one entry per primitive.
using MeshFiles = std::vector<std::optional<MeshFile>>;

// What grasp generation on a part's meshes did with its candidates (all zero for a part without
// meshes or with explicit grasps). A contact is a surface sample and the opposite point along the
// inward normal; each kept contact gives poses (approach directions, finger orientations, depths).
struct MeshGraspStats {
  std::size_t contacts = 0;         // surface samples tried
  std::size_t too_wide = 0;         // opposite surface farther than the gripper opens
  std::size_t not_opposed = 0;      // opposite normal outside the friction cone
  std::size_t poses = 0;            // poses formed from the remaining contacts
  std::size_t pad_off_face = 0;     // a finger pad would hang over an edge of the surface
  std::size_t too_shallow = 0;      // the surface is too short along the approach for the pads
  std::size_t duplicates = 0;       // the same pose as a kept one within the grasp step
  std::size_t fingers_collide = 0;  // the opened fingers would touch the part
  std::size_t palm_collides = 0;    // the palm would come closer than the clearance
  std::size_t kept = 0;

  // "kept 40 of 1200 poses from 300 contacts; dropped: 12 too wide, ..." (only nonzero reasons).
  [[nodiscard]] std::string summary() const;
};

struct Part {
  std::string name;
  geometry::CompositeShape shape;  // in the part frame P
  geometry::CollisionBody body;    // built from shape
  std::vector<Grasp> grasps;       // all explicit or all generated
  SourceLocation where;
  MeshFiles mesh_files{};  // of shape's primitives
  MeshGraspStats mesh_grasp_stats{};
};

// A part at its pose in an assembly frame A.
struct PartPlacement {
  PartId part;
  Pose X_AP = Pose::Identity();
};

// A collection of parts at fixed relative poses. A part by itself is a (trivial) assembly.
struct Assembly {
  std::string name;
  std::vector<PartPlacement> parts;
  std::optional<PartId> simple_part;  // set when the assembly is a single part
  OperationId producer;               // the operation whose output this is; invalid for raw parts
  OperationId consumer;               // the operation that takes it as input; invalid if none
  SourceLocation where;
};

// One input of an operation: assembly I at its pose in the output assembly's frame O.
struct OperationInput {
  AssemblyId assembly;
  Pose X_OI = Pose::Identity();
  // The regrasp cost of the sequential pair that brings this input, as the problem gave it
  // (SequentialPair::regrasp_cost holds the value used, 1 when not given).
  std::optional<double> regrasp_cost{};
};

// o = (A_in, a_out, p): robots hold every input at its pose in a_out, with a_out at X_WO.
// A part grasped where it lies is an operation with one input whose output is the part itself.
struct Operation {
  std::string name;
  std::vector<OperationInput> inputs;
  AssemblyId output;
  Pose X_WO = Pose::Identity();
  SourceLocation where;

  [[nodiscard]] const OperationInput& input(InputIndex i) const { return inputs.at(i.index()); }
};

struct Obstacle {
  std::string name;
  geometry::CollisionBody body;  // in the obstacle frame B
  Pose X_WB = Pose::Identity();
  SourceLocation where;
  MeshFiles mesh_files{};  // of body's primitives
};

// o produces an assembly that o' consumes as its input consumer_input.
struct SequentialPair {
  OperationId producer;
  OperationId consumer;
  InputIndex consumer_input;
  // What a regrasp between the two costs (finite, zero or more; 1 unless the problem says): every
  // planner minimizes the sum over the pairs that need one.
  double regrasp_cost = 1.0;
};

// Sampling resolution of the grasping-configuration domains.
// Coulomb friction coefficient between the fingers and a part, for generated grasps on meshes:
// the line between the two contacts must lie within atan(friction) of each contact's normal.
inline constexpr double kDefaultGraspFriction = 0.5;

struct Discretization {
  double base_distance_step = 0.04;         // m, along the reach line
  double base_yaw_step = 20.0 * kPi / 180;  // rad
  double grasp_step = 0.02;                 // m, between generated grasp positions on a face
  // The most candidate base poses the domains may ask for (see work_estimate.h); a problem that
  // asks for more is refused when it is built.
  double max_candidates = 1e11;
};

// Steps that replace a problem file's own, e.g. from the command line, so that a run or an
// export can be coarser than the file. A field left empty keeps the file's.
struct ResolutionOverride {
  std::optional<double> base_distance_step{};  // m
  std::optional<double> base_yaw_step{};       // rad
  std::optional<double> grasp_step{};          // m

  [[nodiscard]] bool empty() const { return !base_distance_step && !base_yaw_step && !grasp_step; }
  void apply_to(Discretization& discretization) const {
    if (base_distance_step) discretization.base_distance_step = *base_distance_step;
    if (base_yaw_step) discretization.base_yaw_step = *base_yaw_step;
    if (grasp_step) discretization.grasp_step = *grasp_step;
  }
};

// `count` identical robots of one model. The model was made from `model_name` and `options` (by a
// robot::RobotRegistry when read from a file); the options are kept as given, for writers.
struct RobotTeam {
  robot::RobotModelPtr model{};
  std::string model_name{};
  int count = 0;
  robot::RobotModelOptions options{};
  // Where each robot stands before the plan runs (base poses on the floor), one per robot, or
  // empty for the default parking row (execution/team.h).
  std::vector<PlanarPose> start{};
};

// A problem, consistent only when made by ProblemBuilder (problem_builder.h): names unique,
// every input known and used once, operations in an order in which every input is produced
// before it is used, assemblies, producer/consumer links and sequential pairs derived, every part
// with at least one executable grasp. Hold it as const: nothing here keeps it consistent when a
// field changes.
struct Problem {
  std::string name;
  std::string source_file;
  RobotTeam team;
  std::vector<Part> parts;
  std::vector<Assembly> assemblies;
  std::vector<Operation> operations;
  std::vector<Obstacle> obstacles;
  double floor_height = 0.0;                      // world z of the floor (m)
  double grasp_friction = kDefaultGraspFriction;  // see kDefaultGraspFriction
  Discretization discretization;
  std::vector<SequentialPair> sequential_pairs;

  [[nodiscard]] const Part& part(PartId id) const { return parts.at(id.index()); }
  [[nodiscard]] const Assembly& assembly(AssemblyId id) const { return assemblies.at(id.index()); }
  [[nodiscard]] const Operation& operation(OperationId id) const {
    return operations.at(id.index());
  }
  [[nodiscard]] std::optional<PartId> find_part(const std::string& name) const;
  [[nodiscard]] std::optional<AssemblyId> find_assembly(const std::string& name) const;
  [[nodiscard]] std::optional<OperationId> find_operation(const std::string& name) const;
};

// A grasp of an assembly: a grasp of one of its parts, in the assembly frame A.
struct AssemblyGrasp {
  PartId part;
  GraspId grasp;
  Pose X_AG = Pose::Identity();
  double width = 0.0;
};

// Every grasp of every part of the assembly that the assembly's other parts do not block (the
// gripper, opened to the grasp width plus clearance, touches no other part).
std::vector<AssemblyGrasp> assembly_grasps(const Problem& problem, AssemblyId assembly);

// World poses of an operation's parts: each part's X_WP with its id.
struct PlacedPart {
  PartId part;
  Pose X_WP;
  InputIndex input;  // which input of the operation it belongs to
};
std::vector<PlacedPart> operation_parts(const Problem& problem, OperationId operation);

// Every operation input that no operation produces (a part picked where it lies, say), in
// operation then input order: what lies at its place when the plan starts.
struct OperationInputRef {
  OperationId operation;
  InputIndex input;
};
std::vector<OperationInputRef> unproduced_inputs(const Problem& problem);

}  // namespace tenon::scene

template <>
struct std::hash<tenon::scene::GraspIdentity> {
  std::size_t operator()(const tenon::scene::GraspIdentity& identity) const noexcept {
    return std::hash<std::int64_t>{}((static_cast<std::int64_t>(identity.part.value()) << 32) |
                                     static_cast<std::uint32_t>(identity.grasp.value()));
  }
};
