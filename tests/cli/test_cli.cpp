// The real `tenon` executable: Ctrl-C during planning keeps the best plan, Ctrl-C before any plan
// writes nothing, and bad input, missing files and infeasible problems give the documented exit
// codes and messages.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "cli/run_tenon.h"
#include "tenon/cli/exit_codes.h"
#include "tenon/plan/files.h"
#include "tenon/plan/plan_json.h"
#include "tenon/planners/parameters.h"

namespace tenon::cli {
namespace {

using tenon::testing::command_line;
using tenon::testing::run_tenon;
using tenon::testing::slurp;
using tenon::testing::TempFolder;

const std::string kSource = TENON_SOURCE_DIR;
const std::string kChair = kSource + "/examples/chair.yaml";
const std::string kSmallPair = kSource + "/tests/data/small_pair.yaml";
const std::string kSmallChain = kSource + "/tests/data/small_chain.yaml";

// `tenon args...` with standard error on a pipe read line by line; `signal` is sent once a line
// contains `trigger`, and with `volley` sent again and again until the process ends. Returns the
// exit code (-1 when a signal ended the process) and everything written to standard error.
struct InterruptedRun {
  int exit_code = -1;
  bool triggered = false;
  std::string err;
};

// Sends `signal` to `pid` in a loop on its own thread until stopped, so that signals keep
// arriving while the process finishes its plan and writes it.
class SignalVolley {
 public:
  SignalVolley(pid_t pid, int signal)
      : thread_([this, pid, signal] {
          while (!stop_.load()) {
            kill(pid, signal);
            usleep(200);
          }
        }) {}
  ~SignalVolley() {
    stop_.store(true);
    thread_.join();
  }
  SignalVolley(const SignalVolley&) = delete;
  SignalVolley& operator=(const SignalVolley&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

InterruptedRun signal_when(const std::vector<std::string>& args, const std::string& trigger,
                           int signal, bool volley = false) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  const pid_t pid = tenon::testing::spawn_tenon(args, actions);
  close(pipe_fds[1]);
  if (pid < 0) throw std::runtime_error("cannot start tenon");

  InterruptedRun result;
  std::string pending;
  char buffer[4096];
  std::unique_ptr<SignalVolley> repeated;  // ended before the child is reaped: its pid stays ours
  while (true) {
    const ssize_t n = read(pipe_fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the child closed standard error: it has ended
    result.err.append(buffer, static_cast<std::size_t>(n));
    pending.append(buffer, static_cast<std::size_t>(n));
    std::size_t end;
    while ((end = pending.find('\n')) != std::string::npos) {
      const std::string line = pending.substr(0, end);
      pending.erase(0, end + 1);
      if (!result.triggered && line.find(trigger) != std::string::npos) {
        result.triggered = true;
        kill(pid, signal);
        if (volley) repeated = std::make_unique<SignalVolley>(pid, signal);
      }
    }
  }
  repeated.reset();
  close(pipe_fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

InterruptedRun interrupt_when(const std::vector<std::string>& args, const std::string& trigger) {
  return signal_when(args, trigger, SIGINT);
}

// The one mapping from the library's error kinds to the documented exit codes (README.md).
TEST(ExitCodes, EveryErrorKindHasItsDocumentedCode) {
  EXPECT_EQ(status(exit_code_for(ErrorKind::kInput)), 2);
  EXPECT_EQ(status(exit_code_for(ErrorKind::kInfeasible)), 3);
  EXPECT_EQ(status(exit_code_for(ErrorKind::kInvalidPlan)), 4);
  EXPECT_EQ(status(exit_code_for(ErrorKind::kStopped)), 5);
  EXPECT_EQ(status(exit_code_for(ErrorKind::kIo)), 1);
  EXPECT_EQ(status(exit_code_for(ErrorKind::kInternal)), 1);
}

TEST(ExitCodes, AnErrorThrownByTheLibraryReachesTheProcessAsItsKindsCode) {
  const TempFolder folder;
  // A missing mesh file is bad input found deep in the loader: exit 2, the file named.
  const std::string problem = (folder.path() / "missing_mesh.yaml").string();
  std::ofstream(problem) << "tenon: 1\nname: m\nrobots: {model: youbot, count: 1}\nparts:\n"
                            "  - name: p\n    shapes: [{mesh: {file: nowhere.stl}}]\n"
                            "operations:\n  - {name: pick_p, pick: p}\n";
  const auto run = run_tenon({"domains", problem});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("nowhere.stl"), std::string::npos) << run.err;
}

TEST(Interrupt, CtrlCAfterTheFirstPlanKeepsItAndExitsZero) {
  TempFolder folder;
  const std::string out = folder.file("plan.json");
  // A min-conflicts step budget too large to run out: the search cannot end by itself once it
  // tries a transfer that cannot hold (the chair always needs a regrasp), so the run ends on the
  // interrupt. The time limit is only a safety net.
  const std::vector<std::string> args{
      "plan", kChair, "--out", out, "--min-conflicts-steps", "1000000000", "--time-limit", "600"};
  SCOPED_TRACE(command_line(args));
  const auto run = interrupt_when(args, "new best plan");
  ASSERT_TRUE(run.triggered) << "no first plan was reported:\n" << run.err;
  EXPECT_EQ(run.exit_code, 0) << run.err;
  ASSERT_TRUE(std::filesystem::exists(out)) << run.err;
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder.path()),
                          std::filesystem::directory_iterator()),
            1)
      << "a temporary was left beside the plan";
  const auto plan = plan::read_plan_file(out);
  EXPECT_EQ(plan.stopped_by, "interrupt") << run.err;
  EXPECT_FALSE(plan.optimal);
  EXPECT_FALSE(plan.trace.empty());
  EXPECT_EQ(plan.regrasps, plan.trace.back().regrasps);
  const auto validated = run_tenon({"validate", kChair, out});
  EXPECT_EQ(validated.exit_code, 0) << validated.out << validated.err;
}

TEST(Interrupt, CtrlCBeforeAnyPlanExitsFiveAndWritesNothing) {
  TempFolder folder;
  const std::string out = folder.file("plan.json");
  // The naive planner with the paper's forward checking first imposes every transfer of the
  // chair, which cannot all hold; it cannot prove that in any time this test waits, so no plan
  // exists while it runs. The progress line comes from the planner, after the SIGINT handler is
  // installed and the domains are built: the interrupt arrives during planning, before any plan,
  // however slowly either process runs.
  const std::vector<std::string> args{
      "plan",         kChair, "--out", out, "--planner", std::string(planners::kNaivePlanner),
      "--time-limit", "600"};
  SCOPED_TRACE(command_line(args));
  const auto run = interrupt_when(args, "no plan yet");
  ASSERT_TRUE(run.triggered) << run.err;
  EXPECT_EQ(run.exit_code, 5) << run.err;
  EXPECT_NE(run.err.find("stopped (interrupt) before any plan was found; no plan written"),
            std::string::npos)
      << run.err;
  EXPECT_TRUE(std::filesystem::is_empty(std::filesystem::path(out).parent_path()));
}

// The chair run of CtrlCAfterTheFirstPlanKeepsItAndExitsZero, which ends only on a signal.
std::vector<std::string> endless_chair_run(const std::string& out) {
  return {"plan",       kChair,         "--out", out, "--min-conflicts-steps",
          "1000000000", "--time-limit", "600"};
}

void expect_interrupted_plan(const InterruptedRun& run, const std::string& out) {
  ASSERT_TRUE(run.triggered) << "no first plan was reported:\n" << run.err;
  EXPECT_EQ(run.exit_code, 0) << run.err;
  ASSERT_TRUE(std::filesystem::exists(out)) << run.err;
  EXPECT_EQ(
      std::distance(std::filesystem::directory_iterator(std::filesystem::path(out).parent_path()),
                    std::filesystem::directory_iterator()),
      1)
      << "a temporary was left beside the plan";
  EXPECT_EQ(plan::read_plan_file(out).stopped_by, "interrupt") << run.err;
  const auto validated = run_tenon({"validate", kChair, out});
  EXPECT_EQ(validated.exit_code, 0) << validated.out << validated.err;
}

// timeout, container stops and batch schedulers send SIGTERM: it keeps the plan as Ctrl-C does.
TEST(Interrupt, SigtermAfterTheFirstPlanKeepsItAndExitsZero) {
  TempFolder folder;
  const std::string out = folder.file("plan.json");
  SCOPED_TRACE(command_line(endless_chair_run(out)));
  expect_interrupted_plan(signal_when(endless_chair_run(out), "new best plan", SIGTERM), out);
}

// Signals keep arriving while the plan is finished and written: none of them loses it or turns
// the exit code into a signal's.
TEST(Interrupt, RepeatedSignalsAfterTheFirstPlanStillKeepIt) {
  for (const int signal : {SIGINT, SIGTERM}) {
    TempFolder folder;
    const std::string out = folder.file("plan.json");
    SCOPED_TRACE(command_line(endless_chair_run(out)) + ", signal " + std::to_string(signal));
    expect_interrupted_plan(signal_when(endless_chair_run(out), "new best plan", signal, true),
                            out);
  }
}

// SIGTERM while the domains are built (the line comes once the problem is loaded, and the
// handlers are installed before the problem is read): exit 5, nothing written. The naive planner
// finds no chair plan in any time this test waits, should the domains be done first.
TEST(Interrupt, SigtermBeforeAnyPlanExitsFiveAndWritesNothing) {
  TempFolder folder;
  const std::string out = folder.file("plan.json");
  const std::vector<std::string> args{
      "plan",         kChair, "--out", out, "--planner", std::string(planners::kNaivePlanner),
      "--time-limit", "600"};
  SCOPED_TRACE(command_line(args));
  const auto run = signal_when(args, "building the domains", SIGTERM, true);
  ASSERT_TRUE(run.triggered) << run.err;
  EXPECT_EQ(run.exit_code, 5) << run.err;
  EXPECT_NE(run.err.find("no plan written"), std::string::npos) << run.err;
  EXPECT_TRUE(std::filesystem::is_empty(folder.path()));
}

// An export stopped by a signal writes neither the network nor the map, and leaves no temporary:
// while the pairs are checked (the full Stairs-4 has 3.8e9 of them, some twenty minutes' work)
// and while the domains are built (the chair's take seconds; a signal raises the flag again and
// again). With --max-pairs high enough that neither run is refused for its size.
TEST(Interrupt, AnExportStoppedWhileItChecksPairsExitsFiveAndWritesNothing) {
  TempFolder folder;
  const std::string out = folder.file("stairs.wcsp");
  const std::vector<std::string> args{
      "export", kSource + "/examples/stairs-4.yaml", "--out", out, "--max-pairs", "1e11"};
  SCOPED_TRACE(command_line(args));
  const auto run = interrupt_when(args, "; checking");
  ASSERT_TRUE(run.triggered) << run.err;
  EXPECT_EQ(run.exit_code, 5) << run.err;
  EXPECT_NE(run.err.find("interrupted after checking"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("configuration pairs; nothing written"), std::string::npos) << run.err;
  EXPECT_TRUE(std::filesystem::is_empty(folder.path()));
}

TEST(Interrupt, AnExportStoppedWhileItBuildsDomainsExitsFiveAndWritesNothing) {
  TempFolder folder;
  const std::string out = folder.file("chair.wcsp");
  const std::vector<std::string> args{"export", kChair, "--out", out, "--max-pairs", "1e11"};
  SCOPED_TRACE(command_line(args));
  const auto run = signal_when(args, "building the domains", SIGTERM, true);
  ASSERT_TRUE(run.triggered) << run.err;
  EXPECT_EQ(run.exit_code, 5) << run.err;
  EXPECT_NE(run.err.find("interrupted while building domains; nothing written"), std::string::npos)
      << run.err;
  EXPECT_TRUE(std::filesystem::is_empty(folder.path()));
}

// Whether the process catches the signal: bit signal - 1 of SigCgt in /proc/PID/status.
bool catches(pid_t pid, int signal) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("SigCgt:", 0) == 0) {
      return (std::stoull(line.substr(7), nullptr, 16) >> (signal - 1)) & 1u;
    }
  }
  return false;
}

