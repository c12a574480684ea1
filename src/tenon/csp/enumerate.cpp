#include "tenon/csp/enumerate.h"

#include <sstream>

#include "tenon/core/error.h"
#include "tenon/csp/search_problem.h"

namespace tenon::csp {

std::vector<Assignment> enumerate_solutions(const Model& model, const SearchSpec& spec,
                                            std::size_t max_solutions) {
  if (!spec.label_restrictions.empty()) {
    throw Error("enumerate_solutions: label restrictions are not supported");
  }
  const detail::SearchProblem problem = detail::make_search_problem(model, spec);
  std::size_t candidates = 1;
  for (VariableId x : problem.free) {
    const std::size_t size = model.domain_size(x);
    if (size == 0) return {};
    if (candidates > kMaxEnumeration / size) {
      std::ostringstream message;
      message << "enumerate_solutions: expected at most " << kMaxEnumeration
              << " candidate assignments; the free domains give more";
      throw Error(message.str());
    }
    candidates *= size;
  }

  std::vector<Assignment> solutions;
  Assignment candidate = problem.given;
  for (VariableId x : problem.free) candidate.assign(x, ValueId(std::size_t{0}));
  while (solutions.size() < max_solutions) {
    if (check_assignment(model, candidate, problem.imposed).none()) solutions.push_back(candidate);
    // Odometer step; the last free variable turns fastest.
    std::size_t i = problem.free.size();
    while (i > 0) {
      const VariableId x = problem.free[i - 1];
      const std::size_t next = candidate.value(x).index() + 1;
      if (next < model.domain_size(x)) {
        candidate.assign(x, ValueId(next));
        break;
      }
      candidate.assign(x, ValueId(std::size_t{0}));
      --i;
    }
    if (i == 0) break;
  }
  return solutions;
}

}  // namespace tenon::csp
