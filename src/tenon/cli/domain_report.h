#pragma once

#include <ostream>

#include "tenon/core/stop.h"
#include "tenon/domain/domain.h"
#include "tenon/scene/problem.h"

namespace tenon::cli {

// Builds the domains, telling stderr what it builds unless `quiet` (a line of variables built on a
// terminal, one line otherwise). `stop` may be null.
domain::Domains build_domains_telling(const scene::Problem& problem, int threads, bool quiet,
                                      const StopConditionPtr& stop);

// Prints one line on stderr for every variable with an empty domain, naming the operation and
// input, why every candidate was rejected and what to try. Returns true if there were any.
bool report_empty_domains(const scene::Problem& problem, const domain::Domains& domains);

// One line for every part whose grasps were generated on meshes: how many grasps it got, from how
// many contacts and poses, and why candidates were dropped. Nothing for a part without meshes.
void print_mesh_grasps(const scene::Problem& problem, std::ostream& out);

}  // namespace tenon::cli
