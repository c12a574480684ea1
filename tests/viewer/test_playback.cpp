// Playing an execution in the viewer: the body poses the page gets are the robot model's own
// forward kinematics at the execution's waypoints, the page's interpolation between samples stays
// within the documented tolerance of it, the parts are attached to a gripper exactly between its
// grasp and release, and `tenon view --execution` refuses an execution of another problem or plan.
// The plan and the execution come from the real `tenon plan` and `tenon execute` on small_pair,
// whose plan without regrasps needs a hand-off (the plate is put down after its pick).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "cli/run_tenon.h"
#include "tenon/core/error.h"
#include "tenon/execution/execution_json.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/files.h"
#include "tenon/plan/plan_json.h"
#include "tenon/robot/robot_in_world.h"
#include "tenon/viewer/playback.h"
#include "tenon/viewer/scene_document.h"

namespace tenon::viewer {
namespace {

using Json = nlohmann::ordered_json;
using tenon::testing::run_tenon;
using tenon::testing::slurp;
using tenon::testing::TempFolder;

const std::string kSource = TENON_SOURCE_DIR;
const std::string kSmallPair = kSource + "/tests/data/small_pair.yaml";

struct Played {
  TempFolder folder;
  std::string plan_file, execution_file;
  scene::Problem problem;
  plan::PlanDocument plan;
  execution::ExecutionDocument execution;
  Json document;  // the scene document's "execution" entry
};

// `tenon plan` stopped on a regrasp target, then `tenon execute`, then the scene document.
std::unique_ptr<Played> play(const std::string& problem_file, int target_regrasps) {
  auto p = std::make_unique<Played>();
  p->plan_file = p->folder.file("plan.json");
  p->execution_file = p->folder.file("execution.json");
  const auto planned = run_tenon({"plan", problem_file, "--seed", "1", "--target-regrasps",
                                  std::to_string(target_regrasps), "--time-limit", "1000",
                                  "--quiet", "--out", p->plan_file});
  EXPECT_EQ(planned.exit_code, 0) << planned.err;
  const auto executed =
      run_tenon({"execute", problem_file, p->plan_file, "--out", p->execution_file});
  EXPECT_EQ(executed.exit_code, 0) << executed.err;
  p->problem = io::load_problem(problem_file);
  p->plan = plan::read_plan_file(p->plan_file);
  p->execution = execution::read_execution_file(p->execution_file);
  p->document =
      scene_document(p->problem, {.plan = &p->plan, .execution = &p->execution}).at("execution");
  return p;
}

const Played& small_pair() {
  static const std::unique_ptr<Played> made = play(kSmallPair, 0);
  return *made;
}

// The chair with one regrasp (a hand-off) and four robots; its execution takes a few seconds.
const Played& chair() {
  static const std::unique_ptr<Played> made = play(kSource + "/examples/chair.yaml", 1);
  return *made;
}

Pose pose_of(const Json& array, std::size_t offset = 0) {
  const Quat q(array.at(offset + 3).get<double>(), array.at(offset + 4).get<double>(),
               array.at(offset + 5).get<double>(), array.at(offset + 6).get<double>());
  return make_pose(Vec3(array.at(offset).get<double>(), array.at(offset + 1).get<double>(),
                        array.at(offset + 2).get<double>()),
                   q.normalized());
}

// The largest distance between where two poses put the corners of a box (in the body's frame):
// how far off anything drawn with them is.
double corner_gap(const Pose& a, const Pose& b, const geometry::Aabb& box) {
  double gap = (a.translation() - b.translation()).norm();
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 c(corner & 1 ? box.max.x() : box.min.x(), corner & 2 ? box.max.y() : box.min.y(),
                 corner & 4 ? box.max.z() : box.min.z());
    gap = std::max(gap, (a * c - b * c).norm());
  }
  return gap;
}

// What the page draws of robot r at sample k of the document: the world pose of every body, then
// the gripper frame, put together exactly as viewer.js does it.
struct DocumentRobot {
  const Json& execution;
  double floor;
  std::size_t bodies;

