#include <pybind11/stl.h>

#include <map>
#include <string>
#include <vector>

#include "bindings.h"
#include "tenon/core/error.h"
#include "tenon/core/text.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/parameters.h"
#include "tenon/planners/plan_export.h"
#include "tenon/planners/planner.h"
#include "watch.h"

namespace tenon::python {
namespace {

using planners::Parameter;
using planners::ParameterType;

// What tenon.plan() takes besides the planner parameters.
const std::vector<std::string>& control_keywords() {
  static const std::vector<std::string> names{"domains", "on_improvement", "stop", "threads",
                                              "options_from"};
  return names;
}

std::string python_text(const py::handle& value) {
  return py::str(value).cast<std::string>();
}

// A Python value as the parameter's text (parameters.h): True/False as on/off, None as off, a
// number in the shortest text that reads back to it, a choice by its name.
std::string option_text(const Parameter& parameter, const py::handle& value) {
  const auto refuse = [&] {
    throw py::type_error("tenon.plan(): option " + parameter.name + " takes " +
                         std::string(planners::to_string(parameter.type)) + ", not " +
                         python_text(py::type::of(value).attr("__name__")) + " " +
                         python_text(py::repr(value)));
  };
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (value.is_none()) {
    if (!parameter.can_be_off) refuse();
    return "off";
  }
  if (py::isinstance<py::bool_>(value)) {
    if (parameter.type != ParameterType::kBool) refuse();
    return value.cast<bool>() ? "on" : "off";
  }
  if (py::isinstance<py::int_>(value) &&
      (parameter.type == ParameterType::kInteger || parameter.type == ParameterType::kReal)) {
    return python_text(value);
  }
  if (py::isinstance<py::float_>(value) && parameter.type == ParameterType::kReal) {
    return python_text(py::repr(value));
  }
  refuse();
  return {};
}

// The run's parameters from the keyword arguments, after those a plan recorded (options_from).
planners::RunOptions run_options(const py::object& planner, const py::kwargs& kwargs) {
  planners::RunOptions run;
  if (kwargs.contains("options_from") && !kwargs["options_from"].is_none()) {
    const auto& recorded = kwargs["options_from"].cast<const plan::PlanDocument&>().options;
    planners::apply_option_texts(run, recorded, "the options of options_from");
  }
  std::map<std::string, std::string> texts;
  for (const auto& [key, value] : kwargs) {
    const auto name = key.cast<std::string>();
    if (std::find(control_keywords().begin(), control_keywords().end(), name) !=
        control_keywords().end()) {
      continue;
    }
    const Parameter* parameter = planners::find_parameter(name);
    if (parameter == nullptr) {
      throw py::type_error("tenon.plan() got an unexpected keyword argument '" + name +
                           "'; tenon.parameters() lists the options");
    }
    texts[name] = option_text(*parameter, value);
  }
  if (!planner.is_none())
    texts["planner"] = option_text(*planners::find_parameter("planner"), planner);
  planners::apply_option_texts(run, texts, "tenon.plan()");
  return run;
}

// Every option of the run as the plan file records it, with the domains' discretization, as
// `tenon plan` records them.
std::map<std::string, std::string> recorded_options(const planners::RunOptions& run,
                                                    const scene::Discretization& steps) {
  auto recorded = planners::option_texts(run);
  recorded["base_distance_step"] = std::to_string(steps.base_distance_step);
  recorded["base_yaw_step"] = std::to_string(steps.base_yaw_step);
  recorded["grasp_step"] = std::to_string(steps.grasp_step);
  return recorded;
}

// Tells the Python callback of every new best plan; its False stops the search.
class ImprovementCallback final : public planners::PlannerObserver {
 public:
  ImprovementCallback(py::object callback, Watch& watch)
      : callback_(std::move(callback)), watch_(watch) {}

  void on_new_best(const plan::TracePoint& point, const csp::Assignment&) override {
    if (callback_.is_none()) return;
    const py::gil_scoped_acquire gil;
    try {
      const py::object answer = callback_(point);
      if (!answer.is_none() && !py::bool_(answer)) watch_.request_stop();
    } catch (py::error_already_set& error) {
      watch_.fail(std::move(error));
    }
  }

