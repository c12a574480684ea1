#include "tenon/robot/registry.h"

#include <algorithm>
#include <cstdio>

#include "tenon/core/text.h"
#include "tenon/robot/youbot.h"

namespace tenon::robot {
namespace {

OptionKind kind_of(const OptionValue& value) {
  if (std::holds_alternative<double>(value)) return OptionKind::kNumber;
  if (std::holds_alternative<bool>(value)) return OptionKind::kFlag;
  if (std::holds_alternative<OptionRows>(value)) return OptionKind::kRows;
  return OptionKind::kText;
}

std::string value_text(const OptionValue& value) {
  if (const double* number = std::get_if<double>(&value)) return number_text(*number);
  if (const bool* flag = std::get_if<bool>(&value)) return *flag ? "true" : "false";
  if (const OptionRows* rows = std::get_if<OptionRows>(&value)) {
    return "a list of " + std::to_string(rows->size()) + " rows";
  }
  return in_quotes(std::get<std::string>(value));
}

// Why a value does not fit the option, or an empty text when it does.
std::string misfit(const RobotOptionSpec& spec, const OptionValue& value) {
  if (kind_of(value) != spec.kind) {
    return "expected " + describe(spec.kind) + " for " + spec.label() + ", got " +
           value_text(value);
  }
  if (spec.kind == OptionKind::kRows) {
    const OptionRows& rows = std::get<OptionRows>(value);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (rows[r].size() != spec.row_fields.size()) {
        return spec.label() + ": row " + std::to_string(r + 1) + " has " +
               std::to_string(rows[r].size()) + " numbers; expected " + join(spec.row_fields);
      }
    }
    return "";
  }
  if (spec.kind != OptionKind::kNumber) return "";
  const double number = std::get<double>(value);
  if (spec.bound == OptionBound::kPositive && !(number > 0.0)) {
    return spec.label() + " must be positive, got " + number_text(number);
  }
  if (spec.bound == OptionBound::kNonNegative && !(number >= 0.0)) {
    return spec.label() + " must be zero or positive, got " + number_text(number);
  }
  return "";
}

// A value for every declared option: the given one where there is one, else the default.
std::vector<std::pair<std::string, OptionValue>> resolve(const RobotModelType& type,
                                                         const RobotModelOptions& options) {
  for (const RobotOption& option : options.given()) {
    const RobotOptionSpec* spec = type.find_option(option.name);
    if (spec == nullptr) {
      throw InputError(option.where, "unknown option " + in_quotes(option.name) +
                                         " of robot model " + in_quotes(type.name) +
                                         "; allowed options: " + join(type.option_names()));
    }
    if (const std::string problem = misfit(*spec, option.value); !problem.empty()) {
      throw InputError(option.where, problem);
    }
  }
  std::vector<std::pair<std::string, OptionValue>> values;
  for (const RobotOptionSpec& spec : type.options) {
    const RobotOption* given = options.find(spec.name);
    values.emplace_back(spec.name, given != nullptr ? given->value : spec.default_value);
  }
  return values;
}

}  // namespace

std::string describe(OptionKind kind) {
  switch (kind) {
    case OptionKind::kNumber:
      return "a number";
    case OptionKind::kFlag:
      return "true or false";
    case OptionKind::kText:
      return "a text";
    case OptionKind::kRows:
      return "a list of rows";
  }
  return "a value";
}

std::string RobotOptionSpec::label() const {
  return unit.empty() ? name : name + " (" + unit + ")";
}

RobotModelOptions::RobotModelOptions(std::initializer_list<RobotOption> options) {
  for (const RobotOption& option : options) set(option.name, option.value, option.where);
}

void RobotModelOptions::set(std::string name, OptionValue value, SourceLocation where) {
  for (RobotOption& option : given_) {
    if (option.name == name) {
      option.value = std::move(value);
      option.where = std::move(where);
      return;
    }
  }
  given_.push_back({std::move(name), std::move(value), std::move(where)});
}

const RobotOption* RobotModelOptions::find(std::string_view name) const {
  for (const RobotOption& option : given_) {
    if (option.name == name) return &option;
  }
  return nullptr;
}

const OptionValue& RobotOptionValues::value(std::string_view name) const {
  for (const auto& [option, value] : values_) {
    if (option == name) return value;
  }
  throw Error("robot model " + in_quotes(model_) + " asked for option " + in_quotes(name) +
              ", which it does not declare");
}

double RobotOptionValues::number(std::string_view name) const {
  const OptionValue& given = value(name);
  if (!std::holds_alternative<double>(given)) {
    throw Error("option " + in_quotes(name) + " of robot model " + in_quotes(model_) +
                " is not a number");
  }
  return std::get<double>(given);
}

bool RobotOptionValues::flag(std::string_view name) const {
  const OptionValue& given = value(name);
  if (!std::holds_alternative<bool>(given)) {
    throw Error("option " + in_quotes(name) + " of robot model " + in_quotes(model_) +
                " is not true or false");
  }
  return std::get<bool>(given);
}

