// The conformance suite every planner of the registry must pass, on small problems
// where every planner runs to its end: stopping at once, stopping from another thread, the same
// plan for the same seed, valid plans, a trace that never gets worse, consistent status fields.

#include <gtest/gtest.h>

#include <algorithm>

#include <future>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "planners/budget.h"
#include "planners/small_problems.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/parameters.h"
#include "tenon/planners/plan_export.h"
#include "tenon/planners/planner.h"
#include "tenon/validate/validate.h"

namespace tenon::planners {
namespace {

using tenon::testing::data_file;
using tenon::testing::loaded;
using tenon::testing::solve_within;

// Solver calls within which every variant finishes on every small problem.
constexpr std::uint64_t kRunToEndCalls = 2000;

// One planner with one choice of options: its defaults, or one parameter it reads at another
// value than the default.
struct PlannerVariant {
  std::string planner;
  std::string parameter;  // empty: every option at its default
  std::string value;

  [[nodiscard]] const Parameter* described() const { return find_parameter(parameter); }
  [[nodiscard]] bool is_switch() const { return described()->type == ParameterType::kBool; }

  [[nodiscard]] std::string label() const {
    std::string s = planner;
    if (!parameter.empty()) s.append("_").append(parameter);
    if (!parameter.empty() && !is_switch()) s.append("_").append(value);
    std::replace(s.begin(), s.end(), '-', '_');
    return s;
  }

  [[nodiscard]] PlannerOptions options(std::uint64_t seed) const {
    RunOptions run;
    if (!parameter.empty()) apply_option_texts(run, {{parameter, value}}, label());
    run.planner_options.seed = seed;
    return run.planner_options;
  }

  // The flags of `tenon plan` that make this variant.
  [[nodiscard]] std::string flags() const {
    std::string text = "--planner " + planner;
    if (!parameter.empty()) text.append(" ").append(described()->flag());
    if (!parameter.empty() && !is_switch()) text.append(" ").append(value);
    return text;
  }
};

// The choices of a parameter other than its default; none for a number or an on/off switch.
std::vector<std::string> other_choices(const Parameter& parameter) {
  std::vector<std::string> values;
  if (parameter.type != ParameterType::kChoice) return values;
  for (const auto& choice : parameter.choices) {
    if (choice != parameter.default_text()) values.push_back(choice);
  }
  return values;
}

// Every planner of the registry with its defaults, and once more for every other choice of each
// choice parameter it reads: the choices pick among algorithms, each with its own guarantees.
// (Numbers are budgets and rates; the label arc consistency switch changes the propagation, not
// what a run may claim, and test_chair.cpp runs the naive planner with it.)
std::vector<PlannerVariant> all_variants() {
  std::vector<PlannerVariant> variants;
  for (const PlannerInfo& info : planner_registry()) {
    variants.push_back({std::string(info.name), "", ""});
    for (const std::string_view name : info.parameters) {
      const Parameter* parameter = find_parameter(name);
      if (parameter == nullptr) continue;  // test_registry fails on it
      for (const auto& value : other_choices(*parameter)) {
        variants.push_back({std::string(info.name), parameter->name, value});
      }
    }
  }
  return variants;
}

struct Case {
  PlannerVariant planner;
  std::string problem;  // file stem under tests/data
};

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (const auto& variant : all_variants()) {
    for (const auto& problem : tenon::testing::small_problem_names())
      cases.push_back({variant, problem});
  }
  return cases;
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return info.param.planner.label() + "_" + info.param.problem;
}

// Records every new best plan.
class Recorder : public PlannerObserver {
 public:
  void on_new_best(const plan::TracePoint& point, const csp::Assignment& best) override {
    points.push_back(point);
    plans.push_back(best);
  }
  std::vector<plan::TracePoint> points;
  std::vector<csp::Assignment> plans;
};

// Blocks the planner's thread at the first event of the chosen kind until another thread has
// raised the stop flag, so the flag is raised after that event and before the planner goes on.
class RaiseFlagOnFirstEvent : public PlannerObserver {
 public:
  enum class Trigger { kFirstPlan, kFirstProgress };
  explicit RaiseFlagOnFirstEvent(Trigger trigger) : trigger_(trigger) {}

