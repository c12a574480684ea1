// The independent execution check (validate/execution_check.h) on real executions: a valid one
// passes, and each way of corrupting it is caught with its kind.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <string>

#include "cli/run_tenon.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/plan_json.h"
#include "tenon/validate/execution_check.h"
#include "tenon/validate/reachability.h"

namespace tenon::validate {
namespace {

using nlohmann::json;
using tenon::testing::run_tenon;
using tenon::testing::slurp;
using tenon::testing::TempFolder;

const std::string kSource = TENON_SOURCE_DIR;

// small_pair: two picks and a join, one transfer and one regrasp (a hand-off), two robots.
class SmallPairExecution : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new TempFolder;
    problem_file_ = kSource + "/tests/data/small_pair.yaml";
    plan_file_ = (folder_->path() / "plan.json").string();
    execution_file_ = (folder_->path() / "execution.json").string();
    ASSERT_EQ(run_tenon({"plan", problem_file_, "--out", plan_file_}).exit_code, 0);
    const auto result = run_tenon({"execute", problem_file_, plan_file_, "--out", execution_file_});
    ASSERT_EQ(result.exit_code, 0) << result.err;
  }
  static void TearDownTestSuite() { delete folder_; }

  static ExecutionReport check(const json& execution) {
    return validate_execution(io::load_problem(problem_file_), plan::read_plan_file(plan_file_),
                              execution.dump());
  }
  static json execution() { return json::parse(slurp(execution_file_)); }
  static bool has_kind(const ExecutionReport& report, const std::string& kind) {
    return std::any_of(report.violations.begin(), report.violations.end(),
                       [&](const Violation& v) { return v.kind == kind; });
  }
  static std::string listing(const ExecutionReport& report) {
    std::string text;
    for (const auto& v : report.violations) text += "[" + v.kind + "] " + v.message + "\n";
    return text;
  }

  static TempFolder* folder_;
  static std::string problem_file_, plan_file_, execution_file_;
};
TempFolder* SmallPairExecution::folder_ = nullptr;
std::string SmallPairExecution::problem_file_, SmallPairExecution::plan_file_,
    SmallPairExecution::execution_file_;

// A waypoint of a robot's that lies strictly inside one of its motions.
std::pair<std::size_t, std::size_t> inner_waypoint(const json& execution) {
  for (std::size_t r = 0; r < execution["robots"].size(); ++r) {
    const json& waypoints = execution["robots"][r]["waypoints"];
    for (std::size_t k = waypoints.size() / 2; k + 1 < waypoints.size(); ++k) {
      const double t0 = waypoints[k - 1]["t"], t = waypoints[k]["t"], t1 = waypoints[k + 1]["t"];
      if (t0 < t && t < t1) return {r, k};
    }
  }
  return {0, 0};
}

TEST_F(SmallPairExecution, ValidAsWritten) {
  const auto report = check(execution());
  EXPECT_TRUE(report.valid()) << listing(report);
  EXPECT_GT(report.states_checked, 100);
  const auto cli =
      run_tenon({"validate", problem_file_, plan_file_, "--execution", execution_file_});
  EXPECT_EQ(cli.exit_code, 0) << cli.out << cli.err;
  EXPECT_NE(cli.out.find("valid execution"), std::string::npos) << cli.out;
}

TEST_F(SmallPairExecution, PathThroughAnObstacleIsCaught) {
  json corrupted = execution();
  const auto [r, k] = inner_waypoint(corrupted);
  ASSERT_GT(k, 0u);
  // The rod stand of small_pair.yaml stands at (2.0, -2.0).
  corrupted["robots"][r]["waypoints"][k]["base"]["x"] = 2.0;
  corrupted["robots"][r]["waypoints"][k]["base"]["y"] = -2.0;
  const auto report = check(corrupted);
  EXPECT_TRUE(has_kind(report, "obstacle")) << listing(report);
}

