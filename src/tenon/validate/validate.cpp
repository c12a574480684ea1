#include "tenon/validate/validate.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "tenon/geometry/collision.h"
#include "tenon/plan/files.h"
#include "tenon/robot/robot_in_world.h"
#include "tenon/scene/scene_check.h"

namespace tenon::validate {
namespace {

using geometry::intersects;

// World poses of one robot's bodies, computed here from the model and the plan's configuration so
// that nothing cached by the planner is trusted.
struct PlacedRobot {
  std::string input;
  const plan::PlannedInput* planned = nullptr;
  std::vector<Pose> X_WB;
};

std::string format_pose_error(const Pose& expected, const Pose& actual) {
  std::ostringstream out;
  out.precision(9);
  out << "gripper is " << translation_distance(expected, actual) << " m and "
      << rotation_distance(expected, actual) << " rad away from the grasp pose (expected at ["
      << expected.translation().transpose() << "], forward kinematics gives ["
      << actual.translation().transpose() << "])";
  return out.str();
}

class Validator {
 public:
  Validator(const scene::Problem& problem, const plan::PlanDocument& plan,
            const ValidationOptions& options)
      : problem_(problem),
        plan_(plan),
        options_(options),
        model_(*problem.team.model),
        world_(robot::RobotInWorld::on_floor(model_, problem.floor_height)),
        floor_(geometry::CollisionShape::half_space_below(problem.floor_height)) {}

  ValidationReport run() {
    check_problem_identity();
    // A plan of a scene that cannot exist is never valid, however well its robots fit.
    for (const auto& found : scene::scene_penetrations(problem_)) {
      add("scene", found.operation, "", found.message());
    }
    if (plan_.operations.size() != problem_.operations.size()) {
      add("structure", "", "",
          "the plan has " + std::to_string(plan_.operations.size()) + " operations, the problem " +
              std::to_string(problem_.operations.size()));
    }
    for (std::size_t o = 0; o < problem_.operations.size() && o < plan_.operations.size(); ++o) {
      check_operation(OperationId(o), plan_.operations[o]);
    }
    check_transfers();
    check_listed_pairs();
    return std::move(report_);
  }

 private:
  void add(std::string kind, std::string operation, std::string input, std::string message) {
    report_.violations.push_back(
        {std::move(kind), std::move(operation), std::move(input), std::move(message)});
  }

  void check_problem_identity() {
    if (plan_.problem_name != problem_.name) {
      add("structure", "", "",
          "the plan is for problem '" + plan_.problem_name + "', not '" + problem_.name + "'");
    }
    if (!plan_.problem_sha256.empty() && !problem_.source_file.empty() &&
        std::filesystem::exists(problem_.source_file)) {
      const std::string actual = plan::sha256_of_file(problem_.source_file);
      if (actual != plan_.problem_sha256) {
        add("problem_hash", "", "",
            "the problem file has changed since the plan was made (sha256 " + actual +
                ", the plan records " + plan_.problem_sha256 + "): plan again");
      }
    }
  }

  void check_operation(OperationId id, const plan::PlannedOperation& planned) {
    const auto& operation = problem_.operation(id);
    const std::string& name = operation.name;
    if (planned.name != name) {
      add("structure", planned.name, "",
          "operation " + std::to_string(id.value() + 1) + " of the problem is '" + name + "'");
      return;
    }
    if (planned.inputs.size() != operation.inputs.size()) {
      add("structure", name, "",
          "the plan holds " + std::to_string(planned.inputs.size()) +
              " inputs, the operation has " + std::to_string(operation.inputs.size()));
      return;
    }
    const auto parts = scene::operation_parts(problem_, id);
    std::vector<PlacedRobot> robots;
    for (std::size_t i = 0; i < operation.inputs.size(); ++i) {
      const auto& assembly = problem_.assembly(operation.inputs[i].assembly);
      const auto& held = planned.inputs[i];
      if (held.assembly != assembly.name) {
        add("structure", name, held.assembly,
            "input " + std::to_string(i + 1) + " is '" + assembly.name + "', not '" +
                held.assembly + "'");
        continue;
      }
      ++report_.configurations_checked;
      check_arm(name, held);
      PlacedRobot robot{assembly.name, &held, {}};
      world_.body_poses(held.q, robot.X_WB);
      check_grasp(name, id, InputIndex(i), held);
      check_environment(name, InputIndex(i), robot, parts);
      robots.push_back(std::move(robot));
    }
    check_robot_pairs(name, robots);
    check_distinct_arms(name, planned);
  }

