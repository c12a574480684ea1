#include "tenon/planners/plan_export.h"

#include <filesystem>

#include "tenon/core/error.h"
#include "tenon/plan/files.h"

namespace tenon::planners {
namespace {

plan::PlannedOperation planned_operation(const GraspCsp& csp, const csp::Assignment& best,
                                         OperationId id) {
  const auto& problem = csp.problem();
  const auto& domains = csp.domains();
  plan::PlannedOperation operation;
  operation.name = problem.operation(id).name;
  for (const VariableId x : domains.of_operation[id.index()]) {
    const auto& variable = domains.variable(x);
    const auto& value = variable.values.at(best.value(x).index());
    const auto& part = problem.part(value.part);
    plan::PlannedInput input;
    input.assembly = problem.assembly(variable.assembly).name;
    input.q = value.q;
    input.arm = value.arm + 1;  // 0 for mobile robots (arm -1)
    input.part = part.name;
    input.grasp_index = value.grasp;
    input.X_PG = part.grasps.at(value.grasp.index()).X_PG;
    operation.inputs.push_back(std::move(input));
  }
  return operation;
}

// `via`: the candidate that holds for the slot's pair, or none for a regrasp.
plan::PlannedPair planned_pair(const GraspCsp& csp, const TransferSlot& slot,
                               std::optional<CandidateIndex> via) {
  const auto& problem = csp.problem();
  const auto& consumer = problem.operation(slot.pair.consumer);
  plan::PlannedPair pair;
  pair.producer = problem.operation(slot.pair.producer).name;
  pair.consumer = consumer.name;
  pair.assembly = problem.assembly(consumer.input(slot.pair.consumer_input).assembly).name;
  pair.transfer = via.has_value();
  if (pair.transfer) {
    const auto& producer = problem.operation(slot.pair.producer);
    const InputIndex input = slot.candidate(*via).producer_input;
    pair.via_input = problem.assembly(producer.input(input).assembly).name;
  }
  return pair;
}

}  // namespace

plan::PlanDocument make_plan_document(const GraspCsp& csp, const PlannerResult& result,
                                      const std::string& planner, std::uint64_t seed,
                                      std::map<std::string, std::string> options) {
  if (!result.best) throw Error("no plan to write: the planner found none");
  const auto& problem = csp.problem();
  const auto& best = *result.best;
  plan::PlanDocument document;
  document.problem_file = problem.source_file;
  document.problem_name = problem.name;
  if (!problem.source_file.empty() && std::filesystem::exists(problem.source_file)) {
    document.problem_sha256 = plan::sha256_of_file(problem.source_file);
  }
  document.planner = planner;
  document.seed = seed;
  document.options = std::move(options);
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    document.operations.push_back(planned_operation(csp, best, OperationId(o)));
  }
  const auto via = csp.transfers(best);
  for (std::size_t s = 0; s < csp.slots().size(); ++s) {
    document.pairs.push_back(planned_pair(csp, csp.slots()[s], via[s]));
  }
  document.transfers = result.transfers;
  document.potential_transfers = result.potential_transfers;
  document.regrasps = result.regrasps;
  document.regrasp_cost = csp.regrasp_cost(best);
  document.optimal = result.optimal;
  document.lower_bound = result.lower_bound;
  document.stopped_by = std::string(to_string(result.stopped_by));
  document.trace = result.trace;
  document.seconds = result.seconds;
  return document;
}

}  // namespace tenon::planners