  const Json& samples(std::size_t r) const { return execution.at("robots").at(r).at("samples"); }
  std::size_t count(std::size_t r) const { return samples(r).at("t").size(); }
  double time(std::size_t r, std::size_t k) const { return samples(r).at("t").at(k).get<double>(); }
  PlanarPose base(std::size_t r, std::size_t k) const {
    const Json& base = samples(r).at("base");
    return {base.at(3 * k).get<double>(), base.at(3 * k + 1).get<double>(),
            base.at(3 * k + 2).get<double>()};
  }
  static Pose root(const PlanarPose& base, double floor) {
    return make_pose(Vec3(base.x, base.y, floor), rot_z(base.yaw));
  }
  // Relative poses (X_RB of every body, then X_RG) at sample k.
  std::vector<Pose> relative(std::size_t r, std::size_t k) const {
    const Json& frames = execution.at("frames");
    std::vector<Pose> result(bodies + 1, Pose::Identity());
    for (const Json& fixed : frames.at("fixed")) {
      result[fixed.at("body").get<std::size_t>()] = pose_of(fixed.at("X_RB"));
    }
    const Json& row = samples(r).at("poses").at(k);
    std::size_t slot = 0;
    for (const Json& b : frames.at("sampled"))
      result[b.get<std::size_t>()] = pose_of(row, 7 * slot++);
    const Json& gripper = frames.at("gripper");
    result[bodies] = gripper.at("body").is_null() ? pose_of(row, 7 * slot)
                                                  : result[gripper.at("body").get<std::size_t>()] *
                                                        pose_of(gripper.at("X_BG"));
    return result;
  }
  std::vector<Pose> world(std::size_t r, std::size_t k) const {
    std::vector<Pose> result = relative(r, k);
    for (Pose& X : result) X = root(base(r, k), floor) * X;
    return result;
  }
  // Between samples k and k + 1 at fraction s: the root as the file moves the base, every
  // relative pose by lerp and slerp.
  std::vector<Pose> between(std::size_t r, std::size_t k, double s) const {
    const PlanarPose a = base(r, k), b = base(r, k + 1);
    const PlanarPose at{a.x + s * (b.x - a.x), a.y + s * (b.y - a.y),
                        a.yaw + s * std::remainder(b.yaw - a.yaw, 2 * kPi)};
    const auto from = relative(r, k), to = relative(r, k + 1);
    std::vector<Pose> result;
    for (std::size_t i = 0; i < from.size(); ++i) {
      result.push_back(root(at, floor) * interpolate_pose(from[i], to[i], s));
    }
    return result;
  }
};

DocumentRobot drawn_robots(const Played& played) {
  return {played.document, played.problem.floor_height, played.problem.team.model->bodies().size()};
}

std::vector<Pose> forward_kinematics(const Played& played, const robot::RobotConfiguration& q) {
  const auto in_world =
      robot::RobotInWorld::on_floor(*played.problem.team.model, played.problem.floor_height);
  std::vector<Pose> X;
  in_world.body_poses(q, X);
  X.push_back(in_world.gripper_pose(q));
  return X;
}

TEST(ExecutionFile, ReadsBackWhatTheExecutionModuleWrote) {
  const Played& played = small_pair();
  EXPECT_EQ(execution::to_json_text(played.execution), slurp(played.execution_file));
  EXPECT_EQ(played.execution.robots.size(), 2U);
  EXPECT_GT(played.execution.makespan, 0.0);
}

void expect_samples_at_waypoints_are_forward_kinematics(const Played& played) {
  const DocumentRobot drawn = drawn_robots(played);
  const auto bodies = played.problem.team.model->bodies();
  for (std::size_t r = 0; r < played.execution.robots.size(); ++r) {
    const auto& waypoints = played.execution.robots[r].waypoints;
    std::size_t w = 0;
    for (std::size_t k = 0; k < drawn.count(r) && w < waypoints.size(); ++k) {
      if (std::abs(drawn.time(r, k) - waypoints[w].t) > 1e-6) continue;  // a sample in between
      const auto exact = forward_kinematics(played, waypoints[w].q);
      const auto given = drawn.world(r, k);
      for (std::size_t b = 0; b <= bodies.size(); ++b) {
        const std::string what = "robot " + std::to_string(r) + ", waypoint " + std::to_string(w) +
                                 ", " +
                                 (b < bodies.size() ? bodies[b].name : std::string("gripper"));
        // Rounded to 1e-6 in the document.
        EXPECT_LT((given[b].translation() - exact[b].translation()).norm(), 5e-6) << what;
        EXPECT_LT((given[b].linear() - exact[b].linear()).cwiseAbs().maxCoeff(), 5e-6) << what;
      }
      ++w;
    }
    EXPECT_EQ(w, waypoints.size()) << "robot " << r << ": a waypoint has no sample";
  }
}

void expect_interpolation_near_forward_kinematics(const Played& played) {
  const DocumentRobot drawn = drawn_robots(played);
  const Playback playback(played.problem, played.execution);
  const auto bodies = played.problem.team.model->bodies();
  const double tolerance = played.document.at("sampling").at("tolerance").get<double>();
  double worst = 0.0;
  std::size_t between_waypoints = 0;
  for (std::size_t r = 0; r < played.execution.robots.size(); ++r) {
    between_waypoints += drawn.count(r) - played.execution.robots[r].waypoints.size();
    for (std::size_t k = 0; k + 1 < drawn.count(r); ++k) {
      const double t0 = drawn.time(r, k), t1 = drawn.time(r, k + 1);
      if (!(t1 > t0)) continue;
      for (const double s : {0.1, 0.3, 0.6, 0.9}) {
        const auto exact = forward_kinematics(
            played, playback.configuration(static_cast<int>(r), t0 + s * (t1 - t0)));
        const auto given = drawn.between(r, k, s);
        for (std::size_t b = 0; b < bodies.size(); ++b) {
          worst = std::max(worst, corner_gap(given[b], exact[b], bodies[b].geometry.local_aabb()));
        }
      }
    }
  }
  // The sampler checks a quarter, a half and three quarters of each piece; between those the gap
  // may be a little larger, never much.
  EXPECT_LT(worst, 1.5 * tolerance) << "worst gap " << worst << " m";
  EXPECT_GT(between_waypoints, 0U) << "the arms turn: samples between waypoints are needed";
}

// Every part before its first grasp lies at its pick pose, stands still while nobody holds it,
// moves rigidly with the gripper of the robot that grasped its assembly until that robot lets go,
// and at every assembly operation sits at its planned place in the output.
void expect_parts_attached_between_grasp_and_release(const Played& played) {
  const scene::Problem& problem = played.problem;
  const Playback playback(problem, played.execution);
  const double end = played.execution.makespan;
  for (std::size_t p = 0; p < problem.parts.size(); ++p) {
    const PartId part(p);
    const std::string name = problem.parts[p].name;
    // The times at which its assembly was grasped or released, and by whom.
    std::vector<const execution::ExecutionEvent*> touching;
    for (const auto& event : played.execution.events) {
      if (event.kind == "assemble") continue;
      const auto& parts = problem.assembly(*problem.find_assembly(event.assembly)).parts;
      for (const auto& placed : parts) {
        if (placed.part == part) touching.push_back(&event);
      }
    }
    ASSERT_GE(touching.size(), 2U) << name << " is grasped and released";
    const auto& first = *touching.front();
    ASSERT_EQ(first.kind, "grasp") << name;
    const Pose lying = playback.part(part, 0.0).X_WP;
    for (const double t : {0.0, 0.5 * first.t, first.t - 1e-6}) {
      EXPECT_EQ(playback.part(part, t).holder, -1) << name << " at " << t;
      EXPECT_LT(translation_distance(playback.part(part, t).X_WP, lying), 1e-12) << name;
    }
    // Between consecutive events the holder does not change, and the part is fixed in its
    // gripper frame (or stands).
    for (std::size_t e = 0; e < touching.size(); ++e) {
      const double from = touching[e]->t;
      const double to = e + 1 < touching.size() ? touching[e + 1]->t : end;
      if (!(to > from)) continue;
      const auto at_start = playback.part(part, from);
      if (touching[e]->kind == "grasp") {
        EXPECT_EQ(at_start.holder, touching[e]->robot) << name << " right after its grasp";
      }
      for (const double s : {0.25, 0.5, 0.999}) {
        const double t = from + s * (to - from);
        const auto now = playback.part(part, t);
        EXPECT_EQ(now.holder, at_start.holder) << name << " at " << t;
        if (now.holder < 0) {
          EXPECT_LT(translation_distance(now.X_WP, at_start.X_WP), 1e-12) << name << " stands";
        } else {
          const Pose X_GP_start = playback.gripper_pose(now.holder, from).inverse() * at_start.X_WP;
          const Pose X_GP_now = playback.gripper_pose(now.holder, t).inverse() * now.X_WP;
          EXPECT_LT(translation_distance(X_GP_now, X_GP_start), 1e-9) << name << " in the gripper";
          EXPECT_LT(rotation_distance(X_GP_now, X_GP_start), 1e-9) << name << " in the gripper";
        }
      }
    }
    // Nothing jumps at a grasp or a release.
    for (const auto* event : touching) {
      EXPECT_LT(translation_distance(playback.part(part, event->t - 1e-9).X_WP,
                                     playback.part(part, event->t).X_WP),
                1e-6)
          << name << " at its " << event->kind << " at " << event->t;
    }
    EXPECT_EQ(playback.part(part, end).holder, -1) << name << " is let go at the end";
    EXPECT_EQ(touching.back()->kind, "release") << name;
  }
  // At each assembly its parts are where the operation puts them (up to the IK's precision).
  for (const auto& event : played.execution.events) {
    if (event.kind != "assemble") continue;
    const scene::Operation& op = problem.operation(*problem.find_operation(event.operation));
    for (const auto& placed : scene::operation_parts(problem, *problem.find_operation(op.name))) {
      const Pose here = playback.part(placed.part, event.t).X_WP;
      EXPECT_LT(translation_distance(here, placed.X_WP), 1e-6)
          << problem.part(placed.part).name << " at " << op.name;
      EXPECT_LT(rotation_distance(here, placed.X_WP), 1e-6) << problem.part(placed.part).name;
    }
  }
}

TEST(Playback, SamplesAtTheWaypointsAreTheModelsForwardKinematics) {
  expect_samples_at_waypoints_are_forward_kinematics(small_pair());
}

TEST(Playback, TheInterpolationBetweenSamplesStaysNearTheForwardKinematics) {
  expect_interpolation_near_forward_kinematics(small_pair());
}

TEST(Playback, GraspAndReleaseAttachAndDetachTheAssemblyAtTheirTimes) {
  expect_parts_attached_between_grasp_and_release(small_pair());
}

TEST(PlaybackSlow, TheChairsSamplesInterpolationAndParts) {
  const Played& played = chair();
  ASSERT_EQ(played.execution.robots.size(), 4U);
  expect_samples_at_waypoints_are_forward_kinematics(played);
  expect_interpolation_near_forward_kinematics(played);
  expect_parts_attached_between_grasp_and_release(played);
  // The page's growth stays bounded: the samples per waypoint, and the entry's size.
  const auto samples = played.document.at("sampling").at("samples").get<std::size_t>();
  std::size_t waypoints = 0;
  for (const auto& robot : played.execution.robots) waypoints += robot.waypoints.size();
  EXPECT_LT(samples, 20 * waypoints);
  EXPECT_LT(played.document.dump().size(), 1'500'000U);
}

TEST(Playback, TheHandOffPassesThePlateFromOneRobotToTheOther) {
  const Played& played = small_pair();
  const Playback playback(played.problem, played.execution);
  const PartId plate = *played.problem.find_part("plate");
  const execution::ExecutionEvent* taken = nullptr;
  for (const auto& event : played.execution.events) {
    if (event.kind == "grasp" && event.assembly == "plate" && event.operation == "join") {
      taken = &event;
    }
  }
  ASSERT_NE(taken, nullptr) << "the plan regrasps the plate by a hand-off";
  const int giver = playback.part(plate, taken->t - 1e-6).holder;
  EXPECT_GE(giver, 0);
  EXPECT_NE(giver, taken->robot);
  EXPECT_EQ(playback.part(plate, taken->t).holder, taken->robot);
  EXPECT_EQ(playback.part(plate, taken->t + 1e-3).holder, taken->robot);
}

// The document a page plays, and the CLI around it.
class ViewExecution : public ::testing::Test {
 protected:
  const Played& played = small_pair();
  TempFolder folder;

