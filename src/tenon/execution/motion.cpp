#include "tenon/execution/motion.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>

#include "tenon/core/random.h"

namespace tenon::execution {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using robot::RobotConfiguration;

RobotConfiguration interpolate(const RobotConfiguration& a, const RobotConfiguration& b, double s) {
  RobotConfiguration q = a;
  q.base.x = a.base.x + s * (b.base.x - a.base.x);
  q.base.y = a.base.y + s * (b.base.y - a.base.y);
  q.base.yaw = wrap_angle(a.base.yaw + s * wrap_angle(b.base.yaw - a.base.yaw));
  for (int j = 0; j < a.arm.size; ++j) q.arm[j] = a.arm[j] + s * (b.arm[j] - a.arm[j]);
  q.gripper_opening = a.gripper_opening + s * (b.gripper_opening - a.gripper_opening);
  return q;
}

namespace {

// An even number of steps, twice what a step of twice the options' size needs: the states checked
// then include every state a check at twice the step (the validator's) visits along the segment,
// so that a grazing contact between two of the planner's samples cannot fall on one of the
// validator's.
int steps_between(const RobotConfiguration& a, const RobotConfiguration& b,
                  const MotionOptions& options) {
  double steps = std::hypot(b.base.x - a.base.x, b.base.y - a.base.y) / (2 * options.base_step);
  steps = std::max(steps, std::abs(wrap_angle(b.base.yaw - a.base.yaw)) / (2 * options.angle_step));
  for (int j = 0; j < a.arm.size; ++j) {
    steps = std::max(steps, std::abs(b.arm[j] - a.arm[j]) / (2 * options.angle_step));
  }
  return 2 * std::max(1, static_cast<int>(std::ceil(steps)));
}

}  // namespace

bool segment_free(const MotionChecker& checker, const RobotConfiguration& a,
                  const RobotConfiguration& b, const MotionOptions& options) {
  const int steps = steps_between(a, b, options);
  for (int k = 1; k <= steps; ++k) {
    if (!checker.free(interpolate(a, b, static_cast<double>(k) / steps))) return false;
  }
  return true;
}

namespace {

// Between OMPL's compound state (SE(2), then the arm joints) and a robot configuration.
// An arm on a fixed mount keeps `fixed_base` in every state: its SE(2) part is pinned there.
struct StateCodec {
  int joints = 0;
  double gripper_opening = 0.0;
  std::optional<PlanarPose> fixed_base;

  void to_state(const RobotConfiguration& q, ob::State* state) const {
    auto* compound = state->as<ob::CompoundState>();
    auto* se2 = compound->as<ob::SE2StateSpace::StateType>(0);
    se2->setXY(q.base.x, q.base.y);
    se2->setYaw(wrap_angle(q.base.yaw));
    auto* arm = compound->as<ob::RealVectorStateSpace::StateType>(1);
    for (int j = 0; j < joints; ++j) arm->values[j] = q.arm[j];
  }
  RobotConfiguration from_state(const ob::State* state) const {
    const auto* compound = state->as<ob::CompoundState>();
    const auto* se2 = compound->as<ob::SE2StateSpace::StateType>(0);
    const auto* arm = compound->as<ob::RealVectorStateSpace::StateType>(1);
    RobotConfiguration q;
    q.base = fixed_base ? *fixed_base : PlanarPose{se2->getX(), se2->getY(), se2->getYaw()};
    q.arm.size = joints;
    for (int j = 0; j < joints; ++j) q.arm[j] = arm->values[j];
    q.gripper_opening = gripper_opening;
    return q;
  }
};

// Uniform samples from a generator seeded per motion, not from OMPL's process-wide seed.
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, DriveArea area, std::vector<robot::JointLimit> limits,
                StateCodec codec, std::uint64_t seed)
      : ob::StateSampler(space),
        area_(area),
        limits_(std::move(limits)),
        codec_(codec),
        generator_(seed) {}