  // Fixed-base arms: every base pose is one arm's mount (arms are numbered from 1 in messages, in
  // the order of the problem's mounts).
  // A plan may name the arm ("arm", from 1); it must be the one whose mount the base pose is.
  void check_arm(const std::string& operation_name, const plan::PlannedInput& held) {
    if (model_.fixed_mounts().empty()) {
      if (held.arm != 0) {
        add("structure", operation_name, held.assembly,
            "the plan names arm " + std::to_string(held.arm) + ", but the robots are mobile");
      }
      return;
    }
    const int arm = model_.arm_of(held.q.base) + 1;
    if (arm == 0) {
      add("structure", operation_name, held.assembly,
          "the robot holding '" + held.assembly + "' stands at no mount of the problem's arms");
    } else if (held.arm != 0 && held.arm != arm) {
      add("structure", operation_name, held.assembly,
          "the plan names arm " + std::to_string(held.arm) + " for '" + held.assembly +
              "', but its base pose is the mount of arm " + std::to_string(arm));
    }
  }

  // Two inputs of one operation need two arms. The robot-robot check finds this too (two copies
  // of one arm's base collide); this says it in terms of arms.
  void check_distinct_arms(const std::string& operation_name,
                           const plan::PlannedOperation& planned) {
    if (model_.fixed_mounts().empty()) return;
    for (std::size_t a = 0; a < planned.inputs.size(); ++a) {
      for (std::size_t b = a + 1; b < planned.inputs.size(); ++b) {
        const int arm = model_.arm_of(planned.inputs[a].q.base);
        if (arm < 0 || arm != model_.arm_of(planned.inputs[b].q.base)) continue;
        add("robot_robot", operation_name, planned.inputs[a].assembly,
            "arm " + std::to_string(arm + 1) + " holds both '" + planned.inputs[a].assembly +
                "' and '" + planned.inputs[b].assembly + "'");
      }
    }
  }

  // Every body of every robot against every body of every other robot: the validator's own test,
  // kept apart from the planner's memoized query on purpose (N-version checking; see
  // domain/robot_collision.h).
  void check_robot_pairs(const std::string& operation_name,
                         const std::vector<PlacedRobot>& robots) {
    const auto bodies = model_.bodies();
    for (std::size_t a = 0; a < robots.size(); ++a) {
      for (std::size_t b = a + 1; b < robots.size(); ++b) {
        bool hit = false;
        for (std::size_t i = 0; i < bodies.size() && !hit; ++i) {
          for (std::size_t j = 0; j < bodies.size() && !hit; ++j) {
            if (intersects(bodies[i].geometry, robots[a].X_WB[i], bodies[j].geometry,
                           robots[b].X_WB[j])) {
              add("robot_robot", operation_name, robots[a].input,
                  "the robot holding '" + robots[a].input + "' (" + bodies[i].name +
                      ") collides with the robot holding '" + robots[b].input + "' (" +
                      bodies[j].name + ")");
              hit = true;
            }
          }
        }
      }
    }
  }

  // The placement of the held part in the input assembly, or null (reported) when the plan names
  // a part the assembly does not have.
  const scene::PartPlacement* held_placement(const std::string& operation_name,
                                             const scene::Assembly& assembly,
                                             const plan::PlannedInput& held) {
    const auto part_id = problem_.find_part(held.part);
    const scene::PartPlacement* placement = nullptr;
    if (part_id) {
      for (const auto& p : assembly.parts) {
        if (p.part == *part_id) placement = &p;
      }
    }
    if (!placement) {
      add("grasp", operation_name, assembly.name,
          "the grasped part '" + held.part + "' is not a part of '" + assembly.name + "'");
    }
    return placement;
  }

