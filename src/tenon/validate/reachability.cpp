#include "tenon/validate/reachability.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <queue>
#include <set>
#include <sstream>
#include <tuple>

#include "tenon/geometry/collision.h"
#include "tenon/robot/robot_in_world.h"

// The reachability check has a search of its own: it shares no code with the execution module's
// motion planner, only the robot model, RobotInWorld and the collision layer.
namespace tenon::validate {
namespace {

using robot::BodyRole;
using robot::RobotConfiguration;

struct StandingBody {
  const geometry::CollisionBody* body;
  Pose X_WB;
  geometry::Aabb box;
  bool obstacle = false;
};

// What stands still while one robot leaves, and what it carries.
struct Surroundings {
  std::vector<StandingBody> standing;
  std::vector<std::pair<const geometry::CollisionBody*, Pose>> carried_X_GP;
  Pose X_WG_planned = Pose::Identity();  // contact is allowed near it (docs: contact zones)
};

class Escape {
 public:
  Escape(const scene::Problem& problem, const robot::RobotInWorld& world,
         const Surroundings& around, const geometry::Aabb& workspace,
         const ReachabilityOptions& options)
      : model_(world.model()),
        world_(world),
        around_(around),
        workspace_(workspace),
        options_(options),
        floor_(geometry::CollisionShape::half_space_below(problem.floor_height)) {}

  // Nothing when a way out exists; else why not. The robot may first back its gripper out along
  // the approach, then keep its arm or fold it, then drive.
  std::optional<std::string> search(const RobotConfiguration& planned) {
    std::vector<RobotConfiguration> starts{planned};
    if (auto backed = backed_out(planned)) starts.push_back(*backed);
    int explored = 0;
    for (const RobotConfiguration& start : starts) {
      if (out_from(start, explored)) return std::nullopt;
      const RobotConfiguration folded = stowed(start);
      if (segment_free(start, folded) && out_from(folded, explored)) return std::nullopt;
    }
    return "no collision-free way out of the workspace: the base search reached " +
           std::to_string(explored) + " base poses, with the arm as planned" +
           (starts.size() > 1 ? ", with the gripper backed out" : "") +
           " and with the arm folded where it could fold";
  }

 private:
  using Cell = std::tuple<int, int, int>;

  RobotConfiguration stowed(const RobotConfiguration& q) const {
    RobotConfiguration folded = q;
    const auto limits = model_.joint_limits();
    for (int j = 0; j < folded.arm.size; ++j) {
      folded.arm[j] = 0.5 * (limits[static_cast<std::size_t>(j)].lower +
                             limits[static_cast<std::size_t>(j)].upper);
    }
    return folded;
  }

  // The gripper drawn back along its approach axis, out of the contact zone, the base still.
  std::optional<RobotConfiguration> backed_out(const RobotConfiguration& q) const {
    const Pose X_WG = world_.gripper_pose(q) * make_pose(Vec3(0, 0, -2 * options_.contact_zone));
    std::optional<RobotConfiguration> best;
    double best_distance = 0.0;
    for (const auto& solution : model_.inverse_kinematics(world_.X_RW() * X_WG, q.base)) {
      RobotConfiguration backed = q;
      backed.arm = solution.arm;
      double distance = 0.0;
      for (int j = 0; j < q.arm.size; ++j) distance += std::abs(q.arm[j] - backed.arm[j]);
      if (!best || distance < best_distance) {
        best = backed;
        best_distance = distance;
      }
    }
    if (best && segment_free(q, *best)) return best;
    return std::nullopt;
  }

  RobotConfiguration at(const RobotConfiguration& start, const Cell& cell) const {
    RobotConfiguration q = start;
    q.base.x += std::get<0>(cell) * options_.base_step;
    q.base.y += std::get<1>(cell) * options_.base_step;
    q.base.yaw += std::get<2>(cell) * options_.yaw_step;
    return q;
  }