const std::string& RobotOptionValues::text(std::string_view name) const {
  const OptionValue& given = value(name);
  if (!std::holds_alternative<std::string>(given)) {
    throw Error("option " + in_quotes(name) + " of robot model " + in_quotes(model_) +
                " is not a text");
  }
  return std::get<std::string>(given);
}

const OptionRows& RobotOptionValues::rows(std::string_view name) const {
  const OptionValue& given = value(name);
  if (!std::holds_alternative<OptionRows>(given)) {
    throw Error("option " + in_quotes(name) + " of robot model " + in_quotes(model_) +
                " is not a list of rows");
  }
  return std::get<OptionRows>(given);
}

SourceLocation RobotOptionValues::where(std::string_view name) const {
  for (std::size_t i = 0; i < values_.size() && i < where_.size(); ++i) {
    if (values_[i].first == name) return where_[i];
  }
  return {};
}

const RobotOptionSpec* RobotModelType::find_option(std::string_view option) const {
  for (const RobotOptionSpec& spec : options) {
    if (spec.name == option) return &spec;
  }
  return nullptr;
}

std::vector<std::string> RobotModelType::option_names() const {
  std::vector<std::string> names;
  for (const RobotOptionSpec& spec : options) names.push_back(spec.name);
  return names;
}

void RobotRegistry::add(RobotModelType type) {
  if (type.name.empty() || !type.make) {
    throw Error("a robot model type needs a name and a factory");
  }
  if (find(type.name) != nullptr) {
    throw Error("robot model " + in_quotes(type.name) + " is registered twice");
  }
  for (const RobotOptionSpec& spec : type.options) {
    if (const std::string problem = misfit(spec, spec.default_value); !problem.empty()) {
      throw Error("default of option " + in_quotes(spec.name) + " of robot model " +
                  in_quotes(type.name) + " does not fit: " + problem);
    }
  }
  types_.push_back(std::move(type));
}

const RobotModelType* RobotRegistry::find(std::string_view name) const {
  const auto found = std::find_if(types_.begin(), types_.end(),
                                  [&](const RobotModelType& type) { return type.name == name; });
  return found == types_.end() ? nullptr : &*found;
}

const RobotModelType& RobotRegistry::require(const std::string& name,
                                             const SourceLocation& where) const {
  const RobotModelType* type = find(name);
  if (type == nullptr) {
    throw InputError(where,
                     "unknown robot model " + in_quotes(name) + "; known models: " + join(names()));
  }
  return *type;
}

std::vector<std::string> RobotRegistry::names() const {
  std::vector<std::string> names;
  for (const RobotModelType& type : types_) names.push_back(type.name);
  return names;
}

RobotModelPtr RobotRegistry::make(const std::string& name, const RobotModelOptions& options,
                                  const SourceLocation& where) const {
  const RobotModelType& type = require(name, where);
  std::vector<SourceLocation> where_given;
  for (const RobotOptionSpec& spec : type.options) {
    const RobotOption* given = options.find(spec.name);
    where_given.push_back(given != nullptr ? given->where : SourceLocation{});
  }
  return type.make(RobotOptionValues(type.name, resolve(type, options), std::move(where_given)));
}

RobotModelType youbot_model_type() {
  const YouBotOptions defaults;
  return {.name = "youbot",
          .description =
              "KUKA youBot: omnidirectional base, 5-joint arm, two-finger gripper "
              "(docs/youbot.md)",
          .options = {{.name = "max_gripper_opening",
                       .kind = OptionKind::kNumber,
                       .unit = "m",
                       .bound = OptionBound::kPositive,
                       .default_value = defaults.max_gripper_opening,
                       .help = "Widest distance between the finger inner faces."},
                      {.name = "hardware_joint_limits",
                       .kind = OptionKind::kFlag,
                       .unit = "",
                       .bound = OptionBound::kAny,
                       .default_value = defaults.hardware_joint_limits,
                       .help = "Use the youBot driver's encoder ranges instead of the URDF joint "
                               "ranges."},
                      {.name = "collision_padding",
                       .kind = OptionKind::kNumber,
                       .unit = "m",
                       .bound = OptionBound::kNonNegative,
                       .default_value = defaults.collision_padding,
                       .help = "Added to every collision box and cylinder of the robot."}},
          .make = [](const RobotOptionValues& values) {
            return make_youbot({.max_gripper_opening = values.number("max_gripper_opening"),
                                .hardware_joint_limits = values.flag("hardware_joint_limits"),
                                .collision_padding = values.number("collision_padding")});
          }};
}

const RobotRegistry& default_robot_registry() {
  static const RobotRegistry registry = [] {
    RobotRegistry built;
    built.add(youbot_model_type());
    built.add(urdf_model_type());
    return built;
  }();
  return registry;
}

}  // namespace tenon::robot
