// Numerical inverse kinematics of a kinematic chain: Levenberg-Marquardt from seeded restarts.
#include <algorithm>
#include <cmath>
#include <span>

#include "tenon/core/random.h"
#include "tenon/robot/chain_robot.h"

namespace tenon::robot {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

constexpr double kPositionTolerance = 1e-6;  // m
constexpr double kRotationTolerance = 1e-6;  // rad
constexpr double kConverged = 1e-13;         // squared error norm at which iterating stops
constexpr double kDistinct = 1e-5;           // joint difference that makes solutions distinct
constexpr int kMaxIterations = 200;

// G in the base link and the geometric Jacobian of G (linear rows first), in the base link.
struct ArmState {
  Pose X_BG;
  Jacobian J;
};

void evaluate(const KinematicChain& chain, const Pose& X_TG, const JointVector& q,
              std::vector<Pose>& X_BL, ArmState& state) {
  chain.link_poses(q, X_BL);
  state.X_BG = X_BL[static_cast<std::size_t>(chain.tool_link)] * X_TG;
  const int n = static_cast<int>(chain.arm_joints.size());
  state.J.resize(6, n);
  for (int i = 0; i < n; ++i) {
    const ChainJoint& joint = chain.joints[static_cast<std::size_t>(chain.arm_joints[i])];
    const Pose X_BJ = X_BL[static_cast<std::size_t>(joint.parent_link)] * joint.X_PJ;
    const Vec3 axis = X_BJ.linear() * joint.axis;
    if (joint.type == JointType::kRevolute) {
      state.J.col(i) << axis.cross(state.X_BG.translation() - X_BJ.translation()), axis;
    } else {
      state.J.col(i) << axis, Vec3::Zero();
    }
  }
}

Vec6 pose_error(const Pose& X_BG, const Pose& target) {
  Vec6 e;
  const Eigen::AngleAxisd rotation(target.linear() * X_BG.linear().transpose());
  e << target.translation() - X_BG.translation(), rotation.angle() * rotation.axis();
  return e;
}

JointVector clamped(JointVector q, const std::vector<JointLimit>& limits) {
  for (int i = 0; i < q.size; ++i) {
    const JointLimit& limit = limits[static_cast<std::size_t>(i)];
    q[i] = std::clamp(q[i], limit.lower, limit.upper);
  }
  return q;
}

// One Levenberg-Marquardt descent from q; returns the final error.
Vec6 descend(const KinematicChain& chain, const Pose& X_TG, const Pose& target,
             const std::vector<JointLimit>& limits, JointVector& q) {
  std::vector<Pose> X_BL;
  ArmState state;
  evaluate(chain, X_TG, q, X_BL, state);
  Vec6 e = pose_error(state.X_BG, target);
  double lambda = 1e-3;
  const int n = q.size;
  for (int iteration = 0; iteration < kMaxIterations && e.squaredNorm() > kConverged; ++iteration) {
    const Eigen::MatrixXd JtJ = state.J.transpose() * state.J;
    const Eigen::VectorXd step =
        (JtJ + lambda * Eigen::MatrixXd::Identity(n, n)).ldlt().solve(state.J.transpose() * e);
    JointVector trial = q;
    for (int i = 0; i < n; ++i) trial[i] += step[i];
    trial = clamped(trial, limits);
    ArmState trial_state;
    evaluate(chain, X_TG, trial, X_BL, trial_state);
    const Vec6 trial_e = pose_error(trial_state.X_BG, target);
    if (trial_e.squaredNorm() < e.squaredNorm()) {
      q = trial;
      state = std::move(trial_state);
      e = trial_e;
      lambda = std::max(lambda / 3, 1e-12);
    } else {
      lambda *= 4;
      if (lambda > 1e6) break;  // stuck at a limit or a local minimum
    }
  }
  return e;
}

JointVector start(const std::vector<JointLimit>& limits, int restart, Rng& rng) {
  JointVector q;
  q.size = static_cast<int>(limits.size());
  for (int i = 0; i < q.size; ++i) {
    const JointLimit& limit = limits[static_cast<std::size_t>(i)];
    // A continuous joint's [-2 pi, 2 pi] is drawn over one turn; the solution may shift later.
    const double lower = std::max(limit.lower, -kPi), upper = std::min(limit.upper, kPi);
    const bool narrow = lower >= upper;
    q[i] = restart == 0 || narrow ? (limit.lower + limit.upper) / 2 : rng.uniform(lower, upper);
  }
  return q;
}

// One value per whole turn: a revolute joint whose range spans more than a turn takes the value
// q + 2 pi k inside its limits nearest the middle of its range.
JointVector one_per_turn(const KinematicChain& chain, const std::vector<JointLimit>& limits,
                         JointVector q) {
  for (int i = 0; i < q.size; ++i) {
    const ChainJoint& joint = chain.joints[static_cast<std::size_t>(chain.arm_joints[i])];
    const JointLimit& limit = limits[static_cast<std::size_t>(i)];
    if (joint.type != JointType::kRevolute) continue;
    const double middle = (limit.lower + limit.upper) / 2;
    const double shifted = middle + std::remainder(q[i] - middle, 2 * kPi);
    if (shifted >= limit.lower && shifted <= limit.upper) q[i] = shifted;
  }
  return q;
}

bool distinct(const KinematicChain& chain, const JointVector& q,
              const std::vector<IkSolution>& found) {
  for (const IkSolution& known : found) {
    double difference = 0;
    for (int i = 0; i < q.size; ++i) {
      const bool revolute =
          chain.joints[static_cast<std::size_t>(chain.arm_joints[i])].type == JointType::kRevolute;
      const double d = known.arm[i] - q[i];
      difference = std::max(difference, std::abs(revolute ? std::remainder(d, 2 * kPi) : d));
    }
    if (difference < kDistinct) return false;
  }
  return true;
}

}  // namespace