  // Greedy best-first over the grid, farthest from the workspace's centre first: straight out in
  // the open, the whole pocket when the robot is enclosed.
  bool out_from(const RobotConfiguration& start, int& explored) {
    const Vec3 centre = 0.5 * (workspace_.min + workspace_.max);
    const auto away = [&](const Cell& cell) {
      const RobotConfiguration q = at(start, cell);
      return std::hypot(q.base.x - centre.x(), q.base.y - centre.y());
    };
    std::set<Cell> seen{{0, 0, 0}};
    std::priority_queue<std::pair<double, Cell>> frontier;
    frontier.push({away({0, 0, 0}), {0, 0, 0}});
    const int headings = static_cast<int>(std::lround(2 * 3.14159265358979 / options_.yaw_step));
    const int reach = static_cast<int>(std::ceil(options_.search_radius / options_.base_step)) +
                      static_cast<int>(std::ceil(
                          (workspace_.max - workspace_.min).head<2>().norm() / options_.base_step));
    int budget = options_.max_states;
    while (!frontier.empty() && budget-- > 0) {
      const Cell cell = frontier.top().second;
      frontier.pop();
      ++explored;
      const RobotConfiguration q = at(start, cell);
      if (outside(q)) return true;
      const auto [x, y, k] = cell;
      for (const Cell& next :
           {Cell{x + 1, y, k}, Cell{x - 1, y, k}, Cell{x, y + 1, k}, Cell{x, y - 1, k},
            Cell{x, y, (k + 1) % headings}, Cell{x, y, (k + headings - 1) % headings}}) {
        if (std::abs(std::get<0>(next)) > reach || std::abs(std::get<1>(next)) > reach) continue;
        if (seen.count(next) != 0) continue;
        seen.insert(next);
        if (!segment_free(q, at(start, next))) continue;
        frontier.push({away(next), next});
      }
    }
    return false;
  }

  bool segment_free(const RobotConfiguration& a, const RobotConfiguration& b) const {
    double span = std::hypot(b.base.x - a.base.x, b.base.y - a.base.y);
    span = std::max(span, std::abs(std::remainder(b.base.yaw - a.base.yaw, 2 * 3.14159265358979)));
    for (int j = 0; j < a.arm.size; ++j) span = std::max(span, std::abs(b.arm[j] - a.arm[j]));
    const int steps = std::max(1, static_cast<int>(std::ceil(span / options_.check_step)));
    const double turn = std::remainder(b.base.yaw - a.base.yaw, 2 * 3.14159265358979);
    for (int s = 1; s <= steps; ++s) {
      const double f = static_cast<double>(s) / steps;
      RobotConfiguration q = a;
      q.base = {a.base.x + f * (b.base.x - a.base.x), a.base.y + f * (b.base.y - a.base.y),
                a.base.yaw + f * turn};
      for (int j = 0; j < a.arm.size; ++j) q.arm[j] = a.arm[j] + f * (b.arm[j] - a.arm[j]);
      if (!free(q)) return false;
    }
    return true;
  }

  bool outside(const RobotConfiguration& q) const {
    robot::WorldBodies posed;
    world_.world_bodies(q, posed);
    if (posed.robot_aabb.overlaps(workspace_)) return false;
    const Pose X_WG = world_.gripper_pose(q);
    for (const auto& [body, X_GP] : around_.carried_X_GP) {
      if (body->local_aabb().transformed(X_WG * X_GP).overlaps(workspace_)) return false;
    }
    return true;
  }