  void on_new_best(const plan::TracePoint& point, const csp::Assignment&) override {
    plans_seen.push_back(point);
    if (trigger_ == Trigger::kFirstPlan) fire();
  }
  void on_progress(int, int, double) override {
    if (trigger_ == Trigger::kFirstProgress) fire();
  }

  std::future<void> seen() { return seen_.get_future(); }
  std::promise<void>& raised() { return raised_; }
  std::vector<plan::TracePoint> plans_seen;
  bool fired = false;

 private:
  void fire() {
    if (fired) return;
    fired = true;
    seen_.set_value();
    raised_.get_future().wait();
  }
  Trigger trigger_;
  std::promise<void> seen_;
  std::promise<void> raised_;
};

class PlannerConformance : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    const auto& loaded_problem = loaded(data_file(GetParam().problem + ".yaml"));
    problem_ = &loaded_problem.problem;
    domains_ = &loaded_problem.domains;
    ASSERT_TRUE(domains_->empty_variables().empty())
        << GetParam().problem << " has an empty domain";
    planner_ = make_planner(GetParam().planner.planner);
  }

  [[nodiscard]] PlannerOptions options(std::uint64_t seed) const {
    return GetParam().planner.options(seed);
  }

  // Reproduces a failure: the planner, its options and the problem.
  [[nodiscard]] std::string context(std::uint64_t seed) const {
    return "reproduce: tenon plan " + data_file(GetParam().problem + ".yaml") + " " +
           GetParam().planner.flags() + " --seed " + std::to_string(seed);
  }

  // A run to the planner's end: the small problems need far fewer solver calls than this.
  PlannerResult run_to_end(GraspCsp& csp, std::uint64_t seed, PlannerObserver* observer = nullptr) {
    return solve_within(*planner_, csp, options(seed),
                        {.budget = {.solver_calls = kRunToEndCalls}, .observer = observer});
  }

  [[nodiscard]] std::vector<validate::Violation> violations_of(const GraspCsp& csp,
                                                               const PlannerResult& result) const {
    const auto document =
        make_plan_document(csp, result, std::string(planner_->name()), result_seed_, {});
    return validate::validate_plan(*problem_, document).violations;
  }

  const scene::Problem* problem_ = nullptr;
  const domain::Domains* domains_ = nullptr;
  std::unique_ptr<Planner> planner_;
  std::uint64_t result_seed_ = 1;
};

std::string describe(const std::vector<validate::Violation>& violations) {
  std::ostringstream out;
  for (const auto& v : violations) {
    out << "[" << v.kind << "] " << v.operation << " " << v.input << ": " << v.message << "\n";
  }
  return out.str();
}

TEST_P(PlannerConformance, StopsAtOnceOnAnExpiredDeadline) {
  SCOPED_TRACE(context(1));
  GraspCsp csp(*problem_, *domains_);
  Recorder recorder;
  const auto result = planner_->solve(csp, options(1), stop_after(0.0), &recorder);
  EXPECT_EQ(result.stopped_by, StopReason::kTimeLimit);
  EXPECT_EQ(result.status, PlannerResult::Status::kNoPlan);
  EXPECT_FALSE(result.best.has_value());
  EXPECT_FALSE(result.optimal);
  EXPECT_TRUE(result.trace.empty());
  EXPECT_TRUE(recorder.points.empty());
}

TEST_P(PlannerConformance, StopsAtOnceOnAFlagRaisedBeforeTheStart) {
  SCOPED_TRACE(context(1));
  GraspCsp csp(*problem_, *domains_);
  auto flag = std::make_shared<StopFlag>();
  flag->request();
  const auto result = planner_->solve(csp, options(1), stop_on_flag(flag));
  EXPECT_EQ(result.stopped_by, StopReason::kInterrupt);
  EXPECT_EQ(result.status, PlannerResult::Status::kNoPlan);
  EXPECT_FALSE(result.best.has_value());
  EXPECT_TRUE(result.trace.empty());
}