 private:
  py::object callback_;
  Watch& watch_;
};

py::object keyword(const py::kwargs& kwargs, const char* name) {
  return kwargs.contains(name) ? py::reinterpret_borrow<py::object>(kwargs[name]) : py::none();
}

BuiltDomains domains_for(const ProblemPtr& problem, const py::kwargs& kwargs) {
  const py::object given = keyword(kwargs, "domains");
  if (!given.is_none()) {
    const auto& built = given.cast<const BuiltDomains&>();
    if (built.problem != problem) {
      throw InputError({}, "domains: built for another problem; pass the problem they came from");
    }
    return built;
  }
  domain::DomainOptions options;
  const py::object threads = keyword(kwargs, "threads");
  options.threads = threads.is_none() ? 0 : threads.cast<int>();
  BuiltDomains built = build_watched(problem, options, problem->discretization, py::none());
  raise_if_empty(*problem, *built.domains);
  return built;
}

[[noreturn]] void raise_keyboard_interrupt() {
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw py::error_already_set();
}

// The CLI's outcomes that are not a plan, as exceptions; the CLI's messages.
void raise_unless_plan(const planners::PlannerResult& result, Watch& watch) {
  if (result.status == planners::PlannerResult::Status::kInfeasible) {
    const std::string& reason = result.infeasible_reason;
    // Anytime names the operation as "operation NAME: ..."; other planners may name none.
    std::string operation;
    if (reason.rfind("operation ", 0) == 0 && reason.find(": ") != std::string::npos) {
      operation = reason.substr(10, reason.find(": ") - 10);
    }
    raise_infeasible(reason + ". Refine the discretization or give the operation more room.",
                     operation, "", reason);
  }
  if (result.best) return;
  if (watch.interrupted()) raise_keyboard_interrupt();
  throw Error(
      "stopped (" + std::string(to_string(result.stopped_by)) + ") before any plan was found",
      ErrorKind::kStopped);
}

plan::PlanDocument plan_problem(const ProblemPtr& problem, const py::object& planner_name,
                                const py::kwargs& kwargs) {
  const planners::RunOptions run = run_options(planner_name, kwargs);
  auto planner = planners::make_planner(run.planner);
  const BuiltDomains built = domains_for(problem, kwargs);
  Watch watch(keyword(kwargs, "stop"));
  ImprovementCallback observer(keyword(kwargs, "on_improvement"), watch);
  auto progress = std::make_shared<planners::PlannerProgress>();
  planners::GraspCsp csp(*problem, *built.domains);
  planners::PlannerResult result;
  watch.run([&] {
    result =
        planner->solve(csp, run.planner_options,
                       planners::run_stop(run, progress, {watch.condition()}), &observer, progress);
  });
  watch.raise_pending();
  raise_unless_plan(result, watch);
  return planners::make_plan_document(csp, result, run.planner, run.planner_options.seed,
                                      recorded_options(run, built.discretization));
}

// One line per parameter, from its description: new options document themselves.
std::string parameter_lines() {
  std::string text;
  for (const Parameter& parameter : planners::parameters()) {
    if (parameter.name == "planner") continue;
    text += "    " + parameter.name + " (" + std::string(planners::to_string(parameter.type));
    if (const auto range = parameter.range_text(); !range.empty()) text += " " + range;
    text += ", default " + parameter.default_shown() + "; " +
            join(planners::planners_reading(parameter)) + "): " + parameter.help + "\n";
  }
  return text;
}

std::string plan_doc() {
  return "Plans the problem as `tenon plan` does and returns the best Plan.\n\n"
         "planner: " +
         join(planners::planner_names()) + " (default " +
         std::string(planners::default_planner().name) +
         ").\n"
         "domains: Domains from problem.build_domains(); built here (threads=N, 0: every core) "
         "when not given.\n"
         "on_improvement(point): called with a TracePoint at every new best plan; returning "
         "False stops the search.\n"
         "stop(): asked every 20 ms; a true answer stops the search.\n"
         "options_from: a Plan whose recorded options are the defaults, as --options-from.\n\n"
         "Every option of the CLI, as a keyword (None for off):\n" +
         parameter_lines() +
         "\nThe GIL is released while it searches. Ctrl-C (KeyboardInterrupt) stops it and "
         "returns the best plan so far; KeyboardInterrupt is raised only when there is none. "
         "Raises tenon.Stopped when it stopped before any plan, tenon.Infeasible when an "
         "operation has no solution, tenon.InputError for a bad option.";
}

}  // namespace

BuiltDomains build_watched(const ProblemPtr& problem, const domain::DomainOptions& options,
                           const scene::Discretization& discretization,
                           const py::object& progress) {
  Watch watch;
  domain::DomainOptions watched = options;
  watched.stop = watch.condition();
  if (!progress.is_none()) {
    watched.progress = [&progress, &watch](std::size_t done, std::size_t total) {
      const py::gil_scoped_acquire gil;
      try {
        progress(done, total);
      } catch (py::error_already_set& error) {
        watch.fail(std::move(error));
      }
    };
  }
  std::shared_ptr<const domain::Domains> domains;
  watch.run([&] {
    domains = std::make_shared<const domain::Domains>(domain::build_domains(*problem, watched));
  });
  watch.raise_pending();
  if (watch.interrupted()) raise_keyboard_interrupt();
  return {problem, domains, discretization};
}

void raise_if_empty(const scene::Problem& problem, const domain::Domains& domains) {
  const auto empty = domains.empty_variables();
  if (empty.empty()) return;
  const auto& variable = domains.variable(empty.front());
  const std::string operation = problem.operation(variable.operation).name;
  const std::string input = problem.assembly(variable.assembly).name;
  const std::string reason = variable.stats.summary();
  raise_infeasible("operation " + operation + ", input " + input + ": " + reason +
                       ". Move the operation closer to where the robots can stand, clear the "
                       "obstacles around it, or refine the discretization.",
                   operation, input, reason);
}

void bind_planning(py::module_& m) {
  m.def("plan", &plan_problem, py::arg("problem"), py::arg("planner") = py::none(),
        plan_doc().c_str());
}

}  // namespace tenon::python