  bool free(const RobotConfiguration& q) const {
    if (model_.self_collides(q)) return false;
    robot::WorldBodies posed;
    world_.world_bodies(q, posed);
    const Pose X_WG = world_.gripper_pose(q);
    const bool in_zone = translation_distance(X_WG, around_.X_WG_planned) <= options_.contact_zone;
    const auto bodies = model_.bodies();
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const auto role = bodies[b].role;
      if (role != BodyRole::kBase &&
          geometry::intersects(bodies[b].geometry, posed.X_WB[b], floor_, Pose::Identity())) {
        return false;
      }
      const bool gripper = role == BodyRole::kPalm || role == BodyRole::kFinger;
      for (const StandingBody& other : around_.standing) {
        if (gripper && in_zone && !other.obstacle) continue;
        if (posed.body_aabbs[b].overlaps(other.box) &&
            geometry::intersects(bodies[b].geometry, posed.X_WB[b], *other.body, other.X_WB)) {
          return false;
        }
      }
    }
    for (const auto& [part, X_GP] : around_.carried_X_GP) {
      const Pose X_WP = X_WG * X_GP;
      const geometry::Aabb box = part->local_aabb().transformed(X_WP);
      if (in_zone) continue;  // what it carries may touch what it lifts off or joins
      if (geometry::intersects(*part, X_WP, floor_, Pose::Identity())) return false;
      for (const StandingBody& other : around_.standing) {
        if (box.overlaps(other.box) && geometry::intersects(*part, X_WP, *other.body, other.X_WB)) {
          return false;
        }
      }
      for (std::size_t b = 0; b < bodies.size(); ++b) {
        const auto role = bodies[b].role;
        if (role == BodyRole::kPalm || role == BodyRole::kFinger) continue;
        if (box.overlaps(posed.body_aabbs[b]) &&
            geometry::intersects(*part, X_WP, bodies[b].geometry, posed.X_WB[b])) {
          return false;
        }
      }
    }
    return true;
  }

  const robot::RobotModel& model_;
  const robot::RobotInWorld& world_;
  const Surroundings& around_;
  geometry::Aabb workspace_;
  const ReachabilityOptions& options_;
  geometry::CollisionShape floor_;
};

using PlacedParts = std::vector<std::pair<PartId, Pose>>;  // X_WP

class ReachabilityChecker {
 public:
  ReachabilityChecker(const scene::Problem& problem, const plan::PlanDocument& plan,
                      const ReachabilityOptions& options, ReachabilityCache* cache)
      : problem_(problem),
        plan_(plan),
        options_(options),
        cache_(cache),
        world_(robot::RobotInWorld::on_floor(*problem.team.model, problem.floor_height)) {}

  ReachabilityReport run() {
    for (std::size_t o = 0; o < problem_.operations.size(); ++o) {
      const OperationId operation(o);
      const std::string key = cache_ ? cache_key(operation) : std::string();
      if (cache_ && !key.empty()) {
        if (const auto* known = cache_->find(key)) {
          report_.trapped.insert(report_.trapped.end(), known->begin(), known->end());
          ++report_.operations_cached;
          continue;
        }
      }
      const std::size_t before = report_.trapped.size();
      check_operation(operation);
      if (cache_ && !key.empty()) {
        cache_->store(key, {report_.trapped.begin() + static_cast<std::ptrdiff_t>(before),
                            report_.trapped.end()});
      }
    }
    return std::move(report_);
  }

 private:
  const plan::PlannedInput* planned(const std::string& operation, const std::string& input) const {
    for (const auto& op : plan_.operations) {
      if (op.name != operation) continue;
      for (const auto& entry : op.inputs) {
        if (entry.assembly == input) return &entry;
      }
    }
    return nullptr;
  }

