#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "tenon/cli/commands.h"
#include "tenon/cli/domain_report.h"
#include "tenon/cli/exit_codes.h"
#include "tenon/cli/parameter_flags.h"
#include "tenon/core/error.h"
#include "tenon/core/stop.h"
#include "tenon/domain/domain.h"
#include "tenon/io/problem_yaml.h"

namespace tenon::cli {
namespace {

struct DomainsOptions {
  std::string problem_file;
  bool json = false;
  int threads = 0;
  std::shared_ptr<ResolutionFlags> resolution;
};

using GraspSet = std::set<scene::GraspIdentity>;

GraspSet grasps_of(const domain::Variable& variable) {
  GraspSet seen;
  for (const auto& value : variable.values) seen.insert(value.identity());
  return seen;
}

// The grasps of the part a variable realizes, whichever arm realizes them.
std::size_t distinct_grasps(const domain::Variable& variable) {
  GraspSet seen;
  for (const auto& value : variable.values) seen.insert({value.part, value.grasp});
  return seen.size();
}

// For a sequential pair: how many grasp identities the consumer's variable shares with each input
// variable of the producer. A transfer needs at least one (a necessary, not sufficient, condition).
struct SharedGrasps {
  const scene::SequentialPair* pair = nullptr;
  std::vector<std::pair<std::string, std::size_t>> by_producer_input;
  [[nodiscard]] std::size_t total() const {
    std::size_t sum = 0;
    for (const auto& [name, count] : by_producer_input) sum += count;
    return sum;
  }
};

std::vector<SharedGrasps> shared_grasps(const scene::Problem& problem,
                                        const domain::Domains& domains) {
  std::vector<SharedGrasps> result;
  for (const auto& pair : problem.sequential_pairs) {
    SharedGrasps entry;
    entry.pair = &pair;
    const auto consumer =
        grasps_of(domains.variable(domains.variable_of(pair.consumer, pair.consumer_input)));
    for (const VariableId x : domains.of_operation[pair.producer.index()]) {
      const auto& variable = domains.variable(x);
      std::size_t shared = 0;
      for (const auto& grasp : grasps_of(variable)) shared += consumer.count(grasp);
      entry.by_producer_input.emplace_back(problem.assembly(variable.assembly).name, shared);
    }
    result.push_back(std::move(entry));
  }
  return result;
}

nlohmann::json stats_json(const domain::DomainStats& stats) {
  nlohmann::json obstacles = nlohmann::json::object();
  for (const auto& [name, count] : stats.obstacles) obstacles[name] = count;
  nlohmann::json parts = nlohmann::json::object();
  for (const auto& [name, count] : stats.parts) parts[name] = count;
  return {{"grasps", stats.grasps},
          {"candidates", stats.candidates()},
          {"accepted", stats.accepted},
          {"rejected",
           {{"out_of_reach", stats.unreachable_grasps},
            {"self_collision", stats.self_collision},
            {"floor", stats.floor},
            {"obstacles", obstacles},
            {"parts", parts},
            {"held_assembly", stats.held_assembly}}}};
}

// Per part whose grasps were generated on meshes, the counts behind MeshGraspStats::summary().
nlohmann::json mesh_grasps_json(const scene::Problem& problem) {
  nlohmann::json parts = nlohmann::json::array();
  for (const scene::Part& part : problem.parts) {
    const scene::MeshGraspStats& s = part.mesh_grasp_stats;
    if (s.contacts == 0) continue;
    parts.push_back({{"part", part.name},
                     {"grasps", part.grasps.size()},
                     {"contacts", s.contacts},
                     {"poses", s.poses},
                     {"kept", s.kept},
                     {"dropped",
                      {{"too_wide", s.too_wide},
                       {"normals_not_opposed", s.not_opposed},
                       {"pad_off_face", s.pad_off_face},
                       {"too_shallow", s.too_shallow},
                       {"duplicates", s.duplicates},
                       {"fingers_collide", s.fingers_collide},
                       {"palm_collides", s.palm_collides}}}});
  }
  return parts;
}

int run_domains(const DomainsOptions& options) {
  Stopwatch load_clock;
  const scene::Problem problem =
      io::load_problem(options.problem_file, options.resolution->given());
  const double load_seconds = load_clock.seconds();
  Stopwatch build_clock;
  domain::DomainOptions domain_options;
  domain_options.threads = options.threads;
  const domain::Domains domains = domain::build_domains(problem, domain_options);
  const double build_seconds = build_clock.seconds();

  if (options.json) {
    nlohmann::json out;
    out["problem"] = problem.name;
    out["problem_file"] = options.problem_file;
    out["load_seconds"] = load_seconds;
    out["build_seconds"] = build_seconds;
    out["total_values"] = domains.total_values();
    nlohmann::json operations = nlohmann::json::array();
    for (std::size_t o = 0; o < problem.operations.size(); ++o) {
      nlohmann::json variables = nlohmann::json::array();
      for (const VariableId id : domains.of_operation[o]) {
        const auto& variable = domains.variable(id);
        nlohmann::json entry = stats_json(variable.stats);
        entry["input"] = problem.assembly(variable.assembly).name;
        entry["values"] = variable.values.size();
        entry["grasps_represented"] = distinct_grasps(variable);
        variables.push_back(entry);
      }
      operations.push_back({{"operation", problem.operations[o].name}, {"variables", variables}});
    }
    out["operations"] = operations;
    nlohmann::json pairs = nlohmann::json::array();
    for (const auto& entry : shared_grasps(problem, domains)) {
      nlohmann::json by_input = nlohmann::json::object();
      for (const auto& [name, count] : entry.by_producer_input) by_input[name] = count;
      pairs.push_back({{"producer", problem.operation(entry.pair->producer).name},
                       {"consumer", problem.operation(entry.pair->consumer).name},
                       {"shared_grasps", by_input}});
    }
    out["sequential_pairs"] = pairs;
    if (nlohmann::json meshes = mesh_grasps_json(problem); !meshes.empty()) {
      out["mesh_grasps"] = meshes;
    }
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << "problem " << problem.name << ": " << problem.operations.size() << " operations, "
              << domains.variables.size() << " variables, " << domains.total_values()
              << " values (built in " << std::fixed << std::setprecision(2) << build_seconds
              << " s)\n";
    print_mesh_grasps(problem, std::cout);
    for (std::size_t o = 0; o < problem.operations.size(); ++o) {
      std::cout << "operation " << problem.operations[o].name << "\n";
      for (const VariableId id : domains.of_operation[o]) {
        const auto& variable = domains.variable(id);
        std::cout << "  input " << std::left << std::setw(16)
                  << problem.assembly(variable.assembly).name << std::right << std::setw(7)
                  << variable.values.size() << " values, " << std::setw(4)
                  << distinct_grasps(variable) << " of " << variable.stats.grasps
                  << " grasps represented; " << variable.stats.summary() << "\n";
      }
    }
    std::cout << "sequential pairs (grasps the consumer shares with each producer input; a "
                 "transfer needs one)\n";
    for (const auto& entry : shared_grasps(problem, domains)) {
      std::cout << "  " << problem.operation(entry.pair->producer).name << " -> "
                << problem.operation(entry.pair->consumer).name << ":";
      for (const auto& [name, count] : entry.by_producer_input)
        std::cout << " " << name << " " << count;
      if (entry.total() == 0) std::cout << "  (no transfer possible: a regrasp is needed)";
      std::cout << "\n";
    }
  }
  return report_empty_domains(problem, domains) ? status(ExitCode::kInfeasible) : 0;
}

}  // namespace

Command add_domains_command(CLI::App& app) {
  auto options = std::make_shared<DomainsOptions>();
  CLI::App* sub = app.add_subcommand(
      "domains",
      "Build every variable's domain of grasping configurations and report its size, "
      "the grasps it represents and why candidates were rejected");
  sub->add_option("problem", options->problem_file, "problem file (YAML)")->required();
  sub->add_flag("--json", options->json, "print JSON instead of a table");
  options->resolution = std::make_shared<ResolutionFlags>(*sub);
  sub->add_option("--threads", options->threads, "threads for building domains (0: all cores)")
      ->check(non_negative_number());
  return {sub, [options] { return run_domains(*options); }};
}

}  // namespace tenon::cli