// The handlers come first thing in main, before the arguments are read: a Ctrl-C the moment
// they are in place ends the run with 5 and no plan, not with the signal (130 in a shell).
TEST(Interrupt, CtrlCAsSoonAsTheCommandStartsExitsFive) {
  TempFolder folder;
  const std::string out = folder.file("plan.json");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  const pid_t pid = tenon::testing::spawn_tenon({"plan", kChair, "--out", out}, actions);
  ASSERT_GT(pid, 0);
  int status = 0;
  bool caught = false;
  while (!(caught = catches(pid, SIGINT)) && waitpid(pid, &status, WNOHANG) == 0) usleep(50);
  if (caught) {
    kill(pid, SIGINT);
    while (waitpid(pid, &status, 0) < 0) {
    }
  }
  ASSERT_TRUE(caught) << "the plan command ended without ever catching SIGINT";
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 5);
  EXPECT_TRUE(std::filesystem::is_empty(folder.path()));
}

TEST(Plan, WritesAPlanThatValidates) {
  TempFolder folder;
  const std::string out = folder.file("plan.json");
  const auto run = run_tenon({"plan", kSmallPair, "--out", out, "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(run.out.empty());
  const auto plan = plan::read_plan_file(out);
  EXPECT_EQ(plan.stopped_by, "completed");
  EXPECT_EQ(plan.problem_name, "small_pair");
  EXPECT_EQ(plan.problem_sha256, plan::sha256_of_file(kSmallPair));
  const auto validated = run_tenon({"validate", kSmallPair, out});
  EXPECT_EQ(validated.exit_code, 0) << validated.out << validated.err;
}

// 1e10 s does not fit the steady clock: it means no limit, not a deadline wrapped into the past
// that stopped the planner at once.
TEST(Plan, ATimeLimitBeyondTheClocksRangeIsNoLimit) {
  TempFolder folder;
  const std::string out = folder.file("plan.json");
  const auto run = run_tenon({"plan", kSmallPair, "--out", out, "--quiet", "--time-limit", "1e10"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(plan::read_plan_file(out).stopped_by, "completed");
}

// The plan file records every option of the run by name, and --options-from takes
// them back: the second run is the first one again.
TEST(Plan, OptionsFromAPlanFileRepeatTheRun) {
  TempFolder folder;
  const std::string first = folder.file("first.json");
  const std::string again = folder.file("again.json");
  const std::vector<std::string> chosen{"--seed",
                                        "3",
                                        "--min-conflicts-walk",
                                        "0.1",
                                        "--restart-nodes",
                                        "8",
                                        "--max-reroutes",
                                        "1",
                                        "--min-conflicts-passes",
                                        "2",
                                        "--value-order",
                                        "shuffled",
                                        "--label-arc-consistency",
                                        "--target-regrasps",
                                        "0"};
  std::vector<std::string> args{"plan", kSmallChain, "--out", first, "--quiet"};
  args.insert(args.end(), chosen.begin(), chosen.end());
  ASSERT_EQ(run_tenon(args).exit_code, 0);
  const auto run =
      run_tenon({"plan", kSmallChain, "--options-from", first, "--out", again, "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto a = plan::read_plan_file(first);
  const auto b = plan::read_plan_file(again);
  EXPECT_EQ(a.options, b.options);
  EXPECT_EQ(b.options.at("seed"), "3");
  EXPECT_EQ(b.options.at("restart_nodes"), "8");
  EXPECT_EQ(b.options.at("label_arc_consistency"), "on");
  EXPECT_EQ(b.options.at("target_regrasps"), "0");
  EXPECT_EQ(b.seed, 3u);
  // The same plan, but for the times.
  const auto without_times = [](plan::PlanDocument plan) {
    plan.seconds = 0.0;
    for (auto& point : plan.trace) point.seconds = 0.0;
    return plan::to_json(plan);
  };
  EXPECT_EQ(without_times(a), without_times(b));
  // A flag given beside --options-from wins over the file.
  const std::string third = folder.file("third.json");
  ASSERT_EQ(run_tenon({"plan", kSmallChain, "--options-from", first, "--seed", "4", "--out", third,
                       "--quiet"})
                .exit_code,
            0);
  const auto c = plan::read_plan_file(third);
  EXPECT_EQ(c.options.at("seed"), "4");
  EXPECT_EQ(c.options.at("restart_nodes"), "8");
}

TEST(Plan, RecordsEveryOptionAndTheDiscretization) {
  TempFolder folder;
  const std::string out = folder.file("plan.json");
  ASSERT_EQ(run_tenon({"plan", kSmallPair, "--out", out, "--quiet"}).exit_code, 0);
  std::vector<std::string> keys;
  for (const auto& [key, value] : plan::read_plan_file(out).options) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{
                      "base_distance_step", "base_yaw_step", "grasp_step", "label_arc_consistency",
                      "local_search", "max_reroutes", "min_conflicts_passes", "min_conflicts_start",
                      "min_conflicts_steps", "min_conflicts_walk", "planner", "regrasp_cost",
                      "restart_nodes", "seed", "target_regrasps", "time_limit", "value_order",
                      "warm_start_passes", "warm_start_patience"}));
}

// The flags come from the parameter descriptions, checks included; a bad value is invalid input.
TEST(Plan, RefusesOptionValuesOutOfRange) {
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--min-conflicts-passes", "0"},
        {"--min-conflicts-steps", "0"},
        {"--min-conflicts-walk", "2"},
        {"--restart-nodes", "-1"},
        {"--max-reroutes", "many"},
        {"--time-limit", "0"},
        {"--local-search", "tabu"},
        {"--planner", "greedy"}}) {
    std::vector<std::string> args{"plan", kSmallPair, "--quiet"};
    args.insert(args.end(), bad.begin(), bad.end());
    SCOPED_TRACE(command_line(args));
    const auto run = run_tenon(args);
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_TRUE(run.out.empty());
  }
}

TEST(Help, PlanAndBenchListEveryOptionOfTheRegistry) {
  const auto plan = run_tenon({"plan", "--help"});
  const auto bench = run_tenon({"bench", "--help"});
  ASSERT_EQ(plan.exit_code, 0);
  ASSERT_EQ(bench.exit_code, 0);
  for (const planners::Parameter& parameter : planners::parameters()) {
    EXPECT_NE(plan.out.find(parameter.flag()), std::string::npos) << parameter.flag();
    if (!parameter.run_level) {
      EXPECT_NE(bench.out.find(parameter.flag()), std::string::npos) << parameter.flag();
    }
  }
  EXPECT_NE(plan.out.find("--options-from"), std::string::npos);
}

// A bad problem file: the text of small_pair.yaml with one edit, and the line the error is on.
struct BadProblem {
  std::string name;
  std::string find;
  std::string replace;
  bool line_known = true;  // a YAML syntax error may be reported where the parser noticed it
};

std::vector<BadProblem> bad_problems() {
  return {
      {"unknown_part", "pick: rod,", "pick: no_such_part,"},
      {"non_unit_quaternion", "pose: {xyz: [2.0, -2.0, 0.169]}",
       "pose: {xyz: [2.0, -2.0, 0.169], quaternion: [1, 0, 0, 0.5]}"},
      {"yaml_syntax_error", "[2.0, -2.0, 0.169]}}", "[2.0, -2.0, 0.169}}", false},
  };
}

class BadProblemFile : public ::testing::TestWithParam<BadProblem> {
 protected:
  void SetUp() override {
    const std::string text = slurp(kSmallPair);
    const auto at = text.find(GetParam().find);
    ASSERT_NE(at, std::string::npos) << GetParam().find;
    line_ =
        1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
    std::string edited = text;
    edited.replace(at, GetParam().find.size(), GetParam().replace);
    problem_ = folder_.file("bad.yaml");
    std::ofstream(problem_) << edited;
    // A plan file to pass to validate; the problem is read first and is what fails.
    plan_ = folder_.file("plan.json");
    std::ofstream(plan_) << "{}";
  }

  void expect_input_error(const tenon::testing::ProcessResult& run) const {
    EXPECT_EQ(run.exit_code, 2) << run.err;
    if (GetParam().line_known) {
      EXPECT_NE(run.err.find(problem_ + ":" + std::to_string(line_) + ":"), std::string::npos)
          << "expected " << problem_ << ":" << line_ << " in:\n"
          << run.err;
    } else {
      EXPECT_TRUE(std::regex_search(
          run.err,
          std::regex(std::regex_replace(problem_, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
                     ":[1-9][0-9]*:")))
          << run.err;
    }
  }

  TempFolder folder_;
  std::string problem_;
  std::string plan_;
  int line_ = 0;
};

TEST_P(BadProblemFile, PlanExitsTwoNamingTheLineAndWritesNothing) {
  const std::string out = folder_.file("out.json");
  const auto run = run_tenon({"plan", problem_, "--out", out});
  expect_input_error(run);
  for (const auto& entry : std::filesystem::directory_iterator(folder_.path())) {
    EXPECT_EQ(entry.path().filename().string().rfind("out.json", 0), std::string::npos)
        << entry.path();
  }
  EXPECT_TRUE(run.out.empty()) << run.out;
}

TEST_P(BadProblemFile, DomainsExitsTwoNamingTheLine) {
  const auto run = run_tenon({"domains", problem_});
  expect_input_error(run);
  EXPECT_TRUE(run.out.empty()) << run.out;
}

TEST_P(BadProblemFile, ValidateExitsTwoNamingTheLine) {
  const auto run = run_tenon({"validate", problem_, plan_});
  expect_input_error(run);
}

INSTANTIATE_TEST_SUITE_P(Cases, BadProblemFile, ::testing::ValuesIn(bad_problems()),
                         [](const auto& info) { return info.param.name; });

TEST(Validate, MissingPlanFileExitsTwo) {
  TempFolder folder;
  const std::string missing = folder.file("no_such_plan.json");
  const auto run = run_tenon({"validate", kSmallPair, missing});
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find(missing), std::string::npos) << run.err;
}

TEST(Validate, MalformedPlanJsonExitsTwo) {
  TempFolder folder;
  const std::string broken = folder.file("broken.json");
  std::ofstream(broken) << "{\"format\": \"tenon-plan\", \"version\": 1,";
  const auto run = run_tenon({"validate", kSmallPair, broken});
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find(broken), std::string::npos) << run.err;
}

TEST(Validate, PlanMissingAFieldExitsTwoNamingIt) {
  TempFolder folder;
  const std::string out = folder.file("plan.json");
  ASSERT_EQ(run_tenon({"plan", kSmallPair, "--out", out, "--quiet"}).exit_code, 0);
  std::string text = slurp(out);
  const auto at = text.find("\"potential_transfers\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string("\"potential_transfers\"").size(), "\"potential_transfer\"");
  std::ofstream(out, std::ios::trunc) << text;
  const auto run = run_tenon({"validate", kSmallPair, out});
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("potential_transfers"), std::string::npos) << run.err;
}