  void add_parts(Surroundings& around, const PlacedParts& parts) const {
    for (const auto& [id, X_WP] : parts) {
      const auto& body = problem_.part(id).body;
      around.standing.push_back({&body, X_WP, body.local_aabb().transformed(X_WP), false});
    }
  }
  void add_robot(Surroundings& around, const RobotConfiguration& q) {
    robot::WorldBodies posed;
    world_.world_bodies(q, posed);
    const auto bodies = world_.model().bodies();
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      around.standing.push_back({&bodies[b].geometry, posed.X_WB[b], posed.body_aabbs[b], false});
    }
  }
  Surroundings with_obstacles(const RobotConfiguration& q) const {
    Surroundings around;
    for (const auto& obstacle : problem_.obstacles) {
      around.standing.push_back({&obstacle.body, obstacle.X_WB,
                                 obstacle.body.local_aabb().transformed(obstacle.X_WB), true});
    }
    around.X_WG_planned = world_.gripper_pose(q);
    return around;
  }
  void carry(Surroundings& around, const RobotConfiguration& q, const PlacedParts& parts) const {
    const Pose X_GW = world_.gripper_pose(q).inverse();
    for (const auto& [id, X_WP] : parts) {
      around.carried_X_GP.emplace_back(&problem_.part(id).body, X_GW * X_WP);
    }
  }

  // Why the robot cannot get out, or nothing; an empty-handed robot comes and goes with its
  // gripper open.
  std::optional<std::string> trapped(const Surroundings& around, const geometry::Aabb& workspace,
                                     const RobotConfiguration& planned_q) {
    ++report_.configurations_checked;
    RobotConfiguration q = planned_q;
    if (around.carried_X_GP.empty()) q.gripper_opening = world_.model().gripper().max_opening;
    Escape escape(problem_, world_, around, workspace, options_);
    return escape.search(q);
  }

  void check_operation(OperationId operation);

  // The transfer's input of the operation's output, by name, or empty.
  std::string carried_on(const scene::Operation& op) const {
    for (const auto& pair : plan_.pairs) {
      if (pair.producer == op.name && pair.transfer) return pair.via_input;
    }
    return {};
  }

  // All an operation's check depends on; empty when the plan lacks one of its inputs.
  std::string cache_key(OperationId operation) const {
    const scene::Operation& op = problem_.operation(operation);
    std::ostringstream key;
    key << std::hexfloat << op.name << '|' << carried_on(op);
    for (const auto& input : op.inputs) {
      const auto* entry = planned(op.name, problem_.assembly(input.assembly).name);
      if (entry == nullptr) return {};
      const RobotConfiguration& q = entry->q;
      key << '|' << q.base.x << ',' << q.base.y << ',' << q.base.yaw << ',' << q.gripper_opening;
      for (int j = 0; j < q.arm.size; ++j) key << ',' << q.arm[j];
    }
    return key.str();
  }

  const scene::Problem& problem_;
  const plan::PlanDocument& plan_;
  const ReachabilityOptions& options_;
  ReachabilityCache* cache_;
  const robot::RobotInWorld world_;
  ReachabilityReport report_;
};