bool chain_ik_descent(const KinematicChain& chain, const Pose& X_TG, const Pose& X_BG,
                      const JointVector& initial, JointVector& solution) {
  const std::vector<JointLimit> limits = chain.arm_limits();
  solution = clamped(initial, limits);
  const Vec6 e = descend(chain, X_TG, X_BG, limits, solution);
  return e.head<3>().norm() <= kPositionTolerance && e.tail<3>().norm() <= kRotationTolerance;
}

std::vector<IkSolution> chain_inverse_kinematics(const KinematicChain& chain, const Pose& X_TG,
                                                 const Pose& X_BG, std::uint64_t seed, int restarts,
                                                 std::span<const JointVector> extra_starts) {
  const std::vector<JointLimit> limits = chain.arm_limits();
  Rng rng(seed);
  std::vector<IkSolution> solutions;
  const auto keep = [&](JointVector q, const Vec6& e, int branch) {
    if (e.head<3>().norm() > kPositionTolerance || e.tail<3>().norm() > kRotationTolerance) {
      return;
    }
    q = one_per_turn(chain, limits, q);
    if (distinct(chain, q, solutions)) solutions.push_back({q, branch});
  };
  // The given starts first: a base placement was verified from one of them, so its solution is
  // found whatever the restarts find.
  for (std::size_t s = 0; s < extra_starts.size(); ++s) {
    JointVector q = clamped(extra_starts[s], limits);
    const Vec6 e = descend(chain, X_TG, X_BG, limits, q);
    keep(q, e, restarts + static_cast<int>(s));
  }
  for (int restart = 0; restart < restarts; ++restart) {
    JointVector q = start(limits, restart, rng);
    const Vec6 e = descend(chain, X_TG, X_BG, limits, q);
    keep(q, e, restart);
  }
  std::sort(solutions.begin(), solutions.end(), [](const IkSolution& a, const IkSolution& b) {
    return std::lexicographical_compare(a.arm.values.begin(), a.arm.values.begin() + a.arm.size,
                                        b.arm.values.begin(), b.arm.values.begin() + b.arm.size);
  });
  return solutions;
}

}  // namespace tenon::robot
