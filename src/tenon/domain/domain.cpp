#include "tenon/domain/domain.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <sstream>

#include "tenon/core/parallel.h"
#include "tenon/geometry/collision.h"
#include "tenon/robot/robot_in_world.h"

namespace tenon::domain {
namespace {

using geometry::Aabb;
using geometry::CollisionBody;
using geometry::CollisionShape;

// The static surroundings of one operation, shared by its variables.
struct OperationSurroundings {
  std::vector<scene::PlacedPart> parts;
  std::vector<Aabb> part_aabbs;
};

OperationSurroundings surroundings_of(const scene::Problem& problem, OperationId operation) {
  OperationSurroundings result;
  result.parts = scene::operation_parts(problem, operation);
  for (const auto& placed : result.parts) {
    result.part_aabbs.push_back(
        problem.part(placed.part).body.local_aabb().transformed(placed.X_WP));
  }
  return result;
}

// Every k-th member so that at most `limit` remain, spread over the whole family.
std::vector<PlanarPose> thin_out(std::vector<PlanarPose> poses, std::size_t limit) {
  if (limit == 0 || poses.size() <= limit) return poses;
  std::vector<PlanarPose> kept;
  kept.reserve(limit);
  for (std::size_t i = 0; i < limit; ++i) kept.push_back(poses[i * poses.size() / limit]);
  return kept;
}

enum class Verdict { kAccepted, kSelfCollision, kFloor, kObstacle, kPart, kHeldAssembly };

struct Rejection {
  Verdict verdict = Verdict::kAccepted;
  std::size_t index = 0;  // obstacle or placed-part index
};

class VariableBuilder {
 public:
  VariableBuilder(const scene::Problem& problem, const OperationSurroundings& surroundings,
                  const DomainOptions& options)
      : problem_(problem),
        model_(*problem.team.model),
        world_(robot::RobotInWorld::on_floor(model_, problem.floor_height)),
        surroundings_(surroundings),
        options_(options),
        floor_(CollisionShape::half_space_below(problem.floor_height)) {
    for (const auto& obstacle : problem.obstacles) {
      obstacle_aabbs_.push_back(obstacle.body.local_aabb().transformed(obstacle.X_WB));
    }
  }

  void build(Variable& variable) {
    const auto& operation = problem_.operation(variable.operation);
    const auto& input = operation.input(variable.input);
    const Pose X_WI = operation.X_WO * input.X_OI;
    const Pose& X_RW = world_.X_RW();  // the model's root frame R (for the youBot, the floor)
    const scene::Discretization& discretization =
        options_.discretization ? *options_.discretization : problem_.discretization;
    const robot::BasePlacementResolution resolution{discretization.base_distance_step,
                                                    discretization.base_yaw_step};

    DomainStats& stats = variable.stats;
    stats.obstacles.assign(problem_.obstacles.size(), {});
    for (std::size_t i = 0; i < problem_.obstacles.size(); ++i) {
      stats.obstacles[i].first = problem_.obstacles[i].name;
    }
    stats.parts.assign(surroundings_.parts.size(), {});
    for (std::size_t i = 0; i < surroundings_.parts.size(); ++i) {
      stats.parts[i].first = problem_.part(surroundings_.parts[i].part).name;
    }

    const auto grasps = scene::assembly_grasps(problem_, variable.assembly);
    stats.grasps = grasps.size();
    robot::WorldBodies posed;
    for (const auto& grasp : grasps) {
      if (options_.stop && options_.stop->should_stop()) {
        stopped_ = true;
        break;
      }
      const Pose X_RG = X_RW * X_WI * grasp.X_AG;
      const auto bases =
          thin_out(model_.base_placements(X_RG, resolution), options_.max_base_poses_per_grasp);
      if (bases.empty()) {
        ++stats.unreachable_grasps;
        continue;
      }
      for (const auto& base : bases) {
        for (const auto& solution : model_.inverse_kinematics(X_RG, base)) {
          ++stats.configurations;
          robot::RobotConfiguration q{base, solution.arm, grasp.width};
          world_.world_bodies(q, posed);
          const Rejection rejection = check(variable.input, posed);
          switch (rejection.verdict) {
            case Verdict::kAccepted:
              break;
            case Verdict::kSelfCollision:
              ++stats.self_collision;
              continue;
            case Verdict::kFloor:
              ++stats.floor;
              continue;
            case Verdict::kObstacle:
              ++stats.obstacles[rejection.index].second;
              continue;
            case Verdict::kPart:
              ++stats.parts[rejection.index].second;
              continue;
            case Verdict::kHeldAssembly:
              ++stats.held_assembly;
              continue;
          }
          variable.values.push_back({q, grasp.part, grasp.grasp, model_.arm_of(q.base)});
          variable.robot_aabbs.push_back(posed.robot_aabb);
        }
      }
    }
    stats.accepted = variable.values.size();
    variable.values.shrink_to_fit();
    variable.robot_aabbs.shrink_to_fit();
  }

  [[nodiscard]] bool stopped() const { return stopped_; }

