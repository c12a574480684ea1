#include "tenon/viewer/playback.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "tenon/core/error.h"
#include "tenon/viewer/scene_document.h"

namespace tenon::viewer {
namespace {

using Json = nlohmann::ordered_json;
using execution::ExecutionDocument;
using execution::ExecutionEvent;
using robot::RobotConfiguration;

[[noreturn]] void refuse(const std::string& field, const std::string& what) {
  throw Error(field + ": " + what + "; write the execution of this plan with `tenon execute`",
              ErrorKind::kInput);
}

std::string seconds(double t) {
  std::ostringstream text;
  text << t << " s";
  return text.str();
}

// Linear in x, y, the joints and the opening; the yaw along the shorter arc (the file's
// semantics).
RobotConfiguration between(const RobotConfiguration& a, const RobotConfiguration& b, double s) {
  RobotConfiguration q = a;
  const double turn = std::remainder(b.base.yaw - a.base.yaw, 2 * kPi);
  q.base = {a.base.x + s * (b.base.x - a.base.x), a.base.y + s * (b.base.y - a.base.y),
            a.base.yaw + s * turn};
  for (int j = 0; j < a.arm.size; ++j) q.arm[j] = a.arm[j] + s * (b.arm[j] - a.arm[j]);
  q.gripper_opening = a.gripper_opening + s * (b.gripper_opening - a.gripper_opening);
  return q;
}

bool same_configuration(const RobotConfiguration& a, const RobotConfiguration& b) {
  if (a.base.x != b.base.x || a.base.y != b.base.y || a.base.yaw != b.base.yaw ||
      a.gripper_opening != b.gripper_opening || a.arm.size != b.arm.size) {
    return false;
  }
  for (int j = 0; j < a.arm.size; ++j) {
    if (a.arm[j] != b.arm[j]) return false;
  }
  return true;
}

// The input of `operation` whose assembly is `assembly`, or -1.
int input_index(const scene::Problem& problem, const scene::Operation& operation,
                const std::string& assembly) {
  for (std::size_t i = 0; i < operation.inputs.size(); ++i) {
    if (problem.assembly(operation.inputs[i].assembly).name == assembly) return static_cast<int>(i);
  }
  return -1;
}

void check_identity(const scene::Problem& problem, const plan::PlanDocument& plan,
                    const ExecutionDocument& execution, const std::string& plan_sha256) {
  if (execution.problem_name != problem.name) {
    refuse("problem.name", "the execution is of problem '" + execution.problem_name + "', not '" +
                               problem.name + "'");
  }
  if (!plan.problem_sha256.empty() && execution.problem_sha256 != plan.problem_sha256) {
    refuse("problem.sha256", "the execution was made for a problem file with sha256 " +
                                 execution.problem_sha256 + ", the plan for one with " +
                                 plan.problem_sha256);
  }
  if (!plan_sha256.empty() && execution.plan_sha256 != plan_sha256) {
    refuse("plan.sha256", "the execution was made from a plan file with sha256 " +
                              execution.plan_sha256 + ", this plan file's is " + plan_sha256);
  }
}

// Robots, their waypoints and the makespan.
void check_tracks(const scene::Problem& problem, const ExecutionDocument& execution) {
  if (static_cast<int>(execution.robots.size()) != problem.team.count) {
    refuse("robots", "the execution moves " + std::to_string(execution.robots.size()) +
                         " robots, the problem's team has " + std::to_string(problem.team.count));
  }
  const int joints = problem.team.model->num_arm_joints();
  double last = 0.0;
  for (std::size_t r = 0; r < execution.robots.size(); ++r) {
    const auto& waypoints = execution.robots[r].waypoints;
    for (std::size_t k = 0; k < waypoints.size(); ++k) {
      const std::string field =
          "robots[" + std::to_string(r) + "].waypoints[" + std::to_string(k) + "]";
      if (waypoints[k].q.arm.size != joints) {
        refuse(field + ".joints", std::to_string(waypoints[k].q.arm.size) +
                                      " joint values, the robot '" + problem.team.model_name +
                                      "' has " + std::to_string(joints));
      }
      if (k == 0 && waypoints[k].t != 0.0) {
        refuse(field + ".t", "the first waypoint is at " + seconds(waypoints[k].t) + ", not 0 s");
      }
      if (k > 0 && waypoints[k].t < waypoints[k - 1].t) {
        refuse(field + ".t", "goes back in time, to " + seconds(waypoints[k].t) + " from " +
                                 seconds(waypoints[k - 1].t));
      }
    }
    last = std::max(last, waypoints.back().t);
  }
  const double slack = 1e-9 * std::max(1.0, execution.makespan);
  if (std::abs(execution.makespan - last) > slack) {
    refuse("makespan",
           "is " + seconds(execution.makespan) + ", but the last path ends at " + seconds(last));
  }
}

void check_events(const scene::Problem& problem, const plan::PlanDocument& plan,
                  const ExecutionDocument& execution) {
  const double slack = 1e-9 * std::max(1.0, execution.makespan);
  std::map<std::string, int> assembled;
  double previous = 0.0;
  for (std::size_t e = 0; e < execution.events.size(); ++e) {
    const ExecutionEvent& event = execution.events[e];
    const std::string field = "events[" + std::to_string(e) + "]";
    if (event.t < previous || event.t < 0.0 || event.t > execution.makespan + slack) {
      refuse(field + ".t", "at " + seconds(event.t) + ", out of time order or outside 0 s to the " +
                               "makespan " + seconds(execution.makespan));
    }
    previous = event.t;
    const auto operation = problem.find_operation(event.operation);
    if (!operation) {
      refuse(field + ".operation", "the problem has no operation '" + event.operation + "'");
    }
    if (!problem.find_assembly(event.assembly)) {
      refuse(field + ".assembly", "the problem has no assembly '" + event.assembly + "'");
    }
    const scene::Operation& op = problem.operation(*operation);
    if (event.kind == "assemble") {
      if (problem.assembly(op.output).name != event.assembly) {
        refuse(field + ".assembly", "operation '" + op.name + "' makes '" +
                                        problem.assembly(op.output).name + "', not '" +
                                        event.assembly + "'");
      }
      ++assembled[op.name];
      continue;
    }
    if (event.robot < 0 || event.robot >= problem.team.count) {
      refuse(field + ".robot", "robot " + std::to_string(event.robot) + " is not one of the " +
                                   std::to_string(problem.team.count) + " robots");
    }
    const int input = input_index(problem, op, event.input);
    if (input < 0) {
      refuse(field + ".input",
             "'" + event.input + "' is not an input of operation '" + op.name + "'");
    }
    if (event.kind != "grasp") continue;
    const plan::PlannedInput& planned =
        plan.operations[operation->index()].inputs[static_cast<std::size_t>(input)];
    if (event.part != planned.part || event.grasp_index != planned.grasp_index.value()) {
      refuse(field + ".grasp", "robot " + std::to_string(event.robot) + " grasps part '" +
                                   event.part + "' by grasp " + std::to_string(event.grasp_index) +
                                   "; the plan grasps input '" + event.input + "' of '" + op.name +
                                   "' by part '" + planned.part + "', grasp " +
                                   std::to_string(planned.grasp_index.value()));
    }
  }
  for (const auto& operation : problem.operations) {
    const int count = assembled[operation.name];
    if (count != 1) {
      refuse("events", "operation '" + operation.name + "' is assembled " + std::to_string(count) +
                           " times, not once");
    }
  }
}

void check_motions(const scene::Problem& problem, const ExecutionDocument& execution) {
  for (std::size_t m = 0; m < execution.motions.size(); ++m) {
    const auto& motion = execution.motions[m];
    const std::string field = "motions[" + std::to_string(m) + "]";
    if (motion.robot < 0 || motion.robot >= problem.team.count) {
      refuse(field + ".robot", "robot " + std::to_string(motion.robot) + " is not one of the " +
                                   std::to_string(problem.team.count) + " robots");
    }
    if (!problem.find_operation(motion.operation)) {
      refuse(field + ".operation", "the problem has no operation '" + motion.operation + "'");
    }
    if (!problem.find_assembly(motion.input)) {
      refuse(field + ".input", "the problem has no assembly '" + motion.input + "'");
    }
  }
}

double rotation_angle(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// The farthest corner of a box in its own frame from that frame's origin.
double reach_of(const geometry::Aabb& box) {
  if (box.empty()) return 0.0;
  return box.min.cwiseAbs().cwiseMax(box.max.cwiseAbs()).norm();
}

// Rounded to 1e-6 for the page. Divided rather than multiplied by the step, so that the double is
// the one nearest the decimal and prints as its few digits.
double rounded(double value) {
  return std::round(value * 1e6) / 1e6;
}

void append_compact_pose(Json& out, const Pose& X) {
  Quat q(X.linear());
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // one sign, so that the text is shorter and stable
  const Vec3 p = X.translation();
  for (int k = 0; k < 3; ++k) out.push_back(rounded(p[k]));
  for (const double c : {q.w(), q.x(), q.y(), q.z()}) out.push_back(rounded(c));
}

Json compact_pose(const Pose& X) {
  Json out = Json::array();
  append_compact_pose(out, X);
  return out;
}

bool same_pose(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm() <= 1e-9 &&
         (a.linear() - b.linear()).cwiseAbs().maxCoeff() <= 1e-9;
}

}  // namespace

void check_execution_fits(const scene::Problem& problem, const plan::PlanDocument& plan,
                          const ExecutionDocument& execution, const std::string& plan_sha256) {
  check_identity(problem, plan, execution, plan_sha256);
  check_tracks(problem, execution);
  check_events(problem, plan, execution);
  check_motions(problem, execution);
}

Pose interpolate_pose(const Pose& a, const Pose& b, double s) {
  const Quat qa(a.linear()), qb(b.linear());
  return make_pose(a.translation() + s * (b.translation() - a.translation()), qa.slerp(s, qb));
}

Playback::Playback(const scene::Problem& problem, const ExecutionDocument& execution)
    : problem_(&problem),
      execution_(&execution),
      in_world_(robot::RobotInWorld::on_floor(*problem.team.model, problem.floor_height)),
      phases_(problem.parts.size()) {
  for (const auto& body : problem.team.model->bodies()) {
    body_reach_.push_back(reach_of(body.geometry.local_aabb()));
  }
  for (const auto& assembly : problem.assemblies) {
    geometry::Aabb box;
    for (const auto& placed : assembly.parts) {
      box.extend(problem.part(placed.part).body.local_aabb().transformed(placed.X_AP));
    }
    assembly_reach_.push_back(box.empty() ? 0.0 : (box.max - box.min).norm());
  }
  // Where the execution starts: every input no operation produces lies at its place (a part at
  // its pick pose), as the execution planner and the validator place them.
  for (const auto& [operation, index] : scene::unproduced_inputs(problem)) {
    const scene::Operation& op = problem.operation(operation);
    const scene::OperationInput& input = op.input(index);
    for (const auto& placed : problem.assembly(input.assembly).parts) {
      PartPhase phase;
      phase.X_WP = op.X_WO * input.X_OI * placed.X_AP;
      phase.assembly = static_cast<int>(input.assembly.index());
      phases_[placed.part.index()] = {phase};
    }
  }
  for (const ExecutionEvent& event : execution.events) apply(event);
}

RobotConfiguration Playback::configuration(int robot, double t) const {
  const auto& waypoints = execution_->robots[static_cast<std::size_t>(robot)].waypoints;
  const auto after = std::upper_bound(waypoints.begin(), waypoints.end(), t,
                                      [](double time, const auto& w) { return time < w.t; });
  if (after == waypoints.begin()) return waypoints.front().q;
  if (after == waypoints.end()) return waypoints.back().q;
  const auto& a = *(after - 1);
  const auto& b = *after;
  return between(a.q, b.q, (t - a.t) / (b.t - a.t));
}

std::vector<Pose> Playback::body_poses(int robot, double t) const {
  std::vector<Pose> X_WB;
  in_world_.body_poses(configuration(robot, t), X_WB);
  return X_WB;
}

Pose Playback::gripper_pose(int robot, double t) const {
  return in_world_.gripper_pose(configuration(robot, t));
}

Pose Playback::root_pose(const PlanarPose& base) const {
  return make_pose(Vec3(base.x, base.y, problem_->floor_height), rot_z(base.yaw));
}

std::vector<Pose> Playback::frames(const RobotConfiguration& q) const {
  std::vector<Pose> result;
  in_world_.body_poses(q, result);
  result.push_back(in_world_.gripper_pose(q));
  const Pose X_RW = root_pose(q.base).inverse();
  for (Pose& X : result) X = X_RW * X;
  return result;
}

double Playback::frames_gap(const std::vector<Pose>& a, const std::vector<Pose>& b,
                            double carried_reach) const {
  double gap = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double reach = k < body_reach_.size() ? body_reach_[k] : carried_reach;
    gap = std::max(
        gap, (a[k].translation() - b[k].translation()).norm() + reach * rotation_angle(a[k], b[k]));
  }
  return gap;
}

Playback::PartAt Playback::part(PartId part, double t) const {
  const auto& phases = phases_[part.index()];
  if (phases.empty()) return {};
  auto after = std::upper_bound(phases.begin(), phases.end(), t,
                                [](double time, const PartPhase& phase) { return time < phase.t; });
  const PartPhase& phase = after == phases.begin() ? phases.front() : *(after - 1);
  if (phase.holder < 0) return {-1, phase.X_WP, phase.assembly};
  return {phase.holder, gripper_pose(phase.holder, t) * phase.X_GP, phase.assembly};
}

void Playback::begin_phase(PartId part, double t, int holder, int assembly) {
  const PartAt now = this->part(part, t);
  PartPhase phase;
  phase.t = t;
  phase.holder = holder;
  phase.X_WP = now.X_WP;
  phase.assembly = assembly;
  if (holder >= 0) phase.X_GP = gripper_pose(holder, t).inverse() * now.X_WP;
  phases_[part.index()].push_back(phase);
}

void Playback::apply(const ExecutionEvent& event) {
  const scene::Assembly& assembly = problem_->assembly(*problem_->find_assembly(event.assembly));
  const int assembly_index = static_cast<int>(problem_->find_assembly(event.assembly)->index());
  if (event.kind == "assemble") {
    for (const auto& placed : assembly.parts) {
      begin_phase(placed.part, event.t, part(placed.part, event.t).holder, assembly_index);
    }
    return;
  }
  if (event.kind == "grasp") {
    for (const auto& placed : assembly.parts) {
      begin_phase(placed.part, event.t, event.robot, part(placed.part, event.t).assembly);
    }
    return;
  }
  // A release: what the robot let go of stays with another robot holding the same assembly, if
  // one does, and else stands.
  int other = -1;
  for (const auto& placed : assembly.parts) {
    const int holder = part(placed.part, event.t).holder;
    if (holder >= 0 && holder != event.robot) other = holder;
  }
  for (const auto& placed : assembly.parts) {
    const PartAt now = part(placed.part, event.t);
    if (now.holder == event.robot) begin_phase(placed.part, event.t, other, now.assembly);
  }
}

double Playback::carried_reach(int robot, double t) const {
  double reach = 0.0;
  for (std::size_t p = 0; p < phases_.size(); ++p) {
    const PartAt at = part(PartId(p), t);
    if (at.holder == robot && at.assembly >= 0) {
      reach = std::max(reach, assembly_reach_[static_cast<std::size_t>(at.assembly)]);
    }
  }
  return reach;
}

double Playback::pieces_gap(const Sample& a, const Sample& b, int n, double carried_reach) const {
  double worst = 0.0;
  std::vector<Pose> from = frames(a.q);
  for (int k = 0; k < n; ++k) {
    const double s0 = static_cast<double>(k) / n, s1 = static_cast<double>(k + 1) / n;
    const std::vector<Pose> to = frames(between(a.q, b.q, s1));
    for (const double f : {0.25, 0.5, 0.75}) {
      const std::vector<Pose> exact = frames(between(a.q, b.q, s0 + f * (s1 - s0)));
      std::vector<Pose> drawn;
      for (std::size_t i = 0; i < exact.size(); ++i) {
        drawn.push_back(interpolate_pose(from[i], to[i], f));
      }
      worst = std::max(worst, frames_gap(drawn, exact, carried_reach));
    }
    from = to;
  }
  return worst;
}

std::vector<Playback::Sample> Playback::samples(int robot, double tolerance) const {
  constexpr int kMaxPieces = 4096;
  const auto& waypoints = execution_->robots[static_cast<std::size_t>(robot)].waypoints;
  std::vector<Sample> result;
  for (std::size_t k = 0; k < waypoints.size(); ++k) {
    const Sample here{waypoints[k].t, waypoints[k].q};
    result.push_back(here);
    if (k + 1 == waypoints.size()) break;
    const Sample next{waypoints[k + 1].t, waypoints[k + 1].q};
    if (!(next.t > here.t) || same_configuration(here.q, next.q)) continue;
    // What it carries does not change between two waypoints: events happen at waypoints.
    const double reach = carried_reach(robot, 0.5 * (here.t + next.t));
    const double whole = pieces_gap(here, next, 1, reach);
    if (whole <= tolerance) continue;
    // The gap shrinks about as the square of the piece, so that guess is close; then more until
    // it holds.
    int n = std::min(kMaxPieces, static_cast<int>(std::ceil(std::sqrt(whole / tolerance))));
    while (n < kMaxPieces && pieces_gap(here, next, n, reach) > tolerance) {
      n = std::min(kMaxPieces, std::max(n + 1, static_cast<int>(std::ceil(n * 1.15))));
    }
    for (int piece = 1; piece < n; ++piece) {
      const double s = static_cast<double>(piece) / n;
      result.push_back({here.t + s * (next.t - here.t), between(here.q, next.q, s)});
    }
  }
  return result;
}

// Which bodies the page gets once (their pose relative to the root never changes) and which at
// every sample, and whether the gripper frame is fixed to a body.
struct FrameLayout {
  std::vector<int> sampled;                 // bodies
  std::vector<std::pair<int, Pose>> fixed;  // body, X_RB
  int gripper_body = -1;                    // -1: the gripper frame is sampled
  Pose X_BG = Pose::Identity();
};

FrameLayout frame_layout(const std::vector<std::vector<std::vector<Pose>>>& frames,
                         std::size_t body_count) {
  FrameLayout layout;
  const std::vector<Pose>* first = nullptr;
  for (const auto& robot : frames) {
    if (!robot.empty()) first = &robot.front();
  }
  const auto constant = [&](const auto& relation) {
    for (const auto& robot : frames) {
      for (const auto& sample : robot) {
        if (!same_pose(relation(sample), relation(*first))) return false;
      }
    }
    return true;
  };
  for (std::size_t b = 0; b < body_count; ++b) {
    if (first && constant([b](const std::vector<Pose>& f) { return f[b]; })) {
      layout.fixed.emplace_back(static_cast<int>(b), (*first)[b]);
    } else {
      layout.sampled.push_back(static_cast<int>(b));
    }
  }
  for (std::size_t b = 0; b < body_count && first && layout.gripper_body < 0; ++b) {
    const auto X_BG = [b, body_count](const std::vector<Pose>& f) {
      return f[b].inverse() * f[body_count];
    };
    if (constant(X_BG)) {
      layout.gripper_body = static_cast<int>(b);
      layout.X_BG = X_BG(*first);
    }
  }
  return layout;
}

Json playback_json(const scene::Problem& problem, const ExecutionDocument& execution,
                   const PlaybackOptions& options) {
  const Playback playback(problem, execution);
  const std::size_t body_count = problem.team.model->bodies().size();
  std::vector<std::vector<Playback::Sample>> samples;
  std::vector<std::vector<std::vector<Pose>>> frames;
  std::size_t sample_count = 0;
  for (int r = 0; r < playback.robot_count(); ++r) {
    samples.push_back(playback.samples(r, options.tolerance));
    frames.emplace_back();
    for (const auto& sample : samples.back()) frames.back().push_back(playback.frames(sample.q));
    sample_count += samples.back().size();
  }
  const FrameLayout layout = frame_layout(frames, body_count);
  Json robots = Json::array();
  for (int r = 0; r < playback.robot_count(); ++r) {
    const auto& track = execution.robots[static_cast<std::size_t>(r)];
    Json waypoints = Json::array();
    for (const auto& waypoint : track.waypoints) {
      Json row = {waypoint.t, waypoint.q.base.x, waypoint.q.base.y, waypoint.q.base.yaw};
      for (int j = 0; j < waypoint.q.arm.size; ++j) row.push_back(waypoint.q.arm[j]);
      row.push_back(waypoint.q.gripper_opening);
      waypoints.push_back(std::move(row));
    }
    Json times = Json::array(), bases = Json::array(), poses = Json::array();
    for (std::size_t k = 0; k < samples[static_cast<std::size_t>(r)].size(); ++k) {
      const auto& sample = samples[static_cast<std::size_t>(r)][k];
      const auto& sample_frames = frames[static_cast<std::size_t>(r)][k];
      times.push_back(rounded(sample.t));
      for (const double value : {sample.q.base.x, sample.q.base.y, sample.q.base.yaw}) {
        bases.push_back(rounded(value));
      }
      Json row = Json::array();
      for (const int b : layout.sampled) {
        append_compact_pose(row, sample_frames[static_cast<std::size_t>(b)]);
      }
      if (layout.gripper_body < 0) append_compact_pose(row, sample_frames.back());
      poses.push_back(std::move(row));
    }
    robots.push_back(
        {{"start", {{"x", track.start.x}, {"y", track.start.y}, {"yaw", track.start.yaw}}},
         {"waypoints", std::move(waypoints)},
         {"samples",
          {{"t", std::move(times)}, {"base", std::move(bases)}, {"poses", std::move(poses)}}}});
  }
  Json sampled = Json::array(), fixed = Json::array();
  for (const int b : layout.sampled) sampled.push_back(b);
  for (const auto& [b, X_RB] : layout.fixed)
    fixed.push_back({{"body", b}, {"X_RB", compact_pose(X_RB)}});
  Json gripper = layout.gripper_body >= 0
                     ? Json{{"body", layout.gripper_body}, {"X_BG", compact_pose(layout.X_BG)}}
                     : Json{{"body", nullptr}};
  Json parts = Json::array();
  for (std::size_t p = 0; p < problem.parts.size(); ++p) {
    Json phases = Json::array();
    for (const auto& phase : playback.part_phases(PartId(p))) {
      Json entry = {{"t", phase.t}, {"assembly", phase.assembly}};
      if (phase.holder >= 0) {
        entry["holder"] = phase.holder;
        entry["X_GP"] = compact_pose(phase.X_GP);
      } else {
        entry["holder"] = nullptr;
      }
      entry["X_WP"] = compact_pose(phase.X_WP);
      phases.push_back(std::move(entry));
    }
    parts.push_back(std::move(phases));
  }
  Json events = Json::array();
  for (const auto& event : execution.events) {
    const OperationId operation = *problem.find_operation(event.operation);
    const int input = event.kind == "assemble"
                          ? -1
                          : input_index(problem, problem.operation(operation), event.input);
    events.push_back({{"t", event.t},
                      {"kind", event.kind},
                      {"robot", event.robot >= 0 ? Json(event.robot) : Json(nullptr)},
                      {"operation", operation.value()},
                      {"input", input >= 0 ? Json(input) : Json(nullptr)},
                      {"assembly", problem.find_assembly(event.assembly)->value()}});
  }
  Json motions = Json::array();
  int unplanned = 0;
  for (const auto& motion : execution.motions) {
    Json entry = {{"robot", motion.robot},
                  {"purpose", motion.purpose},
                  {"operation", problem.find_operation(motion.operation)->value()},
                  {"assembly", problem.find_assembly(motion.input)->value()},
                  {"start", motion.start_time},
                  {"end", motion.end_time},
                  {"planned", motion.planned}};
    if (!motion.planned) {
      entry["reason"] = motion.reason;
      ++unplanned;
    }
    motions.push_back(std::move(entry));
  }
  return {{"makespan", execution.makespan},
          {"seed", execution.seed},
          {"semantics", execution::kSemantics},
          {"unplanned", unplanned},
          {"sampling", {{"tolerance", options.tolerance}, {"samples", sample_count}}},
          {"frames",
           {{"sampled", std::move(sampled)},
            {"fixed", std::move(fixed)},
            {"gripper", std::move(gripper)}}},
          {"robots", std::move(robots)},
          {"parts", std::move(parts)},
          {"events", std::move(events)},
          {"motions", std::move(motions)}};
}

}  // namespace tenon::viewer