  // The execution file with `edit` applied, written to a file of its own.
  std::string edited(const std::function<void(Json&)>& edit) {
    Json file = Json::parse(slurp(played.execution_file));
    edit(file);
    const std::string path = folder.file("edited.json");
    std::ofstream(path) << file.dump(1);
    return path;
  }
  // `tenon view` with the execution: exit 2, the message names the file and `expected`, no page.
  void expect_refused(const std::string& execution_file, const std::string& expected) {
    const std::string page = folder.file("page.html");
    const auto run = run_tenon(
        {"view", kSmallPair, played.plan_file, "--execution", execution_file, "--out", page});
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_NE(run.err.find(execution_file), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(expected), std::string::npos) << "expected '" << expected << "' in\n"
                                                         << run.err;
    EXPECT_FALSE(std::filesystem::exists(page)) << "nothing is written";
  }
};

TEST_F(ViewExecution, WritesAPageThatHoldsTheExecution) {
  const std::string page = folder.file("page.html");
  const auto run = run_tenon(
      {"view", kSmallPair, played.plan_file, "--execution", played.execution_file, "--out", page});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string html = slurp(page);
  EXPECT_NE(html.find("\"execution\":{\"makespan\":"), std::string::npos);
  EXPECT_NE(html.find("id=\"time-slider\""), std::string::npos);
  EXPECT_EQ(played.document.at("robots").size(), 2U);
  EXPECT_EQ(played.document.at("events").size(), played.execution.events.size());
}

TEST_F(ViewExecution, RefusesAnotherTeamSize) {
  expect_refused(edited([](Json& f) { f["robots"].erase(1); }), "robots: the execution moves 1");
}

TEST_F(ViewExecution, RefusesAnOperationThePlanDoesNotHave) {
  expect_refused(edited([](Json& f) { f["events"][0]["operation"] = "pick_nothing"; }),
                 "events[0].operation: the problem has no operation 'pick_nothing'");
}

TEST_F(ViewExecution, RefusesAMakespanOtherThanTheEndOfTheLastPath) {
  expect_refused(edited([](Json& f) { f["makespan"] = f["makespan"].get<double>() + 5.0; }),
                 "makespan: is ");
}

TEST_F(ViewExecution, RefusesAnExecutionOfAnotherPlan) {
  expect_refused(edited([](Json& f) { f["plan"]["sha256"] = std::string(64, '0'); }),
                 "plan.sha256: the execution was made from a plan file with sha256 000");
}

TEST_F(ViewExecution, RefusesAnExecutionOfAnotherProblem) {
  expect_refused(edited([](Json& f) { f["problem"]["name"] = "chair"; }),
                 "problem.name: the execution is of problem 'chair', not 'small_pair'");
}

TEST_F(ViewExecution, RefusesAGraspThatIsNotThePlans) {
  expect_refused(edited([](Json& f) {
                   for (Json& event : f["events"]) {
                     if (event["kind"] == "grasp") {
                       event["grasp"]["index"] = event["grasp"]["index"].get<int>() + 1;
                       break;
                     }
                   }
                 }),
                 ".grasp: robot ");
}

TEST_F(ViewExecution, RefusesAFileThatIsNotAnExecution) {
  expect_refused(played.plan_file, "not a tenon execution file");
  const std::string broken = folder.file("broken.json");
  std::ofstream(broken) << "{\"format\": \"tenon-execution\", \"version\": 1";
  expect_refused(broken, "not valid JSON");
  expect_refused(edited([](Json& f) { f["robots"][0]["waypoints"][1].erase("joints"); }),
                 "$.robots[0].waypoints[1]: missing field 'joints'");
}

TEST_F(ViewExecution, NeedsThePlanItExecutes) {
  const std::string page = folder.file("page.html");
  const auto run =
      run_tenon({"view", kSmallPair, "--execution", played.execution_file, "--out", page});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("played with the plan it executes"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(page));
}

}  // namespace
}  // namespace tenon::viewer
