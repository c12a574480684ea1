#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tenon/planners/planner.h"

namespace tenon::planners {

// One run of a planner: which planner, its options, and when to stop it.
struct RunOptions {
  std::string planner{default_planner().name};
  double time_limit = 60.0;              // s of planning, after the domains are built
  std::optional<double> regrasp_cost{};  // s per regrasp: the paper's stop rule; empty: off
  std::optional<int> target_regrasps{};  // stop once a plan has at most this many; empty: off
  PlannerOptions planner_options;        // the seed is here
  // Steps in place of the problem file's; applied when the problem is read. Not recorded as
  // options: the plan file records the discretization the run used.
  scene::ResolutionOverride resolution{};
};

// The stop condition of a run: its time limit, target and regrasp-cost rule, any of `extra`.
StopConditionPtr run_stop(const RunOptions& options,
                          std::shared_ptr<const PlannerProgress> progress,
                          std::vector<StopConditionPtr> extra = {});

enum class ParameterType { kBool, kInteger, kReal, kChoice };

std::string_view to_string(ParameterType type);

// One option of a run, described once: the CLI's flags and --help, the plan file's `options`,
// the bench's columns and docs/options.md all come from these descriptions.
//
// A value has one text form everywhere: bool "on" / "off", integers in decimal, reals in the
// shortest text that reads back to the same double, a choice by its name, and "off" for an
// optional value that is not set.
struct Parameter {
  std::string name;  // as recorded: snake_case
  ParameterType type = ParameterType::kBool;
  std::string help;                  // one line
  std::vector<std::string> choices;  // kChoice
  // kInteger, kReal: the allowed range.
  std::optional<double> minimum;
  bool minimum_excluded = false;  // minimum itself is not allowed
  std::optional<double> maximum;
  bool can_be_off = false;  // no value means "not used" (written "off"); there is no default
  // Read by the run as a whole rather than by some planners (planner, time limit, seed, ...).
  bool run_level = false;
  std::function<std::string(const RunOptions&)> get;
  // Sets the value from a text that check() accepted.
  std::function<void(RunOptions&, const std::string&)> set;

  // The command-line flag: "--" and the name with '-' for '_'.
  [[nodiscard]] std::string flag() const;
  [[nodiscard]] std::string default_text() const { return get(RunOptions{}); }
  // The default as --help and docs show it: "off" for an optional value, reals in their shortest
  // form ("60", where the recorded text is "60.000000").
  [[nodiscard]] std::string default_shown() const;
  // Empty when `text` is a value of this parameter; otherwise why not, e.g. "must be more than
  // zero, not 0".
  [[nodiscard]] std::string check(const std::string& text) const;
  // The range or choices in a few characters, e.g. "> 0", "in [0, 1]", "{aligned,best}".
  [[nodiscard]] std::string range_text() const;
};

// Every parameter: the run-level ones first (planner, time_limit, seed, regrasp_cost,
// target_regrasps), then those of PlannerOptions, each read by the planners that list it.
const std::vector<Parameter>& parameters();
// The PlannerOptions parameters only (the seed is run-level).
std::vector<const Parameter*> planner_parameters();
// Null when there is none of that name.
const Parameter* find_parameter(std::string_view name);
// The names of the planners that read a parameter (every planner for run-level ones).
std::vector<std::string> planners_reading(const Parameter& parameter);

// Every parameter's value as text, by name: what a plan file records so that the run can be
// repeated (tenon plan --options-from).
std::map<std::string, std::string> option_texts(const RunOptions& options);
// Sets the parameters named in `texts` and leaves out other names (a plan file also records the
// problem's discretization); throws Error naming the entry and `source` (where the texts came
// from, e.g. a plan file's name) for a bad value.
void apply_option_texts(RunOptions& options, const std::map<std::string, std::string>& texts,
                        const std::string& source);

// Real numbers as parameters write them: std::to_string's six decimals where they read back to
// the same double, otherwise the shortest text that does.
std::string real_text(double value);

// The options table of docs/options.md, in Markdown, from the descriptions above.
std::string options_table_markdown();

// The resolution overrides (base_distance_step, base_yaw_step_deg, grasp_step), for every command
// that builds domains: off by default (the problem file's steps), set in RunOptions::resolution.
// Apart from parameters(): a run does not record them, since the plan file records the
// discretization itself.
const std::vector<Parameter>& resolution_parameters();
std::vector<const Parameter*> resolution_parameter_list();
// The override that the texts by name (of resolution_parameters(), e.g. the flags given) ask for;
// throws Error naming `source` for a bad value.
scene::ResolutionOverride resolution_override(const std::map<std::string, std::string>& texts,
                                              const std::string& source);
// Their table in docs/options.md.
std::string resolution_table_markdown();

}  // namespace tenon::planners