  void check_grasp(const std::string& operation_name, OperationId id, InputIndex input_index,
                   const plan::PlannedInput& held) {
    const auto& operation = problem_.operation(id);
    const auto& input = operation.input(input_index);
    const auto& assembly = problem_.assembly(input.assembly);
    const scene::PartPlacement* placement = held_placement(operation_name, assembly, held);
    if (!placement) return;
    const auto& part = problem_.part(placement->part);
    if (!held.grasp_index.valid() || held.grasp_index.index() >= part.grasps.size()) {
      add("grasp", operation_name, assembly.name,
          "grasp index " + std::to_string(held.grasp_index.value()) + " does not exist: part '" +
              part.name + "' has " + std::to_string(part.grasps.size()) + " grasps");
      return;
    }
    const auto& grasp = part.grasps[held.grasp_index.index()];
    if (translation_distance(grasp.X_PG, held.X_PG) > options_.position_tolerance ||
        rotation_distance(grasp.X_PG, held.X_PG) > options_.angle_tolerance) {
      add("grasp", operation_name, assembly.name,
          "the recorded grasp pose differs from grasp " + std::to_string(held.grasp_index.value()) +
              " of part '" + part.name + "'");
    }
    check_gripper_opening(operation_name, assembly.name, held.q, grasp);
    if (!check_joints(operation_name, assembly.name, held.q)) return;
    const Pose X_WG_expected = operation.X_WO * input.X_OI * placement->X_AP * grasp.X_PG;
    const Pose X_WG_actual = world_.gripper_pose(held.q);
    if (translation_distance(X_WG_expected, X_WG_actual) > options_.position_tolerance ||
        rotation_distance(X_WG_expected, X_WG_actual) > options_.angle_tolerance) {
      add("gripper_pose", operation_name, assembly.name,
          format_pose_error(X_WG_expected, X_WG_actual));
    }
  }

  // The fingers must close on the part where the grasp says: wider, they hold nothing; narrower,
  // they pass through it.
  void check_gripper_opening(const std::string& operation_name, const std::string& assembly,
                             const robot::RobotConfiguration& q, const scene::Grasp& grasp) {
    if (std::abs(q.gripper_opening - grasp.width) <= options_.opening_tolerance) return;
    std::ostringstream out;
    out.precision(6);
    out << "the gripper opening is " << q.gripper_opening * 1000 << " mm, the grasp closes at "
        << grasp.width * 1000 << " mm (tolerance " << options_.opening_tolerance * 1000 << " mm)";
    add("grasp", operation_name, assembly, out.str());
  }

  // Joint count, joint limits and gripper opening. False when the configuration has the wrong
  // number of joints, so that forward kinematics cannot be trusted with it.
  bool check_joints(const std::string& operation_name, const std::string& assembly,
                    const robot::RobotConfiguration& q) {
    if (q.arm.size != model_.num_arm_joints()) {
      add("joint_limits", operation_name, assembly,
          "the configuration has " + std::to_string(q.arm.size) + " joint values, the " +
              std::string(model_.name()) + " has " + std::to_string(model_.num_arm_joints()));
      return false;
    }
    const auto limits = model_.joint_limits();
    for (int j = 0; j < q.arm.size; ++j) {
      const auto& limit = limits[static_cast<std::size_t>(j)];
      const double value = q.arm[j];
      if (value < limit.lower - options_.joint_tolerance ||
          value > limit.upper + options_.joint_tolerance) {
        std::ostringstream out;
        out.precision(9);
        out << limit.name << " = " << value << " rad is outside [" << limit.lower << ", "
            << limit.upper << "]";
        add("joint_limits", operation_name, assembly, out.str());
      }
    }
    if (q.gripper_opening < 0 ||
        q.gripper_opening > model_.gripper().max_opening + options_.position_tolerance) {
      add("grasp", operation_name, assembly, "gripper opening outside what the gripper does");
    }
    return true;
  }