TEST_F(SmallPairExecution, TeleportIsCaught) {
  json corrupted = execution();
  const auto [r, k] = inner_waypoint(corrupted);
  ASSERT_GT(k, 0u);
  json& waypoints = corrupted["robots"][r]["waypoints"];
  waypoints[k]["t"] = waypoints[k - 1]["t"];
  const auto report = check(corrupted);
  EXPECT_TRUE(has_kind(report, "continuity")) << listing(report);
}

TEST_F(SmallPairExecution, RobotInTwoPlacesIsCaught) {
  json corrupted = execution();
  // The first grasp made while another robot holds something is given to that robot.
  std::map<int, bool> holds;
  bool changed = false;
  for (json& event : corrupted["events"]) {
    if (event["kind"] == "assemble") continue;
    const int robot = event["robot"];
    if (event["kind"] == "release") holds[robot] = false;
    if (event["kind"] != "grasp") continue;
    for (const auto& [other, holding] : holds) {
      if (other != robot && holding) {
        event["robot"] = other;
        changed = true;
        break;
      }
    }
    if (changed) break;
    holds[robot] = true;
  }
  ASSERT_TRUE(changed);
  const auto report = check(corrupted);
  EXPECT_TRUE(has_kind(report, "team")) << listing(report);
}

TEST_F(SmallPairExecution, ReleaseAtTheWrongPlaceIsCaught) {
  json corrupted = execution();
  // The first release after a carry happens halfway through that carry instead.
  const json* carry = nullptr;
  for (const json& motion : corrupted["motions"]) {
    if (motion["purpose"] == "carry" && motion["end"].get<double>() > motion["start"]) {
      carry = &motion;
      break;
    }
  }
  ASSERT_NE(carry, nullptr);
  const int robot = (*carry)["robot"];
  const double middle = 0.5 * ((*carry)["start"].get<double>() + (*carry)["end"].get<double>());
  bool moved = false;
  for (json& event : corrupted["events"]) {
    if (event["kind"] == "release" && event["robot"] == robot &&
        event["t"].get<double>() >= (*carry)["end"].get<double>()) {
      event["t"] = middle;
      moved = true;
      break;
    }
  }
  ASSERT_TRUE(moved);
  const auto report = check(corrupted);
  EXPECT_TRUE(has_kind(report, "release")) << listing(report);
  const std::string bad = (folder_->path() / "bad.json").string();
  std::ofstream(bad) << corrupted.dump();
  EXPECT_EQ(run_tenon({"validate", problem_file_, plan_file_, "--execution", bad}).exit_code, 4);
}

TEST_F(SmallPairExecution, TwoRobotsMovingAtOnceIsCaught) {
  json corrupted = execution();
  // Every time of the second robot's waypoints moves earlier, into the first robot's motions.
  for (json& waypoint : corrupted["robots"][1]["waypoints"]) {
    waypoint["t"] = std::max(0.0, waypoint["t"].get<double>() - 3.0);
  }
  const auto report = check(corrupted);
  EXPECT_TRUE(has_kind(report, "semantics")) << listing(report);
}

TEST_F(SmallPairExecution, NotAnExecutionFileIsRefused) {
  EXPECT_THROW(check(json{{"format", "tenon-plan"}}), Error);
  EXPECT_EQ(run_tenon({"validate", problem_file_, plan_file_, "--execution", plan_file_}).exit_code,
            2);
}

