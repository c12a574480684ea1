#include "tenon/cli/parameter_flags.h"

namespace tenon::cli {
namespace {

std::string type_name(const planners::Parameter& parameter) {
  switch (parameter.type) {
    case planners::ParameterType::kInteger:
      return "UINT";
    case planners::ParameterType::kReal:
      return "FLOAT";
    default:
      return "TEXT";
  }
}

CLI::Validator check_of(const planners::Parameter& parameter) {
  const bool number = parameter.type == planners::ParameterType::kInteger ||
                      parameter.type == planners::ParameterType::kReal;
  const std::string description =
      (number ? "NUMBER " : "") + parameter.range_text() + (parameter.can_be_off ? " or off" : "");
  return CLI::Validator([&parameter](std::string& text) { return parameter.check(text); },
                        description);
}

}  // namespace

ParameterFlags::ParameterFlags(CLI::App& command,
                               std::vector<const planners::Parameter*> parameters)
    : parameters_(std::move(parameters)) {
  for (const planners::Parameter* parameter : parameters_) {
    if (parameter->type == planners::ParameterType::kBool) {
      options_[parameter->name] =
          command.add_flag(parameter->flag(), switches_[parameter->name], parameter->help);
      continue;
    }
    CLI::Option* option =
        command.add_option(parameter->flag(), texts_[parameter->name], parameter->help);
    option->type_name(type_name(*parameter))->check(check_of(*parameter));
    if (!parameter->can_be_off) option->default_str(parameter->default_shown());
    options_[parameter->name] = option;
  }
}

std::map<std::string, std::string> ParameterFlags::given() const {
  std::map<std::string, std::string> given;
  for (const planners::Parameter* parameter : parameters_) {
    if (options_.at(parameter->name)->count() == 0) continue;
    given[parameter->name] = parameter->type == planners::ParameterType::kBool
                                 ? (switches_.at(parameter->name) ? "on" : "off")
                                 : texts_.at(parameter->name);
  }
  return given;
}

std::vector<const planners::Parameter*> all_parameters() {
  std::vector<const planners::Parameter*> all;
  for (const planners::Parameter& parameter : planners::parameters()) all.push_back(&parameter);
  return all;
}

}  // namespace tenon::cli