 private:
  // The validator (validate/validate.cpp) makes these checks again with its own code on purpose
  // (N-version checking): keep the two apart, so that a mistake here cannot hide in both.
  Rejection check(InputIndex input, const robot::WorldBodies& posed) const {
    const std::vector<Pose>& X_WB = posed.X_WB;
    const std::vector<Aabb>& boxes = posed.body_aabbs;
    const Aabb& robot_box = posed.robot_aabb;
    const auto bodies = model_.bodies();
    for (const auto& [i, j] : model_.self_collision_pairs()) {
      const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
      if (!boxes[a].overlaps(boxes[b])) continue;
      if (geometry::intersects(bodies[a].geometry, X_WB[a], bodies[b].geometry, X_WB[b])) {
        return {Verdict::kSelfCollision, 0};
      }
    }
    // The base stands on the floor by construction; everything else must stay above it.
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      if (bodies[b].role == robot::BodyRole::kBase) continue;
      if (boxes[b].min.z() > problem_.floor_height) continue;
      if (geometry::intersects(bodies[b].geometry, X_WB[b], floor_, Pose::Identity())) {
        return {Verdict::kFloor, 0};
      }
    }
    for (std::size_t o = 0; o < problem_.obstacles.size(); ++o) {
      if (!robot_box.overlaps(obstacle_aabbs_[o])) continue;
      const auto& obstacle = problem_.obstacles[o];
      for (std::size_t b = 0; b < bodies.size(); ++b) {
        if (!boxes[b].overlaps(obstacle_aabbs_[o])) continue;
        if (geometry::intersects(bodies[b].geometry, X_WB[b], obstacle.body, obstacle.X_WB)) {
          return {Verdict::kObstacle, o};
        }
      }
    }
    for (std::size_t p = 0; p < surroundings_.parts.size(); ++p) {
      if (!robot_box.overlaps(surroundings_.part_aabbs[p])) continue;
      const auto& placed = surroundings_.parts[p];
      const bool held = placed.input == input;
      const auto& part_body = problem_.part(placed.part).body;
      for (std::size_t b = 0; b < bodies.size(); ++b) {
        // The gripper's contact with the held assembly was settled when its grasps were made.
        const auto role = bodies[b].role;
        if (held && (role == robot::BodyRole::kPalm || role == robot::BodyRole::kFinger)) continue;
        if (!boxes[b].overlaps(surroundings_.part_aabbs[p])) continue;
        if (geometry::intersects(bodies[b].geometry, X_WB[b], part_body, placed.X_WP)) {
          return held ? Rejection{Verdict::kHeldAssembly, p} : Rejection{Verdict::kPart, p};
        }
      }
    }
    return {};
  }

  const scene::Problem& problem_;
  const robot::RobotModel& model_;
  const robot::RobotInWorld world_;
  const OperationSurroundings& surroundings_;
  const DomainOptions& options_;
  CollisionShape floor_;
  std::vector<Aabb> obstacle_aabbs_;
  bool stopped_ = false;
};

}  // namespace

std::string DomainStats::summary() const {
  std::ostringstream out;
  out << accepted << " of " << candidates() << " candidates";
  std::vector<std::string> reasons;
  auto add = [&](std::size_t count, const std::string& what) {
    if (count > 0) reasons.push_back(std::to_string(count) + " " + what);
  };
  add(unreachable_grasps, "out of reach");
  add(self_collision, "in self-collision");
  add(floor, "collide with the floor");
  for (const auto& [name, count] : obstacles) add(count, "collide with obstacle '" + name + "'");
  for (const auto& [name, count] : parts) add(count, "collide with part '" + name + "'");
  add(held_assembly, "collide with the held assembly");
  for (std::size_t i = 0; i < reasons.size(); ++i) out << (i == 0 ? "; " : ", ") << reasons[i];
  if (grasps == 0) out << "; the input has no usable grasp";
  return out.str();
}

std::size_t Domains::total_values() const {
  std::size_t total = 0;
  for (const auto& v : variables) total += v.values.size();
  return total;
}

std::vector<VariableId> Domains::empty_variables() const {
  std::vector<VariableId> result;
  for (const auto& v : variables) {
    if (v.values.empty()) result.push_back(v.id);
  }
  return result;
}

Domains build_domains(const scene::Problem& problem, const DomainOptions& options) {
  Domains domains;
  domains.bodies_per_robot = problem.team.model->bodies().size();
  domains.floor_height = problem.floor_height;
  domains.of_operation.resize(problem.operations.size());
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    const auto& operation = problem.operations[o];
    for (std::size_t i = 0; i < operation.inputs.size(); ++i) {
      Variable variable;
      variable.id = VariableId(domains.variables.size());
      variable.operation = OperationId(o);
      variable.input = InputIndex(i);
      variable.assembly = operation.inputs[i].assembly;
      variable.name = operation.name + "/" + problem.assembly(variable.assembly).name;
      domains.of_operation[o].push_back(variable.id);
      domains.variables.push_back(std::move(variable));
    }
  }
  std::vector<OperationSurroundings> surroundings;
  surroundings.reserve(problem.operations.size());
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    surroundings.push_back(surroundings_of(problem, OperationId(o)));
  }

  // Each variable is built on its own, so the result does not depend on the schedule.
  std::atomic<bool> stopped{false};
  std::mutex progress_mutex;
  std::size_t built = 0;
  run_parallel(domains.variables.size(), thread_count(options.threads), [&](std::size_t k) {
    auto& variable = domains.variables[k];
    VariableBuilder builder(problem, surroundings[variable.operation.index()], options);
    builder.build(variable);
    if (builder.stopped()) stopped = true;
    if (options.progress) {
      const std::lock_guard lock(progress_mutex);
      options.progress(++built, domains.variables.size());
    }
  });
  domains.complete = !stopped;
  return domains;
}

}  // namespace tenon::domain
