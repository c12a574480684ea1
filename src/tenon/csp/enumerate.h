#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "tenon/csp/assignment.h"
#include "tenon/csp/model.h"
#include "tenon/csp/search.h"

namespace tenon::csp {

// The largest number of candidate assignments enumerate_solutions agrees to try.
inline constexpr std::size_t kMaxEnumeration = 10'000'000;

// Every solution of the search spec by brute force: each combination of values of the free
// variables is checked with check_assignment, in lexicographic order of spec.free. Ignores the
// stop condition, budget and value order. For tests and tiny problems: throws Error when the
// free domains multiply to more than kMaxEnumeration.
std::vector<Assignment> enumerate_solutions(
    const Model& model, const SearchSpec& spec,
    std::size_t max_solutions = std::numeric_limits<std::size_t>::max());

}  // namespace tenon::csp
