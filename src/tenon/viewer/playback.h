#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "tenon/core/math.h"
#include "tenon/execution/execute.h"
#include "tenon/plan/plan_document.h"
#include "tenon/robot/robot_in_world.h"
#include "tenon/scene/problem.h"

namespace tenon::viewer {

// Playing an execution file (docs/execution-format.md) in the viewer: where every robot and every
// part is at any time t, and the samples of the robots' body poses the page interpolates.

// Refuses (Error of kind ErrorKind::kInput, naming the field at fault) an execution that was not
// made for this problem and plan: another problem or plan (by name and SHA-256, when
// `plan_sha256`, the plan file's, is given), another team size or arm, times that go back or lie
// past the makespan, a makespan other than the end of the last path, events or motions naming
// operations, inputs, assemblies, robots or grasps that are not the plan's, or an operation never
// assembled.
void check_execution_fits(const scene::Problem& problem, const plan::PlanDocument& plan,
                          const execution::ExecutionDocument& execution,
                          const std::string& plan_sha256 = {});

// Where everything is during an execution, by the file's semantics: between consecutive waypoints
// x, y, the joints and the gripper opening move linearly and the yaw along the shorter arc; a
// robot stands at its last waypoint after it (and at its first before it). A part lies where it
// lies until a robot grasps an assembly holding it; from then on it is fixed in that robot's
// gripper frame, until that robot releases it. A part released while another robot still holds
// its assembly (the inputs of an operation, or a hand-off) stays with that robot; else it stands
// where it was let go. The part's pose at a grasp is where it is at that time, so that nothing
// jumps. Assumes check_execution_fits passed. Refers to the problem and the execution, which
// must outlive it.
class Playback {
 public:
  Playback(const scene::Problem& problem, const execution::ExecutionDocument& execution);

  [[nodiscard]] int robot_count() const { return static_cast<int>(execution_->robots.size()); }
  [[nodiscard]] robot::RobotConfiguration configuration(int robot, double t) const;
  // Forward kinematics of the robot model at configuration(robot, t), on the problem's floor.
  [[nodiscard]] std::vector<Pose> body_poses(int robot, double t) const;
  [[nodiscard]] Pose gripper_pose(int robot, double t) const;

  // A part from time `t` on, until its next phase: held by `holder` (X_GP fixed in its gripper
  // frame) or standing at X_WP (holder -1); `assembly`: what it is part of (an index into
  // problem.assemblies), its colour on the page.
  struct PartPhase {
    double t = 0.0;
    int holder = -1;
    Pose X_GP = Pose::Identity();
    Pose X_WP = Pose::Identity();
    int assembly = -1;
  };
  [[nodiscard]] const std::vector<PartPhase>& part_phases(PartId part) const {
    return phases_[part.index()];
  }
  // The part's world pose and holder at time t (the last phase that began at or before t).
  struct PartAt {
    int holder = -1;
    Pose X_WP = Pose::Identity();
    int assembly = -1;
  };
  [[nodiscard]] PartAt part(PartId part, double t) const;

  // A sample of the robot's path for the page: its configuration at time t.
  struct Sample {
    double t = 0.0;
    robot::RobotConfiguration q;
  };
  // The samples at which the page gets robot `robot`'s body poses: every waypoint (both of two at
  // one time, which differ in the gripper opening), and between two waypoints that differ, evenly
  // spaced, the fewest (4096 at most) that keep the page's interpolation of every body pose (lerp
  // of positions, slerp of rotations) within `tolerance` of the model's forward kinematics,
  // checked at a quarter, a half and three quarters of every interval (frames_gap).
  [[nodiscard]] std::vector<Sample> samples(int robot, double tolerance) const;

  // What the page draws of a robot at q, relative to the robot's root frame R at q (the base's
  // planar pose on the floor: root_pose(q.base)): the pose X_RB of every body (model.bodies()
  // order), then the gripper frame X_RG. Relative to R so that the bodies carried by the base
  // keep one pose, and the base's motion, which the page interpolates exactly (x, y linearly, the
  // yaw about the vertical), needs no samples of its own.
  [[nodiscard]] std::vector<Pose> frames(const robot::RobotConfiguration& q) const;
  [[nodiscard]] Pose root_pose(const PlanarPose& base) const;

  // The largest gap between two such lists, frame by frame: the translation gap plus the rotation
  // angle times the frame's reach (for a body, the farthest point of its geometry from its origin;
  // for the gripper frame, `carried_reach`: the size of what it carries, 0 for nothing), so that
  // it bounds how far any point drawn is off.
  [[nodiscard]] double frames_gap(const std::vector<Pose>& a, const std::vector<Pose>& b,
                                  double carried_reach) const;
  // The size (its bounding box's diagonal) of what robot `robot` carries at time t; 0 for nothing.
  [[nodiscard]] double carried_reach(int robot, double t) const;

 private:
  void apply(const execution::ExecutionEvent& event);
  void begin_phase(PartId part, double t, int holder, int assembly);
  // The largest interpolation gap over the n even pieces from a to b.
  double pieces_gap(const Sample& a, const Sample& b, int n, double carried_reach) const;

  const scene::Problem* problem_;
  const execution::ExecutionDocument* execution_;
  robot::RobotInWorld in_world_;
  std::vector<double> body_reach_;  // per body: the farthest point of its geometry from its origin
  std::vector<double> assembly_reach_;  // per assembly: its bounding box's diagonal
  std::vector<std::vector<PartPhase>> phases_;
};

// Interpolates two poses as the page does: positions linearly, rotations by slerp.
Pose interpolate_pose(const Pose& a, const Pose& b, double s);

// The `execution` entry of the scene document (docs/viewer.md): the samples, the parts' phases, the
// events and the motions. Sampled poses are rounded to 1e-6 (m, and quaternion components), far
// below what the eye sees; a body whose pose relative to the root frame never changes is given
// once, and so is the gripper frame when it is fixed to a body.
struct PlaybackOptions {
  double tolerance = 1e-3;  // m, see Playback::sample_times
};
nlohmann::ordered_json playback_json(const scene::Problem& problem,
                                     const execution::ExecutionDocument& execution,
                                     const PlaybackOptions& options = {});

}  // namespace tenon::viewer