// Two arms on fixed mounts: the execution validates as written, and a base that leaves its mount
// is a violation even where the path stays collision-free and slow enough.
TEST(FixedArmsExecution, ValidatesAndAMovingBaseIsCaught) {
  TempFolder folder;
  const std::string problem_file = kSource + "/tests/data/small_arms.yaml";
  const std::string plan_file = (folder.path() / "plan.json").string();
  const std::string execution_file = (folder.path() / "execution.json").string();
  ASSERT_EQ(run_tenon({"plan", problem_file, "--out", plan_file}).exit_code, 0);
  const auto executed = run_tenon({"execute", problem_file, plan_file, "--out", execution_file});
  ASSERT_EQ(executed.exit_code, 0) << executed.err;
  const auto valid =
      run_tenon({"validate", problem_file, plan_file, "--execution", execution_file});
  EXPECT_EQ(valid.exit_code, 0) << valid.out << valid.err;
  EXPECT_NE(valid.out.find("valid execution"), std::string::npos) << valid.out;

  json corrupted = json::parse(slurp(execution_file));
  json& waypoints = corrupted["robots"][1]["waypoints"];
  ASSERT_GE(waypoints.size(), 3U);
  for (std::size_t k = 1; k + 1 < waypoints.size(); ++k) {
    waypoints[k]["base"]["x"] = waypoints[k]["base"]["x"].get<double>() + 0.002;  // 2 mm
  }
  const auto report = validate_execution(io::load_problem(problem_file),
                                         plan::read_plan_file(plan_file), corrupted.dump());
  EXPECT_FALSE(report.valid());
  EXPECT_TRUE(std::any_of(report.violations.begin(), report.violations.end(), [](const auto& v) {
    return v.kind == "base" && v.message.find("fixed mount") != std::string::npos;
  }));
  const std::string bad = (folder.path() / "moved.json").string();
  std::ofstream(bad) << corrupted.dump();
  const auto cli = run_tenon({"validate", problem_file, plan_file, "--execution", bad});
  EXPECT_EQ(cli.exit_code, 4) << cli.out << cli.err;
  EXPECT_NE(cli.out.find("[base]"), std::string::npos) << cli.out;
}

TEST(ExecutionCheckSlow, ChairExecutesEndToEndAndValidates) {
  TempFolder folder;
  const std::string problem = kSource + "/examples/chair.yaml";
  const std::string plan = (folder.path() / "plan.json").string();
  const std::string execution = (folder.path() / "execution.json").string();
  ASSERT_EQ(run_tenon({"plan", problem, "--out", plan}).exit_code, 0);
  const auto executed = run_tenon({"execute", problem, plan, "--out", execution});
  ASSERT_EQ(executed.exit_code, 0) << executed.err;
  const auto validated = run_tenon({"validate", problem, plan, "--execution", execution});
  EXPECT_EQ(validated.exit_code, 0) << validated.out << validated.err;
  const std::string again = (folder.path() / "again.json").string();
  ASSERT_EQ(run_tenon({"execute", problem, plan, "--out", again}).exit_code, 0);
  EXPECT_EQ(slurp(execution), slurp(again));
}

}  // namespace
}  // namespace tenon::validate

