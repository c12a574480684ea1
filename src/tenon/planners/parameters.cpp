#include "tenon/planners/parameters.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <utility>

#include "tenon/core/error.h"

namespace tenon::planners {
namespace {

std::string on_off(bool value) {
  return value ? "on" : "off";
}

std::optional<std::uint64_t> parse_whole(const std::string& text) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

std::optional<double> parse_real(const std::string& text) {
  double value = 0.0;
  std::size_t used = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string bound_text(double bound) {
  if (bound == 0.0) return "zero";
  std::ostringstream text;
  text << bound;
  return text.str();
}

// Why a number is out of the parameter's range; empty when it is in.
std::string range_violation(const Parameter& parameter, double value, const std::string& text) {
  if (parameter.minimum) {
    const double low = *parameter.minimum;
    if (parameter.minimum_excluded && value <= low) {
      return "must be more than " + bound_text(low) + ", not " + text;
    }
    if (!parameter.minimum_excluded && value < low) {
      return "must be " + bound_text(low) + " or more, not " + text;
    }
  }
  if (parameter.maximum && value > *parameter.maximum) {
    return "must be at most " + bound_text(*parameter.maximum) + ", not " + text;
  }
  return {};
}

std::string value_check(const Parameter& parameter, const std::string& text) {
  switch (parameter.type) {
    case ParameterType::kBool:
      return text == "on" || text == "off" ? std::string()
                                           : "must be on or off, not '" + text + "'";
    case ParameterType::kInteger: {
      const auto value = parse_whole(text);
      if (!value) return "'" + text + "' is not a whole number of zero or more";
      return range_violation(parameter, static_cast<double>(*value), text);
    }
    case ParameterType::kReal: {
      const auto value = parse_real(text);
      if (!value) return "'" + text + "' is not a number";
      return range_violation(parameter, *value, text);
    }
    case ParameterType::kChoice:
      for (const auto& choice : parameter.choices) {
        if (choice == text) return {};
      }
      return "must be " + parameter.range_text() + ", not '" + text + "'";
  }
  return "unknown parameter type";
}

// The accessors of one PlannerOptions field, by its type.
template <typename Field>
void bind(Parameter& parameter, Field PlannerOptions::*field) {
  parameter.get = [field](const RunOptions& run) {
    if constexpr (std::is_same_v<Field, bool>) {
      return on_off(run.planner_options.*field);
    } else if constexpr (std::is_same_v<Field, double>) {
      return real_text(run.planner_options.*field);
    } else {
      return std::to_string(run.planner_options.*field);
    }
  };
  parameter.set = [field](RunOptions& run, const std::string& text) {
    if constexpr (std::is_same_v<Field, bool>) {
      run.planner_options.*field = text == "on";
    } else if constexpr (std::is_same_v<Field, double>) {
      run.planner_options.*field = *parse_real(text);
    } else {
      run.planner_options.*field = static_cast<Field>(*parse_whole(text));
    }
  };
}

template <typename Field>
Parameter field(std::string name, Field PlannerOptions::*member, std::string help) {
  Parameter parameter;
  parameter.name = std::move(name);
  parameter.help = std::move(help);
  if constexpr (std::is_same_v<Field, bool>) {
    parameter.type = ParameterType::kBool;
  } else if constexpr (std::is_same_v<Field, double>) {
    parameter.type = ParameterType::kReal;
  } else {
    parameter.type = ParameterType::kInteger;
    parameter.minimum = 0.0;
  }
  bind(parameter, member);
  return parameter;
}

Parameter with_range(Parameter parameter, double minimum, bool excluded,
                     std::optional<double> maximum = std::nullopt) {
  parameter.minimum = minimum;
  parameter.minimum_excluded = excluded;
  parameter.maximum = maximum;
  return parameter;
}

// A PlannerOptions flag shown as a choice between two names.
Parameter two_way(std::string name, bool PlannerOptions::*member, std::string when_on,
                  std::string when_off, std::string help) {
  Parameter parameter;
  parameter.name = std::move(name);
  parameter.type = ParameterType::kChoice;
  parameter.help = std::move(help);
  parameter.choices = {when_on, when_off};
  parameter.get = [member, when_on, when_off](const RunOptions& run) {
    return run.planner_options.*member ? when_on : when_off;
  };
  parameter.set = [member, when_on](RunOptions& run, const std::string& text) {
    run.planner_options.*member = text == when_on;
  };
  return parameter;
}

Parameter local_search_parameter() {
  Parameter parameter;
  parameter.name = "local_search";
  parameter.type = ParameterType::kChoice;
  parameter.help =
      "anytime's local search: min-conflicts (the paper's), complete (backtracking; optimal) or "
      "decomposed (operation by operation along the transfers; optimal)";
  for (const LocalSearch choice :
       {LocalSearch::kMinConflicts, LocalSearch::kComplete, LocalSearch::kDecomposed}) {
    parameter.choices.emplace_back(to_string(choice));
  }
  parameter.get = [](const RunOptions& run) {
    return std::string(to_string(run.planner_options.local_search));
  };
  parameter.set = [](RunOptions& run, const std::string& text) {
    for (const LocalSearch choice :
         {LocalSearch::kMinConflicts, LocalSearch::kComplete, LocalSearch::kDecomposed}) {
      if (to_string(choice) == text) run.planner_options.local_search = choice;
    }
  };
  return parameter;
}

std::vector<Parameter> make_planner_parameters() {
  return {
      local_search_parameter(),
      with_range(field("min_conflicts_steps", &PlannerOptions::min_conflicts_steps_per_variable,
                       "min-conflicts repair steps per free variable of a neighbourhood"),
                 0.0, true),
      with_range(field("min_conflicts_walk", &PlannerOptions::min_conflicts_random_walk,
                       "probability of a random-walk step in min-conflicts (0: the paper's plain "
                       "algorithm, which can stay in a local minimum for the whole run)"),
                 0.0, false, 1.0),
      field("label_arc_consistency", &PlannerOptions::label_arc_consistency,
            "backtracking (naive, complete local search) also keeps the imposed transfer "
            "constraints arc consistent on grasp labels; off is the paper's forward checking"),
      two_way("value_order", &PlannerOptions::least_constraining_values, "least-constraining",
              "shuffled",
              "anytime's value order: least-constraining (configurations that collide with the "
              "fewest sampled configurations of the other robots first, also in min-conflicts) or "
              "shuffled (random, no preference)"),
      two_way("min_conflicts_start", &PlannerOptions::align_labels, "aligned", "best",
              "where each min-conflicts call starts: aligned (the best plan, with every chain of "
              "imposed transfers first moved onto one grasp) or best (the best plan as it is, the "
              "paper's)"),
      field("restart_nodes", &PlannerOptions::restart_nodes,
            "anytime's all-regrasps plan: each operation's backtracking restarts with a new value "
            "order after this many nodes, the budget doubling at every restart (0: no restarts)"),
      field("max_reroutes", &PlannerOptions::max_reroutes,
            "anytime: before all n-combinations, the holding transfers plus one more with up to "
            "this many holding transfers next to it kept through another input of their producer "
            "(0: the paper's order)"),
      with_range(field("min_conflicts_passes", &PlannerOptions::min_conflicts_passes,
                       "anytime with min-conflicts: passes over all n-combinations for one n, each "
                       "with new random choices, before it gives up on fewer regrasps (1: the "
                       "paper's single pass)"),
                 0.0, true),
      field("warm_start_passes", &PlannerOptions::warm_start_passes,
            "exact: the anytime planner (min-conflicts) runs first, giving up on fewer regrasps "
            "after this many passes over all n-combinations for one n; its plans bound and seed "
            "the elimination, and a plan as cheap as the proven bound ends the run (0: no warm "
            "start)"),
      field("warm_start_patience", &PlannerOptions::warm_start_patience,
            "exact: the warm start also gives up once it has answered this many times as many "
            "collision questions since its last better plan as up to it (one answered from the "
            "memo counts a quarter), so that the search for a plan keeping every transfer and "
            "the elimination start sooner (0: no limit)"),
  };
}

Parameter planner_parameter() {
  Parameter parameter;
  parameter.name = "planner";
  parameter.type = ParameterType::kChoice;
  parameter.run_level = true;
  const auto& registry = planner_registry();
  for (std::size_t i = 0; i < registry.size(); ++i) {
    parameter.help += (i == 0                     ? ""
                       : i + 1 == registry.size() ? " or "
                                                  : ", ") +
                      std::string(registry[i].get().name) + " (" + registry[i].get().help + ")";
    parameter.choices.emplace_back(registry[i].get().name);
  }
  parameter.get = [](const RunOptions& run) { return run.planner; };
  parameter.set = [](RunOptions& run, const std::string& text) { run.planner = text; };
  return parameter;
}

Parameter run_real(std::string name, std::string help, double RunOptions::*member) {
  Parameter parameter;
  parameter.name = std::move(name);
  parameter.type = ParameterType::kReal;
  parameter.help = std::move(help);
  parameter.run_level = true;
  parameter.get = [member](const RunOptions& run) { return real_text(run.*member); };
  parameter.set = [member](RunOptions& run, const std::string& text) {
    run.*member = *parse_real(text);
  };
  return parameter;
}

// A stop rule that is off unless given a value.
template <typename Value>
Parameter run_optional(std::string name, std::string help,
                       std::optional<Value> RunOptions::*member) {
  Parameter parameter;
  parameter.name = std::move(name);
  parameter.type = std::is_same_v<Value, double> ? ParameterType::kReal : ParameterType::kInteger;
  parameter.help = std::move(help);
  parameter.minimum = 0.0;
  parameter.can_be_off = true;
  parameter.run_level = true;
  parameter.get = [member](const RunOptions& run) {
    const auto& value = run.*member;
    if (!value) return std::string("off");
    if constexpr (std::is_same_v<Value, double>) {
      return real_text(*value);
    } else {
      return std::to_string(*value);
    }
  };
  parameter.set = [member](RunOptions& run, const std::string& text) {
    if (text == "off") {
      run.*member = std::nullopt;
    } else if constexpr (std::is_same_v<Value, double>) {
      run.*member = *parse_real(text);
    } else {
      run.*member = static_cast<Value>(*parse_whole(text));
    }
  };
  return parameter;
}

std::vector<Parameter> make_parameters() {
  Parameter seed = field("seed", &PlannerOptions::seed, "seed of every random choice");
  seed.run_level = true;
  std::vector<Parameter> all{
      planner_parameter(),
      with_range(run_real("time_limit",
                          "seconds of planning at most (building the domains comes first and is "
                          "not counted)",
                          &RunOptions::time_limit),
                 0.0, true),
      seed,
      run_optional("regrasp_cost",
                   "seconds one regrasp takes to execute: stop when time without improvement "
                   "exceeds the cost of the remaining regrasps",
                   &RunOptions::regrasp_cost),
      run_optional("target_regrasps", "stop once a plan has at most this many regrasps",
                   &RunOptions::target_regrasps),
  };
  for (Parameter& parameter : make_planner_parameters()) all.push_back(std::move(parameter));
  return all;
}

// A step that replaces the problem file's when given.
Parameter resolution_step(std::string name, std::string help,
                          std::optional<double> scene::ResolutionOverride::*member, double unit) {
  Parameter parameter;
  parameter.name = std::move(name);
  parameter.type = ParameterType::kReal;
  parameter.help = std::move(help);
  parameter.minimum = 0.0;
  parameter.minimum_excluded = true;
  parameter.can_be_off = true;
  parameter.run_level = true;
  parameter.get = [member, unit](const RunOptions& run) {
    const auto& value = run.resolution.*member;
    return value ? real_text(*value / unit) : std::string("off");
  };
  parameter.set = [member, unit](RunOptions& run, const std::string& text) {
    if (text == "off") {
      run.resolution.*member = std::nullopt;
    } else {
      run.resolution.*member = *parse_real(text) * unit;
    }
  };
  return parameter;
}

std::vector<Parameter> make_resolution_parameters() {
  return {
      resolution_step("base_distance_step",
                      "m between sampled base poses along the reach line, in place of the "
                      "problem file's",
                      &scene::ResolutionOverride::base_distance_step, 1.0),
      resolution_step("base_yaw_step_deg",
                      "degrees between sampled base headings, in place of the problem file's",
                      &scene::ResolutionOverride::base_yaw_step, kPi / 180.0),
      resolution_step("grasp_step",
                      "m between generated grasp positions on a face, in place of the problem "
                      "file's (parts with listed grasps keep them)",
                      &scene::ResolutionOverride::grasp_step, 1.0),
  };
}

std::string markdown_cell(std::string text) {
  std::string escaped;
  for (char c : text) {
    if (c == '|') escaped += '\\';
    escaped += c;
  }
  return escaped;
}

}  // namespace

std::string_view to_string(ParameterType type) {
  switch (type) {
    case ParameterType::kBool:
      return "flag (on/off)";
    case ParameterType::kInteger:
      return "integer";
    case ParameterType::kReal:
      return "real";
    case ParameterType::kChoice:
      return "choice";
  }
  return "unknown";
}

std::string Parameter::flag() const {
  std::string flag = "--" + name;
  for (char& c : flag) {
    if (c == '_') c = '-';
  }
  return flag;
}

std::string Parameter::default_shown() const {
  const std::string text = default_text();
  if (type != ParameterType::kReal || text == "off") return text;
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, std::stod(text));
  return error == std::errc() ? std::string(buffer, end) : text;
}

std::string Parameter::check(const std::string& text) const {
  if (can_be_off && text == "off") return {};
  return value_check(*this, text);
}

std::string Parameter::range_text() const {
  if (type == ParameterType::kChoice) {
    std::string text = "{";
    for (std::size_t i = 0; i < choices.size(); ++i) text += (i ? "," : "") + choices[i];
    return text + "}";
  }
  if (type == ParameterType::kBool) return {};
  if (minimum && maximum) {
    std::ostringstream text;
    text << "in " << (minimum_excluded ? "(" : "[") << *minimum << ", " << *maximum << "]";
    return text.str();
  }
  if (minimum) {
    std::ostringstream text;
    text << (minimum_excluded ? "> " : ">= ") << *minimum;
    return text.str();
  }
  return {};
}

const std::vector<Parameter>& parameters() {
  static const std::vector<Parameter> all = make_parameters();
  return all;
}

std::vector<const Parameter*> planner_parameters() {
  std::vector<const Parameter*> selected;
  for (const Parameter& parameter : parameters()) {
    if (!parameter.run_level) selected.push_back(&parameter);
  }
  return selected;
}

const Parameter* find_parameter(std::string_view name) {
  for (const Parameter& parameter : parameters()) {
    if (parameter.name == name) return &parameter;
  }
  return nullptr;
}

std::vector<std::string> planners_reading(const Parameter& parameter) {
  std::vector<std::string> names;
  for (const PlannerInfo& info : planner_registry()) {
    if (parameter.run_level || info.reads(parameter.name)) names.emplace_back(info.name);
  }
  return names;
}

std::map<std::string, std::string> option_texts(const RunOptions& options) {
  std::map<std::string, std::string> texts;
  for (const Parameter& parameter : parameters()) texts[parameter.name] = parameter.get(options);
  return texts;
}

void apply_option_texts(RunOptions& options, const std::map<std::string, std::string>& texts,
                        const std::string& source) {
  for (const auto& [name, text] : texts) {
    const Parameter* parameter = find_parameter(name);
    if (parameter == nullptr) continue;
    if (const std::string problem = parameter->check(text); !problem.empty()) {
      throw Error(source + ": option " + name + ": " + problem, ErrorKind::kInput);
    }
    parameter->set(options, text);
  }
}

std::string real_text(double value) {
  const std::string fixed = std::to_string(value);
  if (std::stod(fixed) == value) return fixed;
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return error == std::errc() ? std::string(buffer, end) : fixed;
}

StopConditionPtr run_stop(const RunOptions& options,
                          std::shared_ptr<const PlannerProgress> progress,
                          std::vector<StopConditionPtr> extra) {
  std::vector<StopConditionPtr> stops = std::move(extra);
  stops.push_back(stop_after(options.time_limit));
  if (options.target_regrasps) stops.push_back(stop_on_target(progress, *options.target_regrasps));
  if (options.regrasp_cost) stops.push_back(stop_on_regrasp_cost(progress, *options.regrasp_cost));
  return stop_any(std::move(stops));
}

std::string options_table_markdown() {
  std::ostringstream table;
  table << "| flag | recorded as | type | default | allowed | read by | meaning |\n"
        << "|---|---|---|---|---|---|---|\n";
  for (const Parameter& parameter : parameters()) {
    std::string readers;
    for (const auto& name : planners_reading(parameter))
      readers += (readers.empty() ? "" : ", ") + name;
    table << "| `" << parameter.flag() << "` | `" << parameter.name << "` | "
          << to_string(parameter.type) << " | `" << parameter.default_shown() << "` | "
          << markdown_cell(parameter.range_text()) << (parameter.can_be_off ? " or off" : "")
          << " | " << (parameter.run_level ? "every planner" : readers) << " | "
          << markdown_cell(parameter.help) << " |\n";
  }
  return table.str();
}

const std::vector<Parameter>& resolution_parameters() {
  static const std::vector<Parameter> all = make_resolution_parameters();
  return all;
}

std::vector<const Parameter*> resolution_parameter_list() {
  std::vector<const Parameter*> list;
  for (const Parameter& parameter : resolution_parameters()) list.push_back(&parameter);
  return list;
}

scene::ResolutionOverride resolution_override(const std::map<std::string, std::string>& texts,
                                              const std::string& source) {
  RunOptions run;
  for (const Parameter& parameter : resolution_parameters()) {
    const auto it = texts.find(parameter.name);
    if (it == texts.end()) continue;
    if (const std::string problem = parameter.check(it->second); !problem.empty()) {
      throw Error(source + ": option " + parameter.name + ": " + problem, ErrorKind::kInput);
    }
    parameter.set(run, it->second);
  }
  return run.resolution;
}

std::string resolution_table_markdown() {
  std::ostringstream table;
  table << "| flag | type | default | allowed | meaning |\n"
        << "|---|---|---|---|---|\n";
  for (const Parameter& parameter : resolution_parameters()) {
    table << "| `" << parameter.flag() << "` | " << to_string(parameter.type) << " | `"
          << parameter.default_shown() << "` | " << markdown_cell(parameter.range_text())
          << " or off | " << markdown_cell(parameter.help) << " |\n";
  }
  return table.str();
}

}  // namespace tenon::planners
