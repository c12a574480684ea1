#pragma once

#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/robot/robot_model.h"

namespace tenon::robot {

// Robot models by name. A problem names its model (`robots: {model: youbot, ...}`) and the
// model's options; readers ask a registry for the model instead of knowing any robot, so adding a
// robot touches no reader and no writer.
//
// Adding a robot model:
//   1. Implement RobotModel (kinematics, IK, base placements, collision bodies; see youbot.h).
//   2. Describe it as a RobotModelType: its name, one line of description, every option it accepts
//      (name, kind, unit, bound, default, help) and a factory that builds the model from
//      RobotOptionValues (every declared option, given or defaulted, already checked).
//   3. Add that type to default_robot_registry() in registry.cpp. Problem files can then name it;
//      their reader refuses unknown options with the list of declared ones.
// A program or test can also build its own RobotRegistry and pass it to the problem reader.
//
// A registry is immutable once built and safe to share between threads.

// The kinds of value an option takes. In a problem file: a number, true/false, a text, or a list
// of rows of numbers (each row a list [a, b, c] or a map {a:, b:, c:} of the spec's row_fields).
enum class OptionKind { kNumber, kFlag, kText, kRows };

// Rows of numbers, each with one number per field of the option's row_fields, in that order.
using OptionRows = std::vector<std::vector<double>>;

using OptionValue = std::variant<double, bool, std::string, OptionRows>;

// What numbers an option accepts.
enum class OptionBound { kAny, kPositive, kNonNegative };

// One option a robot model accepts.
struct RobotOptionSpec {
  std::string name{};
  OptionKind kind = OptionKind::kNumber;
  std::string unit{};  // "m", "rad"; empty for flags, texts and pure numbers
  OptionBound bound = OptionBound::kAny;
  OptionValue default_value{};  // of the declared kind
  std::string help{};
  // kRows: the name of each number of a row, e.g. {"x", "y", "yaw_deg"}.
  std::vector<std::string> row_fields{};

  // The name with its unit, as messages and help show it: "max_gripper_opening (m)".
  [[nodiscard]] std::string label() const;
};

// One option as a problem gave it.
struct RobotOption {
  std::string name{};
  OptionValue value{};
  SourceLocation where{};  // of the value; unknown (line 0) when given in code

  friend bool operator==(const RobotOption& a, const RobotOption& b) {
    return a.name == b.name && a.value == b.value;  // where it was written does not matter
  }
};

// The options of a robot model as given, in the order given, so that a writer can write them back
// as they came. Unchecked: the registry checks them against the model's declaration.
class RobotModelOptions {
 public:
  RobotModelOptions() = default;
  RobotModelOptions(std::initializer_list<RobotOption> options);

  // Sets an option, replacing an earlier value of the same name (keeping its place).
  void set(std::string name, OptionValue value, SourceLocation where = {});
  [[nodiscard]] const RobotOption* find(std::string_view name) const;
  [[nodiscard]] const std::vector<RobotOption>& given() const { return given_; }
  [[nodiscard]] bool empty() const { return given_.empty(); }

  friend bool operator==(const RobotModelOptions& a, const RobotModelOptions& b) = default;

 private:
  std::vector<RobotOption> given_;
};

// What a factory receives: a value for every declared option, checked against its kind and bound.
class RobotOptionValues {
 public:
  RobotOptionValues(std::string model, std::vector<std::pair<std::string, OptionValue>> values,
                    std::vector<SourceLocation> where = {})
      : model_(std::move(model)), values_(std::move(values)), where_(std::move(where)) {}

  // The value of a declared option; asking for an undeclared one or the wrong kind is a bug in
  // the factory and throws Error.
  [[nodiscard]] double number(std::string_view name) const;
  [[nodiscard]] bool flag(std::string_view name) const;
  [[nodiscard]] const std::string& text(std::string_view name) const;
  [[nodiscard]] const OptionRows& rows(std::string_view name) const;
  // Where the option was given (its file resolves paths relative to the problem file); unknown
  // (empty file, line 0) for a default or an option given in code.
  [[nodiscard]] SourceLocation where(std::string_view name) const;

 private:
  [[nodiscard]] const OptionValue& value(std::string_view name) const;

  std::string model_;
  std::vector<std::pair<std::string, OptionValue>> values_;
  std::vector<SourceLocation> where_;  // parallel to values_, or empty
};

// A robot model as the registry knows it.
struct RobotModelType {
  std::string name{};
  std::string description{};
  std::vector<RobotOptionSpec> options{};
  std::function<RobotModelPtr(const RobotOptionValues&)> make{};

  [[nodiscard]] const RobotOptionSpec* find_option(std::string_view option) const;
  [[nodiscard]] std::vector<std::string> option_names() const;
};

class RobotRegistry {
 public:
  // Throws Error for a second type of the same name, a type without a factory, or a declared
  // default that does not fit its option.
  void add(RobotModelType type);

  [[nodiscard]] const RobotModelType* find(std::string_view name) const;
  // The type of that name, or InputError at `where`: "unknown robot model 'pr2'; known models:
  // youbot".
  [[nodiscard]] const RobotModelType& require(const std::string& name,
                                              const SourceLocation& where = {}) const;
  [[nodiscard]] std::vector<std::string> names() const;

  // Builds the named model. Every given option must be declared (else InputError at the option,
  // listing the declared ones), of the declared kind and inside its bound; the others take their
  // defaults. `where` locates the model name for an unknown model.
  [[nodiscard]] RobotModelPtr make(const std::string& name, const RobotModelOptions& options,
                                   const SourceLocation& where = {}) const;

 private:
  std::vector<RobotModelType> types_;
};

// The KUKA youBot (youbot.h, docs/youbot.md) with its options max_gripper_opening,
// hardware_joint_limits and collision_padding (the fields of YouBotOptions).
RobotModelType youbot_model_type();

// A robot read from a URDF file (urdf.h, chain_robot.h; docs/robots.md): option urdf (the file,
// relative to the problem file), base_link, tool_link, base, the grasp frame in the tool link,
// the parametric gripper, the self-collision pairs and the IK's restarts and seed.
RobotModelType urdf_model_type();

// The robot models tenon ships: "youbot" and "urdf". Built once.
const RobotRegistry& default_robot_registry();

// "a number", "true or false", "a text", "a list of rows": what an option of that kind expects.
std::string describe(OptionKind kind);

}  // namespace tenon::robot