TEST_P(PlannerConformance, StopsWhenAnotherThreadRaisesTheFlagAfterTheFirstPlan) {
  SCOPED_TRACE(context(1));
  GraspCsp csp(*problem_, *domains_);
  auto flag = std::make_shared<StopFlag>();
  RaiseFlagOnFirstEvent observer(RaiseFlagOnFirstEvent::Trigger::kFirstPlan);
  auto seen = observer.seen();
  std::thread raiser([&] {
    seen.wait();
    flag->request();
    observer.raised().set_value();
  });
  const auto result = solve_within(*planner_, csp, options(1),
                                   {.budget = {.solver_calls = kRunToEndCalls},
                                    .also = {stop_on_flag(flag)},
                                    .observer = &observer});
  raiser.join();
  ASSERT_TRUE(observer.fired) << "no plan was reported to the observer";
  ASSERT_TRUE(result.best.has_value());
  EXPECT_EQ(result.status, PlannerResult::Status::kPlanFound);
  // Nothing better may be found once the flag is up: the first plan is the result.
  ASSERT_EQ(result.trace.size(), 1u);
  EXPECT_EQ(result.regrasps, observer.plans_seen.front().regrasps);
  if (planner_->is_anytime()) {
    // The first plan of an anytime planner (each operation alone) is where it starts improving,
    // so it must have stopped on the flag, unless that plan needs no regrasp at all.
    if (result.regrasps > 0) {
      EXPECT_EQ(result.stopped_by, StopReason::kInterrupt);
    }
  } else {
    // A planner that is not anytime returns its first plan as its answer.
    EXPECT_TRUE(result.stopped_by == StopReason::kInterrupt ||
                (result.stopped_by == StopReason::kCompleted && result.optimal))
        << to_string(result.stopped_by);
  }
  EXPECT_TRUE(violations_of(csp, result).empty()) << describe(violations_of(csp, result));
}

TEST_P(PlannerConformance, StopsWhenAnotherThreadRaisesTheFlagBeforeAnyPlan) {
  SCOPED_TRACE(context(1));
  GraspCsp csp(*problem_, *domains_);
  auto flag = std::make_shared<StopFlag>();
  RaiseFlagOnFirstEvent observer(RaiseFlagOnFirstEvent::Trigger::kFirstProgress);
  auto seen = observer.seen();
  std::thread raiser([&] {
    seen.wait();
    flag->request();
    observer.raised().set_value();
  });
  const auto result = solve_within(*planner_, csp, options(1),
                                   {.budget = {.solver_calls = kRunToEndCalls},
                                    .also = {stop_on_flag(flag)},
                                    .observer = &observer});
  raiser.join();
  ASSERT_TRUE(observer.fired) << "the planner reported no progress";
  EXPECT_EQ(result.stopped_by, StopReason::kInterrupt);
  EXPECT_FALSE(result.optimal);
  // Whatever plan existed when the flag went up is kept, and none is found afterwards.
  EXPECT_EQ(result.trace.size(), observer.plans_seen.size());
  if (result.best) {
    EXPECT_TRUE(violations_of(csp, result).empty()) << describe(violations_of(csp, result));
  }
}

TEST_P(PlannerConformance, SameSeedGivesTheSamePlan) {
  for (const std::uint64_t seed : {1u, 7u}) {
    SCOPED_TRACE(context(seed));
    GraspCsp first_csp(*problem_, *domains_);
    GraspCsp second_csp(*problem_, *domains_);
    const auto first = run_to_end(first_csp, seed);
    const auto second = run_to_end(second_csp, seed);
    ASSERT_TRUE(first.best.has_value());
    ASSERT_TRUE(second.best.has_value());
    EXPECT_TRUE(*first.best == *second.best) << "the best assignments differ";
    EXPECT_EQ(first.regrasps, second.regrasps);
    EXPECT_EQ(first.transfer_via, second.transfer_via);
    EXPECT_EQ(first.optimal, second.optimal);
    EXPECT_EQ(first.stopped_by, second.stopped_by);
    EXPECT_EQ(first.solver_calls, second.solver_calls);
    ASSERT_EQ(first.trace.size(), second.trace.size());
    for (std::size_t i = 0; i < first.trace.size(); ++i) {
      EXPECT_EQ(first.trace[i].regrasps, second.trace[i].regrasps) << "trace point " << i;
      EXPECT_EQ(first.trace[i].transfers_imposed, second.trace[i].transfers_imposed)
          << "trace point " << i;
    }
  }
}