// A number beyond a double is bad input at its JSON path (exit 2), not an internal error (exit 1).
TEST(Validate, ANumberBeyondADoubleExitsTwoNamingItsPath) {
  TempFolder folder;
  const std::string out = folder.file("plan.json");
  ASSERT_EQ(run_tenon({"plan", kSmallPair, "--out", out, "--quiet"}).exit_code, 0);
  std::string text = slurp(out);
  const auto at = text.find("\"seconds\": ");
  ASSERT_NE(at, std::string::npos);
  const auto end = text.find_first_of(",\n", at);
  text.replace(at, end - at, "\"seconds\": 1e999");
  std::ofstream(out, std::ios::trunc) << text;
  const auto run = run_tenon({"validate", kSmallPair, out});
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("$.seconds: number 1e999 is out of range"), std::string::npos) << run.err;
}

// --out is checked before the problem is read: a plan that cannot be written costs no planning.
TEST(Output, PlanRefusesAnUnwritableOutBeforeAnyWork) {
  TempFolder folder;
  std::filesystem::create_directory(folder.file("folder"));
  for (const std::string& out :
       {folder.file("missing/plan.json"), folder.file("folder"), std::string("/sys/plan.json")}) {
    SCOPED_TRACE(out);
    const auto run = run_tenon({"plan", kSmallPair, "--out", out});
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_NE(run.err.find("cannot write '" + out + "'"), std::string::npos) << run.err;
    EXPECT_EQ(run.err.find("building the domains"), std::string::npos) << run.err;
  }
}