  // Self-collision and collisions with the floor, the obstacles and the operation's parts: the
  // validator's own tests, kept apart from the domain builder's on purpose (N-version checking;
  // see domain/domain.cpp).
  void check_environment(const std::string& operation_name, InputIndex input_index,
                         const PlacedRobot& robot, const std::vector<scene::PlacedPart>& parts) {
    const auto bodies = model_.bodies();
    for (const auto& [i, j] : model_.self_collision_pairs()) {
      const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
      if (intersects(bodies[a].geometry, robot.X_WB[a], bodies[b].geometry, robot.X_WB[b])) {
        add("self_collision", operation_name, robot.input,
            bodies[a].name + " collides with " + bodies[b].name);
      }
    }
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      if (bodies[b].role != robot::BodyRole::kBase &&
          intersects(bodies[b].geometry, robot.X_WB[b], floor_, Pose::Identity())) {
        add("floor", operation_name, robot.input, bodies[b].name + " reaches into the floor");
      }
      for (const auto& obstacle : problem_.obstacles) {
        if (intersects(bodies[b].geometry, robot.X_WB[b], obstacle.body, obstacle.X_WB)) {
          add("obstacle", operation_name, robot.input,
              bodies[b].name + " collides with obstacle '" + obstacle.name + "'");
        }
      }
      const auto role = bodies[b].role;
      const bool gripper = role == robot::BodyRole::kPalm || role == robot::BodyRole::kFinger;
      for (const auto& placed : parts) {
        if (placed.input == input_index && gripper) continue;
        if (intersects(bodies[b].geometry, robot.X_WB[b], problem_.part(placed.part).body,
                       placed.X_WP)) {
          add("part", operation_name, robot.input,
              bodies[b].name + " collides with part '" + problem_.part(placed.part).name + "'" +
                  (placed.input == input_index ? " of the assembly it holds" : ""));
        }
      }
    }
  }

  const plan::PlannedInput* find_input(const std::string& operation,
                                       const std::string& assembly) const {
    for (const auto& planned : plan_.operations) {
      if (planned.name != operation) continue;
      for (const auto& input : planned.inputs) {
        if (input.assembly == assembly) return &input;
      }
    }
    return nullptr;
  }

  void check_transfers() {
    int claimed = 0;
    double regrasp_cost = 0.0;
    std::map<std::pair<std::string, std::string>, const plan::PlannedPair*> by_names;
    for (const auto& pair : plan_.pairs) by_names[{pair.producer, pair.consumer}] = &pair;
    for (const auto& pair : problem_.sequential_pairs) {
      const auto& producer = problem_.operation(pair.producer);
      const auto& consumer = problem_.operation(pair.consumer);
      const std::string moved =
          problem_.assembly(consumer.input(pair.consumer_input).assembly).name;
      auto it = by_names.find({producer.name, consumer.name});
      if (it == by_names.end()) {
        add("transfer", consumer.name, moved,
            "the plan does not say whether '" + moved + "' is transferred or regrasped from '" +
                producer.name + "'");
        continue;
      }
      const auto& planned = *it->second;
      if (!planned.transfer) {
        regrasp_cost += pair.regrasp_cost;
        continue;
      }
      ++claimed;
      ++report_.transfers_checked;
      const auto* kept = find_input(producer.name, planned.via_input);
      const auto* taken = find_input(consumer.name, moved);
      if (!kept) {
        add("transfer", producer.name, planned.via_input,
            "the transfer is claimed via '" + planned.via_input + "', which is not an input of '" +
                producer.name + "'");
        continue;
      }
      if (!taken) continue;  // reported as a structure violation
      if (kept->part != taken->part || kept->grasp_index != taken->grasp_index ||
          translation_distance(kept->X_PG, taken->X_PG) > options_.position_tolerance ||
          rotation_distance(kept->X_PG, taken->X_PG) > options_.angle_tolerance) {
        add("transfer", consumer.name, moved,
            "claimed transfer from '" + producer.name + "' via '" + planned.via_input +
                "' changes the grasp: part '" + kept->part + "' grasp " +
                std::to_string(kept->grasp_index.value()) + " becomes part '" + taken->part +
                "' grasp " + std::to_string(taken->grasp_index.value()));
      }
      const int kept_arm = model_.arm_of(kept->q.base), taken_arm = model_.arm_of(taken->q.base);
      if (kept_arm != taken_arm) {
        add("transfer", consumer.name, moved,
            "claimed transfer from '" + producer.name + "' via '" + planned.via_input +
                "' changes the arm: arm " + std::to_string(kept_arm + 1) + " becomes arm " +
                std::to_string(taken_arm + 1));
      }
    }
    const int potential = static_cast<int>(problem_.sequential_pairs.size());
    if (plan_.potential_transfers != potential) {
      add("count", "", "",
          "potential_transfers is " + std::to_string(plan_.potential_transfers) +
              ", the problem has " + std::to_string(potential));
    }
    if (plan_.transfers != claimed) {
      add("count", "", "",
          "transfers is " + std::to_string(plan_.transfers) + ", the plan claims " +
              std::to_string(claimed));
    }
    if (plan_.regrasps != potential - claimed) {
      add("count", "", "",
          "regrasps is " + std::to_string(plan_.regrasps) + ", but " + std::to_string(potential) +
              " potential transfers with " + std::to_string(claimed) + " transfers leave " +
              std::to_string(potential - claimed));
    }
    check_costs(regrasp_cost);
  }