  void sampleUniform(ob::State* state) override {
    RobotConfiguration q;
    q.base = {generator_.uniform(area_.min_x, area_.max_x),
              generator_.uniform(area_.min_y, area_.max_y), generator_.uniform(-kPi, kPi)};
    if (codec_.fixed_base) q.base = *codec_.fixed_base;
    q.arm.size = codec_.joints;
    for (int j = 0; j < codec_.joints; ++j) {
      const auto& limit = limits_[static_cast<std::size_t>(j)];
      q.arm[j] = generator_.uniform(limit.lower, limit.upper);
    }
    codec_.to_state(q, state);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    sampleUniform(state);
    space_->interpolate(near, state, std::min(1.0, distance / space_->distance(near, state)),
                        state);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double deviation) override {
    sampleUniformNear(state, mean, deviation);
  }

 private:
  DriveArea area_;
  std::vector<robot::JointLimit> limits_;
  StateCodec codec_;
  Rng generator_;
};

// Checks a motion at the options' fine resolution, along interpolate()'s path, which is also how
// the executed path is read.
class FineMotionValidator : public ob::MotionValidator {
 public:
  FineMotionValidator(const ob::SpaceInformationPtr& si, const MotionChecker& checker,
                      StateCodec codec, const MotionOptions& options)
      : ob::MotionValidator(si), checker_(checker), codec_(codec), options_(options) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool free =
        segment_free(checker_, codec_.from_state(s1), codec_.from_state(s2), options_);
    (free ? valid_ : invalid_)++;
    return free;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const RobotConfiguration a = codec_.from_state(s1), b = codec_.from_state(s2);
    const int steps = steps_between(a, b, options_);
    for (int k = 1; k <= steps; ++k) {
      if (!checker_.free(interpolate(a, b, static_cast<double>(k) / steps))) {
        last_valid.second = static_cast<double>(k - 1) / steps;
        if (last_valid.first != nullptr) {
          codec_.to_state(interpolate(a, b, last_valid.second), last_valid.first);
        }
        invalid_++;
        return false;
      }
    }
    valid_++;
    return true;
  }

 private:
  const MotionChecker& checker_;
  StateCodec codec_;
  const MotionOptions& options_;
};

std::shared_ptr<ob::CompoundStateSpace> make_space(const robot::RobotModel& model,
                                                   const DriveArea& area) {
  auto se2 = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds floor(2);
  floor.setLow(0, area.min_x);
  floor.setHigh(0, area.max_x);
  floor.setLow(1, area.min_y);
  floor.setHigh(1, area.max_y);
  se2->setBounds(floor);
  const auto limits = model.joint_limits();
  auto arm = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(limits.size()));
  ob::RealVectorBounds joints(static_cast<unsigned>(limits.size()));
  for (std::size_t j = 0; j < limits.size(); ++j) {
    joints.setLow(static_cast<unsigned>(j), limits[j].lower);
    joints.setHigh(static_cast<unsigned>(j), limits[j].upper);
  }
  arm->setBounds(joints);
  auto space = std::make_shared<ob::CompoundStateSpace>();
  space->addSubspace(se2, 1.0);
  space->addSubspace(arm, 0.5);
  return space;
}

void shortcut(const MotionChecker& checker, std::vector<RobotConfiguration>& path,
              const MotionOptions& options) {
  Rng generator(options.seed ^ 0x9e3779b97f4a7c15ULL);
  for (int attempt = 0; attempt < options.shortcut_attempts && path.size() > 2; ++attempt) {
    std::size_t i = generator.index(path.size()), j = generator.index(path.size());
    if (i > j) std::swap(i, j);
    if (j < i + 2) continue;
    if (!segment_free(checker, path[i], path[j], options)) continue;
    path.erase(path.begin() + static_cast<std::ptrdiff_t>(i + 1),
               path.begin() + static_cast<std::ptrdiff_t>(j));
  }
}