TEST_P(PlannerConformance, EveryPlanItReportsValidates) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(context(seed));
    result_seed_ = seed;
    GraspCsp csp(*problem_, *domains_);
    Recorder recorder;
    const auto result = run_to_end(csp, seed, &recorder);
    ASSERT_TRUE(result.best.has_value());
    ASSERT_EQ(recorder.plans.size(), result.trace.size());
    EXPECT_TRUE(recorder.plans.back() == *result.best);
    const auto final_violations = violations_of(csp, result);
    EXPECT_TRUE(final_violations.empty()) << describe(final_violations);
    // Every intermediate best plan is a complete, valid plan as well.
    for (std::size_t i = 0; i < recorder.plans.size(); ++i) {
      PlannerResult intermediate;
      intermediate.best = recorder.plans[i];
      intermediate.status = PlannerResult::Status::kPlanFound;
      intermediate.potential_transfers = csp.potential_transfers();
      intermediate.transfers = csp.transfer_count(recorder.plans[i]);
      intermediate.regrasps = csp.regrasps(recorder.plans[i]);
      EXPECT_EQ(intermediate.regrasps, recorder.points[i].regrasps) << "plan " << i;
      const auto violations = violations_of(csp, intermediate);
      EXPECT_TRUE(violations.empty()) << "plan " << i << ":\n" << describe(violations);
    }
  }
}

TEST_P(PlannerConformance, TraceNeverGetsWorse) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(context(seed));
    GraspCsp csp(*problem_, *domains_);
    const auto result = run_to_end(csp, seed);
    ASSERT_TRUE(result.best.has_value());
    ASSERT_FALSE(result.trace.empty());
    for (std::size_t i = 1; i < result.trace.size(); ++i) {
      EXPECT_LT(result.trace[i].regrasps, result.trace[i - 1].regrasps) << "trace point " << i;
      EXPECT_GE(result.trace[i].seconds, result.trace[i - 1].seconds) << "trace point " << i;
    }
    for (const auto& point : result.trace) {
      EXPECT_GE(point.seconds, 0.0);
      EXPECT_LE(point.seconds, result.seconds);
      EXPECT_GE(point.transfers_imposed, 0);
      EXPECT_LE(point.transfers_imposed, result.potential_transfers);
      EXPECT_GE(point.regrasps, 0);
      EXPECT_LE(point.regrasps, result.potential_transfers);
    }
    EXPECT_EQ(result.trace.back().regrasps, result.regrasps);
  }
}

TEST_P(PlannerConformance, StatusStoppedByAndOptimalAreConsistent) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(context(seed));
    GraspCsp csp(*problem_, *domains_);
    const auto result = run_to_end(csp, seed);
    EXPECT_EQ(result.status, PlannerResult::Status::kPlanFound);
    EXPECT_EQ(result.stopped_by, StopReason::kCompleted) << "the small problems run to the end";
    ASSERT_TRUE(result.best.has_value());
    EXPECT_EQ(result.potential_transfers, csp.potential_transfers());
    EXPECT_EQ(result.potential_transfers, static_cast<int>(problem_->sequential_pairs.size()));
    EXPECT_EQ(result.regrasps + result.transfers, result.potential_transfers);
    EXPECT_EQ(result.regrasps, csp.regrasps(*result.best));
    EXPECT_EQ(result.transfer_via, csp.transfers(*result.best));
    int held = 0;
    for (const auto& via : result.transfer_via) held += via.has_value() ? 1 : 0;
    EXPECT_EQ(held, result.transfers);
    // Optimal only when proved: by a planner that proves it, or with no regrasp left.
    if (result.optimal) {
      EXPECT_TRUE(planner_->proves_optimality(options(seed)) || result.regrasps == 0);
    }
    // A planner that proves optimality and ran to its end has proved it.
    if (planner_->proves_optimality(options(seed))) {
      EXPECT_TRUE(result.optimal);
    }
    if (result.regrasps == 0) {
      EXPECT_TRUE(result.optimal);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerConformance, ::testing::ValuesIn(all_cases()),
                         case_name);

TEST(PlannerRegistry, TheSuiteRunsEveryPlannerAndEveryChoiceOfItsOptions) {
  std::vector<std::string> labels;
  for (const auto& variant : all_variants()) labels.push_back(variant.label());
  EXPECT_EQ(labels,
            (std::vector<std::string>{
                "anytime", "anytime_local_search_complete", "anytime_local_search_decomposed",
                "anytime_value_order_shuffled", "anytime_min_conflicts_start_best", "naive",
                "exact", "exact_value_order_shuffled", "exact_min_conflicts_start_best"}));
}

}  // namespace
}  // namespace tenon::planners
