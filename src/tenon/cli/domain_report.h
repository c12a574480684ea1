#pragma once

#include "tenon/domain/domain.h"
#include "tenon/scene/problem.h"

namespace tenon::cli {

// Prints one line on stderr for every variable with an empty domain, naming the operation and
// input, why every candidate was rejected and what to try. Returns true if there were any.
bool report_empty_domains(const scene::Problem& problem, const domain::Domains& domains);

}  // namespace tenon::cli