MotionResult search(const MotionChecker& checker, const DriveArea& area,
                    const RobotConfiguration& from, const RobotConfiguration& to,
                    const MotionOptions& options) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const robot::RobotModel& model = checker.model();
  StateCodec codec{model.num_arm_joints(), from.gripper_opening, std::nullopt};
  DriveArea drive = area;
  if (!model.fixed_mounts().empty()) {
    // The base stays on its mount: the SE(2) bounds shrink to a sliver around it (OMPL needs
    // some extent) and every state decodes to the mount itself, so only the joints are searched.
    codec.fixed_base = from.base;
    constexpr double kSliver = 1e-6;
    drive = {from.base.x - kSliver, from.base.x + kSliver, from.base.y - kSliver,
             from.base.y + kSliver};
  }
  auto space = make_space(model, drive);
  const std::vector<robot::JointLimit> limits(model.joint_limits().begin(),
                                              model.joint_limits().end());
  space->setStateSamplerAllocator([drive, limits, codec, &options](const ob::StateSpace* s) {
    return std::make_shared<SeededSampler>(s, drive, limits, codec, options.seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      [&checker, codec](const ob::State* s) { return checker.free(codec.from_state(s)); });
  si->setMotionValidator(std::make_shared<FineMotionValidator>(si, checker, codec, options));
  si->setup();

  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  codec.to_state(from, start.get());
  codec.to_state(to, goal.get());
  problem->setStartAndGoalStates(start, goal);
  auto planner = std::make_shared<og::RRTConnect>(si);
  planner->setRange(options.range);
  planner->setProblemDefinition(problem);
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();
  planner->setup();

  MotionResult result;
  const std::size_t budget = options.iterations;
  const ob::PlannerTerminationCondition stop(
      [&result, budget] { return ++result.iterations > budget; });
  const ob::PlannerStatus status = planner->solve(stop);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.failure = "RRT-Connect found no path within " + std::to_string(budget) + " iterations";
    return result;
  }
  auto& path = *problem->getSolutionPath()->as<og::PathGeometric>();
  for (const ob::State* state : path.getStates()) result.path.push_back(codec.from_state(state));
  result.path.front() = from;  // exactly where the robot is and where it must end
  result.path.back() = to;
  shortcut(checker, result.path, options);
  return result;
}

}  // namespace

MotionResult plan_motion(const MotionChecker& checker, const DriveArea& area,
                         const RobotConfiguration& from, const RobotConfiguration& to_given,
                         const MotionOptions& options) {
  RobotConfiguration to = to_given;
  to.gripper_opening = from.gripper_opening;
  MotionResult result;
  if (!checker.model().fixed_mounts().empty() &&
      (std::abs(from.base.x - to.base.x) > 1e-9 || std::abs(from.base.y - to.base.y) > 1e-9 ||
       std::abs(wrap_angle(from.base.yaw - to.base.yaw)) > 1e-9)) {
    result.failure = "the goal is on another mount: an arm on a fixed mount cannot move its base";
    return result;
  }
  if (auto hit = checker.collision(from)) {
    result.failure = "the start collides: " + *hit;
    return result;
  }
  if (auto hit = checker.collision(to)) {
    result.failure = "the goal collides: " + *hit;
    return result;
  }
  if (segment_free(checker, from, to, options)) {
    result.path = {from, to};
    return result;
  }
  try {
    return search(checker, area, from, to, options);
  } catch (const ompl::Exception& error) {
    result.failure = std::string("OMPL: ") + error.what();
    return result;
  }
}

std::vector<double> time_path(const std::vector<RobotConfiguration>& path,
                              const robot::VelocityLimits& limits, double start) {
  std::vector<double> times;
  double t = start;
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (k > 0) {
      const auto& a = path[k - 1];
      const auto& b = path[k];
      // A base that does not move takes no time, even with no speed (an arm on a fixed mount).
      const double travel = std::hypot(b.base.x - a.base.x, b.base.y - a.base.y);
      const double turn = std::abs(wrap_angle(b.base.yaw - a.base.yaw));
      double duration = travel > 0.0 ? travel / limits.base_speed : 0.0;
      if (turn > 0.0) duration = std::max(duration, turn / limits.base_yaw_rate);
      for (int j = 0; j < a.arm.size; ++j) {
        duration = std::max(duration, std::abs(b.arm[j] - a.arm[j]) / limits.joint_speed[j]);
      }
      t += duration;
    }
    times.push_back(t);
  }
  return times;
}

}  // namespace tenon::execution
