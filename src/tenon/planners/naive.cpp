// The baseline of Section IV: the connected CSP with every transfer constraint, solved whole by
// backtracking; when it has no solution, one transfer constraint is dropped, then two, and so on.
// The first solution found has the fewest regrasps, so a finished run is optimal. With unequal
// regrasp costs it goes on until no plan that drops more transfers can cost less than the best.

#include <algorithm>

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
    const std::vector<double> bounds = level_bounds(run.csp);
    for (std::size_t dropped = 0; dropped <= slots.size(); ++dropped) {
      if (proven(run, bounds[dropped])) return;
      const std::size_t kept = slots.size() - dropped;
      for (SubsetCursor subsets(slots.size(), kept); subsets.valid(); subsets.advance()) {
        if (run.best() && dropped_cost(run.csp, subsets.subset()) >= run.result.regrasp_cost) {
          continue;  // cannot beat the best
        }
        if (!solve_subset(run, subsets.subset())) return;  // stopped
        if (proven(run, bounds[dropped])) return;
      }
    }
    if (run.best()) {
      run.result.optimal = true;
      return;
    }
    // Even with every transfer dropped there is no solution: some operation is infeasible.
    run.result.status = PlannerResult::Status::kInfeasible;
    run.result.infeasible_reason = "no operation-by-operation solution exists at this resolution";
  }

 private:
  // Per number of dropped transfers, the least regrasp cost a plan dropping that many can have:
  // the sum of that many smallest costs.
  static std::vector<double> level_bounds(const GraspCsp& csp) {
    std::vector<double> costs;
    for (std::size_t s = 0; s < csp.slots().size(); ++s)
      costs.push_back(csp.regrasp_cost(SlotIndex(s)));
    std::sort(costs.begin(), costs.end());
    std::vector<double> bounds{0.0};
    for (const double cost : costs) bounds.push_back(bounds.back() + cost);
    return bounds;
  }

  // The regrasp cost of the slots left out of `kept` (sorted slot indices).
  static double dropped_cost(const GraspCsp& csp, const std::vector<std::size_t>& kept) {
    double cost = 0.0;
    std::size_t k = 0;
    for (std::size_t s = 0; s < csp.slots().size(); ++s) {
      if (k < kept.size() && kept[k] == s) {
        ++k;
      } else {
        cost += csp.regrasp_cost(SlotIndex(s));
      }
    }
    return cost;
  }

  // Whether the best plan is proven optimal: no plan that drops more is cheaper.
  static bool proven(Run& run, double bound) {
    if (!run.best() || run.result.regrasp_cost > bound) return false;
    run.result.optimal = true;
    return true;
  }

  // Every choice of candidate for the kept slots, until one solves; false when stopped.
  static bool solve_subset(Run& run, const std::vector<std::size_t>& kept) {
    const auto& slots = run.csp.slots();
    std::vector<std::size_t> radices;
    for (std::size_t s : kept) radices.push_back(slots[s].candidates.size());
    for (ProductCursor product(radices); product.valid(); product.advance()) {
      csp::SearchSpec spec;
      for (const auto& v : run.csp.domains().variables) spec.free.push_back(v.id);
      spec.stop = run.stop();
      spec.value_order = csp::ValueOrder::kShuffled;
      spec.label_arc_consistency = run.options.label_arc_consistency;
      for (std::size_t i = 0; i < kept.size(); ++i) {
        spec.imposed.push_back(slots[kept[i]].candidates[product.digits()[i]].constraint);
      }
      run.progress(static_cast<int>(kept.size()));
      const auto outcome = csp::backtracking(run.csp.model(), spec, run.rng);
      run.count_solver_call(outcome.stats.nodes);
      if (outcome.solved()) {
        // Any other candidate choice of these slots drops the same costs: this one is enough.
        run.offer(outcome.assignment, static_cast<int>(kept.size()));
        return true;
      }
      if (outcome.status == csp::SearchStatus::kStopped) {
        run.result.stopped_by = outcome.stop_reason;
        return false;
      }
    }
    return true;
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
