#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "tenon/planners/parameters.h"
#include "tenon/planners/registry.h"

namespace tenon::python {
namespace {

using planners::Parameter;
using planners::ParameterType;
using planners::PlannerInfo;

// A parameter's text as the Python value tenon.plan() takes for it.
py::object option_value(const Parameter& parameter, const std::string& text) {
  if (parameter.can_be_off && text == "off") return py::none();
  switch (parameter.type) {
    case ParameterType::kBool:
      return py::bool_(text == "on");
    case ParameterType::kInteger:
      return py::int_(std::stoull(text));
    case ParameterType::kReal:
      return py::float_(std::stod(text));
    case ParameterType::kChoice:
      break;
  }
  return py::str(text);
}

py::object optional_number(const std::optional<double>& value) {
  return value ? py::object(py::float_(*value)) : py::none();
}

void bind_parameter(py::module_& m) {
  py::class_<Parameter>(m, "Parameter",
                        "One option of tenon.plan() (and of tenon plan, as --NAME), described "
                        "once for the CLI, plan files and docs/options.md.")
      .def_readonly("name", &Parameter::name)
      .def_property_readonly(
          "type", [](const Parameter& p) { return std::string(planners::to_string(p.type)); })
      .def_readonly("help", &Parameter::help)
      .def_readonly("choices", &Parameter::choices, "the allowed names of a choice")
      .def_property_readonly("minimum",
                             [](const Parameter& p) { return optional_number(p.minimum); })
      .def_readonly("minimum_excluded", &Parameter::minimum_excluded)
      .def_property_readonly("maximum",
                             [](const Parameter& p) { return optional_number(p.maximum); })
      .def_readonly("can_be_off", &Parameter::can_be_off, "None (off) is a value")
      .def_readonly("run_level", &Parameter::run_level, "read by the run, not by some planners")
      .def_property_readonly(
          "default", [](const Parameter& p) { return option_value(p, p.default_text()); },
          "the default, as tenon.plan() takes it")
      .def_property_readonly("flag", &Parameter::flag, "the CLI flag")
      .def_property_readonly("planners", &planners::planners_reading, "planners that read it")
      .def(
          "value",
          [](const Parameter& p, const std::string& text) { return option_value(p, text); },
          py::arg("text"), "A recorded text (Plan.options) as the value tenon.plan() takes.")
      .def("__repr__", [](const Parameter& p) {
        return "<tenon.Parameter " + p.name + " (" + std::string(planners::to_string(p.type)) +
               ", default " + p.default_shown() + ")>";
      });
}

void bind_planner_info(py::module_& m) {
  py::class_<PlannerInfo>(m, "PlannerInfo", "A planner of the registry.")
      .def_property_readonly("name", [](const PlannerInfo& p) { return std::string(p.name); })
      .def_readonly("help", &PlannerInfo::help)
      .def_readonly("anytime", &PlannerInfo::anytime, "offers better plans while it runs")
      .def_property_readonly(
          "parameters",
          [](const PlannerInfo& p) {
            return std::vector<std::string>(p.parameters.begin(), p.parameters.end());
          },
          "the options it reads besides the run-level ones")
      .def("__repr__", [](const PlannerInfo& p) {
        return "<tenon.PlannerInfo " + std::string(p.name) + ": " + p.help + ">";
      });
}

}  // namespace

void bind_options(py::module_& m) {
  bind_parameter(m);
  bind_planner_info(m);
  m.def(
      "planners",
      [] {
        std::vector<const PlannerInfo*> infos;
        for (const PlannerInfo& info : planners::planner_registry()) infos.push_back(&info);
        return infos;
      },
      py::return_value_policy::reference, "Every planner tenon.plan() accepts, the default first.");
  m.def(
      "parameters",
      [] {
        std::vector<const Parameter*> all;
        for (const Parameter& parameter : planners::parameters()) all.push_back(&parameter);
        return all;
      },
      py::return_value_policy::reference, "Every option tenon.plan() takes, with its default.");
}

}  // namespace tenon::python