void ReachabilityChecker::check_operation(OperationId operation) {
  const scene::Operation& op = problem_.operation(operation);
  const std::size_t n = op.inputs.size();
  std::vector<PlacedParts> parts(n);
  std::vector<const plan::PlannedInput*> entries(n);
  std::vector<std::string> names(n);
  std::vector<bool> brought(n, false);
  geometry::Aabb workspace;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& assembly = problem_.assembly(op.inputs[i].assembly);
    names[i] = assembly.name;
    entries[i] = planned(op.name, names[i]);
    if (entries[i] == nullptr) return;  // the plan validator says what is missing
    for (const auto& placed : assembly.parts) {
      const Pose X_WP = op.X_WO * op.inputs[i].X_OI * placed.X_AP;
      parts[i].emplace_back(placed.part, X_WP);
      workspace.extend(problem_.part(placed.part).body.local_aabb().transformed(X_WP));
    }
  }
  workspace.min -= Vec3::Constant(options_.workspace_margin);
  workspace.max += Vec3::Constant(options_.workspace_margin);
  std::optional<std::size_t> carrier;
  for (const auto& pair : problem_.sequential_pairs) {
    if (pair.consumer == operation) brought[pair.consumer_input.index()] = true;
    if (pair.producer != operation) continue;
    for (const auto& planned_pair : plan_.pairs) {
      if (planned_pair.producer != op.name || !planned_pair.transfer) continue;
      for (std::size_t i = 0; i < n; ++i) {
        if (names[i] == planned_pair.via_input) carrier = i;
      }
    }
  }
  const auto listing = [&](const std::vector<std::size_t>& inputs, std::size_t except) {
    std::string text;
    for (std::size_t j : inputs) {
      if (j != except) text += (text.empty() ? "'" : ", '") + names[j] + "'";
    }
    return text.empty() ? std::string("no other input") : text;
  };
  // Arrivals, ordered backwards: the last to arrive is the latest input, in input order, that
  // gets in with all the others in place; then the same among the rest.
  std::vector<std::size_t> remaining;
  for (std::size_t i = 0; i < n; ++i) remaining.push_back(i);
  while (!remaining.empty()) {
    std::vector<std::pair<std::size_t, std::string>> reasons;
    for (auto candidate = remaining.rbegin(); candidate != remaining.rend(); ++candidate) {
      const std::size_t i = *candidate;
      Surroundings around = with_obstacles(entries[i]->q);
      for (std::size_t j : remaining) {
        if (j == i) continue;
        add_parts(around, parts[j]);
        add_robot(around, entries[j]->q);
      }
      if (brought[i]) {
        carry(around, entries[i]->q, parts[i]);
      } else {
        add_parts(around, parts[i]);
      }
      auto reason = trapped(around, workspace, entries[i]->q);
      if (!reason) {
        reasons.clear();
        remaining.erase(std::next(candidate).base());
        break;
      }
      reasons.emplace_back(i, *reason);
    }
    if (reasons.empty()) continue;
    for (auto it = reasons.rbegin(); it != reasons.rend(); ++it) {
      report_.trapped.push_back({op.name, names[it->first], "arrival",
                                 "no arrival order lets it in: with " +
                                     listing(remaining, it->first) + " in place, " + it->second});
    }
    break;
  }
  // Departures, ordered forwards: the first to leave is the earliest input, in input order, that
  // gets out with the others standing; then the same among the rest; the transfer's robot last.
  remaining.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!(carrier && i == *carrier)) remaining.push_back(i);
  }
  while (!remaining.empty()) {
    std::vector<std::pair<std::size_t, std::string>> reasons;
    for (auto candidate = remaining.begin(); candidate != remaining.end(); ++candidate) {
      const std::size_t i = *candidate;
      Surroundings around = with_obstacles(entries[i]->q);
      for (std::size_t j = 0; j < n; ++j) {
        add_parts(around, parts[j]);
        const bool standing = std::find(remaining.begin(), remaining.end(), j) != remaining.end();
        if (j != i && (standing || (carrier && j == *carrier))) add_robot(around, entries[j]->q);
      }
      auto reason = trapped(around, workspace, entries[i]->q);
      if (!reason) {
        reasons.clear();
        remaining.erase(candidate);
        break;
      }
      reasons.emplace_back(i, *reason);
    }
    if (reasons.empty()) continue;
    for (const auto& [i, reason] : reasons) {
      report_.trapped.push_back({op.name, names[i], "departure",
                                 "no departure order lets it out: with the robots of " +
                                     listing(remaining, i) + " standing, " + reason});
    }
    break;
  }
  if (carrier) {
    const RobotConfiguration& q = entries[*carrier]->q;
    Surroundings around = with_obstacles(q);
    for (std::size_t j = 0; j < n; ++j) carry(around, q, parts[j]);
    if (auto reason = trapped(around, workspace, q)) {
      report_.trapped.push_back({op.name, names[*carrier], "departure", *reason});
    }
  }
}

}  // namespace

ReachabilityReport check_reachability(const scene::Problem& problem, const plan::PlanDocument& plan,
                                      const ReachabilityOptions& options,
                                      ReachabilityCache* cache) {
  return ReachabilityChecker(problem, plan, options, cache).run();
}

}  // namespace tenon::validate
