#pragma once

// Problems shared by the planner tests: loaded and their domains built once per test program.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tenon/domain/domain.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/scene/problem.h"

namespace tenon::testing {

inline std::string data_file(const std::string& name) {
  return std::string(TENON_SOURCE_DIR) + "/tests/data/" + name;
}

// A problem with its domains, built once and kept for the rest of the program.
struct LoadedProblem {
  scene::Problem problem;
  domain::Domains domains;
};

inline const LoadedProblem& loaded(const std::string& path) {
  static std::map<std::string, std::unique_ptr<LoadedProblem>> cache;
  auto& entry = cache[path];
  if (!entry) {
    auto problem = io::load_problem(path);
    domain::DomainOptions options;
    options.discretization = problem.discretization;
    auto domains = domain::build_domains(problem, options);
    entry = std::make_unique<LoadedProblem>(LoadedProblem{std::move(problem), std::move(domains)});
  }
  return *entry;
}

// The small problems every planner must finish on (tests/data/small_*.yaml).
inline std::vector<std::string> small_problem_names() {
  return {"small_pair", "small_chain", "small_tight"};
}

}  // namespace tenon::testing
