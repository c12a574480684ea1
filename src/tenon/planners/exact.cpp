// The exact planner: the grasp CSP is tree-structured (every assembly feeds at most one later
// operation, and a transfer couples an operation only to the one that made its input, only
// through the grasp), so cluster-tree elimination over the operations solves it exactly, from the
// leaves to the root (csp::solve_tree).

#include <algorithm>
#include <atomic>
#include <thread>

#include "tenon/csp/tree_elimination.h"
#include "tenon/planners/planner.h"

namespace tenon::planners {
namespace {

// The robot-robot collision query without its memo, which is not thread-safe: the tree solver
// keeps every answer it needs in its compatibility rows.
class CollisionCompatibility final : public csp::ConcurrentCompatibility {
 public:
  explicit CollisionCompatibility(const domain::RobotCollisionQuery& query) : query_(query) {}
  bool consistent(VariableId x, ValueId u, VariableId y, ValueId v) const override {
    return !query_.collide_uncached(x, u, y, v);
  }

 private:
  const domain::RobotCollisionQuery& query_;
};

// One cluster per operation; the producer of each sequential pair links to the consumer's
// variable that holds what it made, at the pair's regrasp cost.
csp::TreeCsp grasp_tree(GraspCsp& csp) {
  csp::TreeCsp tree;
  tree.model = &csp.model();
  const auto& problem = csp.problem();
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    tree.clusters.push_back(csp.operation_variables(OperationId(o)));
  }
  tree.links.resize(tree.clusters.size());
  for (std::size_t s = 0; s < csp.slots().size(); ++s) {
    const TransferSlot& slot = csp.slot(SlotIndex(s));
    auto& link = tree.links.at(slot.pair.producer.index());
    if (link) throw Error("exact planner: an operation's output goes to two operations");
    link = csp::TreeLink{slot.pair.consumer.index(), slot.consumer_variable,
                         csp.regrasp_cost(SlotIndex(s))};
  }
  return tree;
}

// One thread unless asked for more: the label queries of one operation run in parallel give the
// same plan, but how many searches they take depends on which finishes first, so a work budget
// would stop them at different points from run to run.
int thread_count(const PlannerOptions& options) {
  return options.threads > 0 ? options.threads : 1;
}

class ExactPlanner final : public Planner {
 public:
  ExactPlanner() : Planner(exact_planner_info()) {}

 protected:
  void run(Run& run) override {
    const csp::TreeCsp base = grasp_tree(run.csp);
    const CollisionCompatibility compatibility(run.csp.collision_query());
    csp::TreeCsp tree = base;
    tree.compatibility = &compatibility;
    csp::TreeSolveOptions options;
    options.threads = thread_count(run.options);
    options.stop = run.stop();
    options.on_improvement = [&run](const csp::Assignment& plan, double) {
      run.offer(plan, run.csp.transfer_count(plan));
    };
    options.on_lower_bound = [&run](double bound) { run.raise_lower_bound(bound); };
    // One search at a time (the tree solver serializes these calls), from any of its threads.
    options.on_search = [&run](std::uint64_t nodes) {
      run.count_solver_call(nodes);
      run.progress(run.best() ? run.csp.transfer_count(*run.best()) : 0);
    };
    const csp::TreeOutcome outcome = csp::solve_tree(tree, options);
    finish(run, outcome);
  }

 private:
  static void finish(Run& run, const csp::TreeOutcome& outcome) {
    switch (outcome.status) {
      case csp::TreeStatus::kOptimal:
        run.raise_lower_bound(outcome.lower_bound);
        run.result.optimal = true;
        return;
      case csp::TreeStatus::kInfeasible:
        run.result.status = PlannerResult::Status::kInfeasible;
        run.result.infeasible_reason = infeasible_reason(run.csp, *outcome.infeasible);
        return;
      case csp::TreeStatus::kStopped:
        run.result.stopped_by = outcome.stop_reason;
        return;
    }
  }

  static std::string infeasible_reason(const GraspCsp& csp,
                                       const csp::TreeInfeasibility& infeasible) {
    const auto& domains = csp.domains();
    const auto& operation = csp.problem().operations.at(infeasible.cluster);
    std::string text = "operation " + operation.name + ": ";
    const auto input_name = [&](VariableId x) {
      const auto& variable = domains.variable(x);
      return "'" + csp.problem().assembly(variable.assembly).name + "'";
    };
    const auto& conflict = infeasible.conflict;
    if (conflict.size() == 1) {
      const auto& variable = domains.variable(conflict[0]);
      return text + "no robot configuration holds input " + input_name(conflict[0]) + " (" +
             variable.stats.summary() + ")";
    }
    if (conflict.size() == 2) {
      return text + "the robots holding " + input_name(conflict[0]) + " and " +
             input_name(conflict[1]) + " collide in every pair of their configurations";
    }
    return text + "no collision-free assignment of its " + std::to_string(conflict.size()) +
           " robots exists at this resolution (every two of them can be placed, all together "
           "cannot)";
  }
};

}  // namespace

const PlannerInfo& exact_planner_info() {
  static const PlannerInfo info{
      .name = kExactPlanner,
      .help =
          "cluster-tree elimination over the assembly tree, leaves to root: the all-regrasps "
          "plan first, then better ones; a finished run is optimal, a stopped one gives a proven "
          "lower bound",
      .anytime = true,
      .proves_optimality = [](const PlannerOptions&) { return true; },
      .parameters = {},
      .make = [] { return std::make_unique<ExactPlanner>(); },
  };
  return info;
}

}  // namespace tenon::planners
