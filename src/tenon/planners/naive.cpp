// The baseline of Section IV: the connected CSP with every transfer constraint, solved whole by
// backtracking; when it has no solution, one transfer constraint is dropped, then two, and so on.
// The first solution found has the fewest regrasps, so a finished run is optimal.

#include "tenon/csp/backtracking.h"
#include "tenon/planners/combinations.h"
#include "tenon/planners/planner.h"

namespace tenon::planners {
namespace {

class NaivePlanner final : public Planner {
 public:
  NaivePlanner() : Planner(naive_planner_info()) {}

 protected:
  void run(Run& run) override {
    const auto& slots = run.csp.slots();
    const auto& model = run.csp.model();
    std::vector<VariableId> all;
    for (const auto& v : run.csp.domains().variables) all.push_back(v.id);

    for (std::size_t dropped = 0; dropped <= slots.size(); ++dropped) {
      const std::size_t kept = slots.size() - dropped;
      for (SubsetCursor subsets(slots.size(), kept); subsets.valid(); subsets.advance()) {
        std::vector<std::size_t> radices;
        for (std::size_t s : subsets.subset()) radices.push_back(slots[s].candidates.size());
        for (ProductCursor product(radices); product.valid(); product.advance()) {
          csp::SearchSpec spec;
          spec.free = all;
          spec.stop = run.stop();
          spec.value_order = csp::ValueOrder::kShuffled;
          spec.label_arc_consistency = run.options.label_arc_consistency;
          for (std::size_t i = 0; i < kept; ++i) {
            spec.imposed.push_back(
                slots[subsets.subset()[i]].candidates[product.digits()[i]].constraint);
          }
          run.progress(static_cast<int>(kept));
          const auto outcome = csp::backtracking(model, spec, run.rng);
          run.count_solver_call(outcome.stats.nodes);
          if (outcome.solved()) {
            run.offer(outcome.assignment, static_cast<int>(kept));
            run.result.optimal = true;
            return;
          }
          if (outcome.status == csp::SearchStatus::kStopped) {
            run.result.stopped_by = outcome.stop_reason;
            return;
          }
        }
      }
    }
    // Even with every transfer dropped there is no solution: some operation is infeasible.
    run.result.status = PlannerResult::Status::kInfeasible;
    run.result.infeasible_reason = "no operation-by-operation solution exists at this resolution";
  }
};

}  // namespace

const PlannerInfo& naive_planner_info() {
  static const PlannerInfo info{
      .name = kNaivePlanner,
      .help =
          "the baseline of Section IV: the coupled CSP solved whole, dropping transfers one "
          "at a time; its first plan is optimal",
      .anytime = false,
      .proves_optimality = [](const PlannerOptions&) { return true; },
      .parameters = {"label_arc_consistency"},
      .make = [] { return std::make_unique<NaivePlanner>(); },
  };
  return info;
}

}  // namespace tenon::planners