namespace tenon::validate {
namespace {

// tests/data/trapped_pen.yaml: a robot enclosed by the pen whose gate it helps close (Fig. 7).
TEST(Reachability, TrappedRobotIsReportedByOperationInputAndReason) {
  TempFolder folder;
  const std::string problem = kSource + "/tests/data/trapped_pen.yaml";
  const std::string plan = (folder.path() / "plan.json").string();
  ASSERT_EQ(run_tenon({"plan", problem, "--out", plan}).exit_code, 0);
  // Every configuration is valid: the plan validator alone finds nothing.
  EXPECT_EQ(run_tenon({"validate", problem, plan}).exit_code, 0);
  const auto report = check_reachability(io::load_problem(problem), plan::read_plan_file(plan));
  ASSERT_FALSE(report.reachable());
  for (const auto& trapped : report.trapped) {
    EXPECT_EQ(trapped.operation, "close_pen");
    EXPECT_EQ(trapped.input, "latch");  // the robot inside the pen; the gate's robot is outside
    EXPECT_NE(trapped.reason.find("no collision-free way out"), std::string::npos);
    // The input order would shut the latch's robot out behind the gate; arriving first, before
    // the gate, it gets in. Only its way out is closed.
    EXPECT_EQ(trapped.when, "departure") << trapped.reason;
  }
  const auto cli = run_tenon({"validate", problem, plan, "--reachability"});
  EXPECT_EQ(cli.exit_code, 4) << cli.out;
  EXPECT_NE(cli.out.find("[trapped] operation close_pen, input latch (departure)"),
            std::string::npos)
      << cli.out;
  // And the execution planner cannot bring it in or out either.
  const std::string execution = (folder.path() / "execution.json").string();
  const auto executed =
      run_tenon({"execute", problem, plan, "--out", execution, "--motion-iterations", "500"});
  EXPECT_EQ(executed.exit_code, 3) << executed.err;
  EXPECT_NE(executed.err.find("input latch"), std::string::npos) << executed.err;
}

// With --reachability the planner strikes the trapped configurations and plans again: the latch
// is then held from outside the pen, and the whole plan executes and validates.
TEST(Reachability, PlanWithReachabilityHasNoTrappedRobotAndExecutes) {
  TempFolder folder;
  const std::string problem = kSource + "/tests/data/trapped_pen.yaml";
  const std::string plan = (folder.path() / "plan.json").string();
  const auto planned = run_tenon({"plan", problem, "--reachability", "--out", plan});
  ASSERT_EQ(planned.exit_code, 0) << planned.err;
  EXPECT_NE(planned.err.find("striking the configuration"), std::string::npos) << planned.err;
  const auto checked = run_tenon({"validate", problem, plan, "--reachability"});
  EXPECT_EQ(checked.exit_code, 0) << checked.out;
  const std::string execution = (folder.path() / "execution.json").string();
  const auto executed = run_tenon({"execute", problem, plan, "--out", execution});
  ASSERT_EQ(executed.exit_code, 0) << executed.err;
  const auto validated = run_tenon({"validate", problem, plan, "--execution", execution});
  EXPECT_EQ(validated.exit_code, 0) << validated.out;
}

// A second check with the cache of the first searches nothing and finds the same.
TEST(Reachability, CacheAnswersWhatWasProven) {
  TempFolder folder;
  const std::string problem_file = kSource + "/tests/data/trapped_pen.yaml";
  const std::string plan_file = (folder.path() / "plan.json").string();
  ASSERT_EQ(run_tenon({"plan", problem_file, "--out", plan_file}).exit_code, 0);
  const auto problem = io::load_problem(problem_file);
  const auto plan = plan::read_plan_file(plan_file);
  ReachabilityCache cache;
  const auto first = check_reachability(problem, plan, {}, &cache);
  EXPECT_EQ(first.operations_cached, 0);
  EXPECT_EQ(cache.size(), problem.operations.size());
  const auto second = check_reachability(problem, plan, {}, &cache);
  EXPECT_EQ(second.configurations_checked, 0);
  EXPECT_EQ(second.operations_cached, static_cast<int>(problem.operations.size()));
  ASSERT_EQ(second.trapped.size(), first.trapped.size());
  for (std::size_t k = 0; k < first.trapped.size(); ++k) {
    EXPECT_EQ(second.trapped[k].input, first.trapped[k].input);
    EXPECT_EQ(second.trapped[k].when, first.trapped[k].when);
    EXPECT_EQ(second.trapped[k].reason, first.trapped[k].reason);
  }
}

TEST(Reachability, SmallPairHasNoTrappedRobot) {
  TempFolder folder;
  const std::string problem = kSource + "/tests/data/small_pair.yaml";
  const std::string plan = (folder.path() / "plan.json").string();
  ASSERT_EQ(run_tenon({"plan", problem, "--out", plan}).exit_code, 0);
  const auto report = check_reachability(io::load_problem(problem), plan::read_plan_file(plan));
  EXPECT_TRUE(report.reachable());
  EXPECT_EQ(report.configurations_checked, 8);  // 4 arrivals and 4 departures
}

TEST(ExecutionCheckSlow, ChairHasNoTrappedRobot) {
  TempFolder folder;
  const std::string problem = kSource + "/examples/chair.yaml";
  const std::string plan = (folder.path() / "plan.json").string();
  ASSERT_EQ(run_tenon({"plan", problem, "--out", plan}).exit_code, 0);
  const auto cli = run_tenon({"validate", problem, plan, "--reachability"});
  EXPECT_EQ(cli.exit_code, 0) << cli.out;
}

}  // namespace
}  // namespace tenon::validate