TEST(Output, PlanRefusesToReplaceItsProblemFile) {
  TempFolder folder;
  const std::string problem = folder.file("pair.yaml");
  std::filesystem::copy_file(kSmallPair, problem);
  std::filesystem::create_directory(folder.file("sub"));
  for (const std::string& out : {problem, folder.file("sub/../pair.yaml")}) {
    const auto run = run_tenon({"plan", problem, "--out", out, "--quiet"});
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_NE(run.err.find("it is the input file"), std::string::npos) << run.err;
  }
  EXPECT_EQ(slurp(problem), slurp(kSmallPair));
}

TEST(Output, PlanWritesAFifoInPlace) {
  TempFolder folder;
  const std::string fifo = folder.file("plan-pipe");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  const auto run = run_tenon({"plan", kSmallPair, "--out", fifo, "--quiet"});
  reader.join();
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(plan::parse_plan(received, fifo).problem_name, "small_pair");
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
}

TEST(Output, GenerateViewAndBenchRefuseAnUnwritableOutBeforeAnyWork) {
  TempFolder folder;
  const std::string missing = folder.file("missing/out.yaml");
  auto run = run_tenon({"generate", "grid", "2", "--out", missing});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("cannot write '" + missing + "'"), std::string::npos) << run.err;
  run = run_tenon({"view", kSmallPair, "--out", folder.path().string()});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("it is a folder"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("building the domains"), std::string::npos) << run.err;
  run = run_tenon({"view", kSmallPair, "--out", kSmallPair});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("it is the input file"), std::string::npos) << run.err;
  const std::string file = folder.file("results");
  std::ofstream(file) << "a file, not a folder";
  run = run_tenon({"bench", kSmallPair, "--out", file, "--seeds", "1"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("cannot write '" + file + "': it is a file, not a folder"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(slurp(file), "a file, not a folder");
}

// small_pair with the join lifted 3 m above the floor, out of every robot's reach.
class InfeasibleProblem : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string text = slurp(kSmallPair);
    const std::string find = "pose: {xyz: [1.0, 0.0, 0.10]}";
    const auto at = text.find(find);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, find.size(), "pose: {xyz: [1.0, 0.0, 3.0]}");
    problem_ = folder_.file("out_of_reach.yaml");
    std::ofstream(problem_) << text;
  }
  TempFolder folder_;
  std::string problem_;
};

TEST_F(InfeasibleProblem, DomainsExitsThreeNamingTheOperationAndInput) {
  const auto run = run_tenon({"domains", problem_});
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_NE(run.err.find("operation join, input plate"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("operation join, input rod"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("out of reach"), std::string::npos) << run.err;
}

TEST_F(InfeasibleProblem, PlanExitsThreeNamingTheOperationAndInputAndWritesNothing) {
  const std::string out = folder_.file("plan.json");
  const auto run = run_tenon({"plan", problem_, "--out", out});
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_NE(run.err.find("operation join, input plate"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_TRUE(run.out.empty());
}

}  // namespace
}  // namespace tenon::cli