  // The plan's regrasp cost against the problem's costs of the pairs it regrasps (summed in
  // another order, hence the tolerance), and a lower bound no more than it.
  void check_costs(double regrasp_cost) {
    const auto close = [](double a, double b) {
      return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b));
    };
    if (plan_.regrasp_cost && !close(*plan_.regrasp_cost, regrasp_cost)) {
      add("count", "", "",
          "regrasp_cost is " + std::to_string(*plan_.regrasp_cost) +
              ", but the problem's costs of the regrasped pairs sum to " +
              std::to_string(regrasp_cost));
    }
    if (plan_.lower_bound && *plan_.lower_bound > regrasp_cost &&
        !close(*plan_.lower_bound, regrasp_cost)) {
      add("count", "", "",
          "lower_bound " + std::to_string(*plan_.lower_bound) +
              " is more than the plan's own regrasp cost " + std::to_string(regrasp_cost));
    }
  }

  // Every entry of the plan's sequential_pairs must be a pair of the problem, listed once, moving
  // the assembly the problem moves: an entry the problem lacks or a second copy of one would
  // otherwise be ignored, or silently decide the pair.
  void check_listed_pairs() {
    std::map<std::pair<std::string, std::string>, std::string> moved_by_names;
    for (const auto& pair : problem_.sequential_pairs) {
      const auto& consumer = problem_.operation(pair.consumer);
      const auto& input = consumer.input(pair.consumer_input);
      moved_by_names[{problem_.operation(pair.producer).name, consumer.name}] =
          problem_.assembly(input.assembly).name;
    }
    std::set<std::pair<std::string, std::string>> listed;
    for (const auto& pair : plan_.pairs) {
      const std::string names = "'" + pair.producer + "' -> '" + pair.consumer + "'";
      const auto it = moved_by_names.find({pair.producer, pair.consumer});
      if (it == moved_by_names.end()) {
        add("transfer", pair.consumer, pair.assembly,
            "the plan lists the pair " + names + ", which the problem does not have");
      } else if (!listed.insert(it->first).second) {
        add("transfer", pair.consumer, pair.assembly,
            "the plan lists the pair " + names + " twice");
      } else if (pair.assembly != it->second) {
        add("transfer", pair.consumer, pair.assembly,
            "the pair " + names + " moves '" + it->second + "', not '" + pair.assembly + "'");
      }
    }
  }

  const scene::Problem& problem_;
  const plan::PlanDocument& plan_;
  const ValidationOptions& options_;
  const robot::RobotModel& model_;
  const robot::RobotInWorld world_;
  geometry::CollisionShape floor_;
  ValidationReport report_;
};

}  // namespace

ValidationReport validate_plan(const scene::Problem& problem, const plan::PlanDocument& plan,
                               const ValidationOptions& options) {
  return Validator(problem, plan, options).run();
}

}  // namespace tenon::validate
