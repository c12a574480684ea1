#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "tenon/core/random.h"
#include "tenon/robot/youbot.h"

namespace {

using namespace tenon;
using namespace tenon::robot;

JointVector random_joints(const RobotModel& robot, Rng& rng) {
  JointVector q;
  q.size = robot.num_arm_joints();
  const auto limits = robot.joint_limits();
  for (int i = 0; i < q.size; ++i) {
    q[i] = rng.uniform(limits[static_cast<std::size_t>(i)].lower,
                       limits[static_cast<std::size_t>(i)].upper);
  }
  return q;
}

struct Targets {
  std::vector<Pose> X_WG;
  std::vector<PlanarPose> bases;
  std::vector<JointVector> arms;
};

Targets make_targets(const RobotModel& robot, bool vertical, int count) {
  Rng rng(1234);
  Targets targets;
  while (static_cast<int>(targets.X_WG.size()) < count) {
    JointVector q = random_joints(robot, rng);
    if (vertical) {
      // Top-down: the three pitch joints sum to pi.
      q[3] = wrap_angle(kPi - (q[1] - 1.134464) - (q[2] + 2.548181)) + 1.788962;
      if (!robot.within_limits(q, 0.0)) continue;
    }
    const PlanarPose base{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-kPi, kPi)};
    targets.X_WG.push_back(robot.gripper_pose({base, q, 0.0}));
    targets.bases.push_back(base);
    targets.arms.push_back(q);
  }
  return targets;
}

void BM_InverseKinematics(benchmark::State& state) {
  const auto robot = make_youbot();
  const Targets targets = make_targets(*robot, false, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    auto solutions = robot->inverse_kinematics(targets.X_WG[i], targets.bases[i]);
    benchmark::DoNotOptimize(solutions.data());
    i = (i + 1) % targets.X_WG.size();
  }
}
BENCHMARK(BM_InverseKinematics);

void BM_GripperPose(benchmark::State& state) {
  const auto robot = make_youbot();
  const Targets targets = make_targets(*robot, false, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(robot->gripper_pose({targets.bases[i], targets.arms[i], 0.01}));
    i = (i + 1) % targets.X_WG.size();
  }
}
BENCHMARK(BM_GripperPose);

void BM_BodyPoses(benchmark::State& state) {
  const auto robot = make_youbot();
  const Targets targets = make_targets(*robot, false, 256);
  std::vector<Pose> X_WB;
  std::size_t i = 0;
  for (auto _ : state) {
    robot->body_poses({targets.bases[i], targets.arms[i], 0.01}, X_WB);
    benchmark::DoNotOptimize(X_WB.data());
    i = (i + 1) % targets.X_WG.size();
  }
}
BENCHMARK(BM_BodyPoses);

void BM_SelfCollides(benchmark::State& state) {
  const auto robot = make_youbot();
  const Targets targets = make_targets(*robot, false, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(robot->self_collides({targets.bases[i], targets.arms[i], 0.01}));
    i = (i + 1) % targets.X_WG.size();
  }
}
BENCHMARK(BM_SelfCollides);

// Arguments: 0 = non-vertical approach, 1 = top-down approach (three-parameter family).
void BM_BasePlacements(benchmark::State& state) {
  const auto robot = make_youbot();
  const Targets targets = make_targets(*robot, state.range(0) == 1, 64);
  std::size_t i = 0, placements = 0, calls = 0;
  for (auto _ : state) {
    auto bases = robot->base_placements(targets.X_WG[i], {});
    placements += bases.size();
    ++calls;
    benchmark::DoNotOptimize(bases.data());
    i = (i + 1) % targets.X_WG.size();
  }
  state.counters["placements"] = static_cast<double>(placements) / static_cast<double>(calls);
}
BENCHMARK(BM_BasePlacements)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
