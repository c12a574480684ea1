#pragma once

#include <CLI/CLI.hpp>

#include <map>
#include <string>
#include <vector>

#include "tenon/planners/parameters.h"

namespace tenon::cli {

// Command-line flags generated from the planners' parameter descriptions: one per parameter,
// named Parameter::flag(), with its help, default and check. A bool parameter is a flag without
// a value. Keep the object alive while the command line is parsed and read.
class ParameterFlags {
 public:
  ParameterFlags(CLI::App& command, std::vector<const planners::Parameter*> parameters);
  ParameterFlags(const ParameterFlags&) = delete;
  ParameterFlags& operator=(const ParameterFlags&) = delete;

  // The values given on the command line (not the defaults), as texts by parameter name.
  [[nodiscard]] std::map<std::string, std::string> given() const;

 private:
  std::vector<const planners::Parameter*> parameters_;
  std::map<std::string, CLI::Option*> options_;
  std::map<std::string, std::string> texts_;  // map nodes stay put: CLI11 writes into them
  std::map<std::string, bool> switches_;
};

// The resolution overrides' flags (planners::resolution_parameters()), for every command that
// builds domains.
class ResolutionFlags {
 public:
  explicit ResolutionFlags(CLI::App& command)
      : flags_(command, planners::resolution_parameter_list()) {}
  // The override the flags given ask for (empty when none was given).
  [[nodiscard]] scene::ResolutionOverride given() const {
    return planners::resolution_override(flags_.given(), "the command line");
  }

 private:
  ParameterFlags flags_;
};

// Every parameter, run-level and planner ones, for `tenon plan`.
std::vector<const planners::Parameter*> all_parameters();

}  // namespace tenon::cli
