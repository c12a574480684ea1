#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "bindings.h"
#include "tenon/core/error.h"

namespace tenon::python {
namespace {

// One variable's domain, as Python reads it.
struct VariableView {
  std::shared_ptr<const domain::Domains> domains;  // keeps the variable alive
  const domain::Variable* variable;
  std::string operation;
  std::string input;
};

py::array_t<double> bases(const domain::Variable& variable) {
  py::array_t<double> out({static_cast<py::ssize_t>(variable.values.size()), py::ssize_t{3}});
  auto cells = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < variable.values.size(); ++i) {
    const auto& base = variable.values[i].q.base;
    cells(i, 0) = base.x;
    cells(i, 1) = base.y;
    cells(i, 2) = base.yaw;
  }
  return out;
}

py::array_t<double> joints(const domain::Variable& variable) {
  const int k = variable.values.empty() ? 0 : variable.values.front().q.arm.size;
  py::array_t<double> out({static_cast<py::ssize_t>(variable.values.size()), py::ssize_t{k}});
  auto cells = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < variable.values.size(); ++i) {
    for (int j = 0; j < k; ++j) cells(i, j) = variable.values[i].q.arm[j];
  }
  return out;
}

std::size_t grasps_represented(const domain::Variable& variable) {
  std::set<scene::GraspIdentity> seen;
  for (const auto& value : variable.values) seen.insert(value.identity());
  return seen.size();
}

py::dict rejected(const domain::DomainStats& stats) {
  py::dict out;
  out["out_of_reach"] = stats.unreachable_grasps;
  out["self_collision"] = stats.self_collision;
  out["floor"] = stats.floor;
  py::dict obstacles, parts;
  for (const auto& [name, count] : stats.obstacles) obstacles[py::str(name)] = count;
  for (const auto& [name, count] : stats.parts) parts[py::str(name)] = count;
  out["obstacles"] = obstacles;
  out["parts"] = parts;
  out["held_assembly"] = stats.held_assembly;
  return out;
}

std::vector<VariableView> variables(const BuiltDomains& built) {
  std::vector<VariableView> views;
  for (const auto& variable : built.domains->variables) {
    const auto& operation = built.problem->operation(variable.operation);
    views.push_back({built.domains, &variable, operation.name,
                     built.problem->assembly(variable.assembly).name});
  }
  return views;
}

// The problem's discretization with the steps given here in place of its own.
scene::Discretization resolution(const scene::Problem& problem,
                                 std::optional<double> base_distance_step,
                                 std::optional<double> base_yaw_step,
                                 std::optional<double> grasp_step) {
  scene::Discretization d = problem.discretization;
  const auto take = [](const char* name, std::optional<double> step, double& field) {
    if (!step) return;
    if (!(*step > 0.0) || !std::isfinite(*step)) {
      throw InputError({}, std::string(name) + " must be a number more than zero, not " +
                               py::str(py::float_(*step)).cast<std::string>());
    }
    field = *step;
  };
  take("base_distance_step", base_distance_step, d.base_distance_step);
  take("base_yaw_step", base_yaw_step, d.base_yaw_step);
  take("grasp_step", grasp_step, d.grasp_step);
  return d;
}

BuiltDomains build(const ProblemPtr& problem, std::optional<double> base_distance_step,
                   std::optional<double> base_yaw_step, std::optional<double> grasp_step,
                   std::size_t max_base_poses_per_grasp, int threads, const py::object& progress) {
  if (threads < 0) throw InputError({}, "threads must be 0 (every core) or more");
  domain::DomainOptions options;
  const auto steps = resolution(*problem, base_distance_step, base_yaw_step, grasp_step);
  options.discretization = steps;
  options.max_base_poses_per_grasp = max_base_poses_per_grasp;
  options.threads = threads;
  BuiltDomains built = build_watched(problem, options, steps, progress);
  raise_if_empty(*problem, *built.domains);
  return built;
}

std::string domains_repr(const BuiltDomains& built) {
  return "<tenon.Domains of '" + built.problem->name +
         "': " + std::to_string(built.domains->variables.size()) + " variables, " +
         std::to_string(built.domains->total_values()) + " configurations>";
}

void bind_variable(py::module_& m) {
  using V = VariableView;
  py::class_<V>(m, "Variable", "The domain of one (operation, input): sampled configurations.")
      .def_readonly("operation", &V::operation)
      .def_readonly("input", &V::input, "the input assembly held")
      .def_property_readonly("name", [](const V& v) { return v.variable->name; })
      .def_property_readonly("size", [](const V& v) { return v.variable->values.size(); })
      .def("__len__", [](const V& v) { return v.variable->values.size(); })
      .def_property_readonly(
          "grasps_represented", [](const V& v) { return grasps_represented(*v.variable); },
          "distinct grasps among the values")
      .def_property_readonly(
          "grasps", [](const V& v) { return v.variable->stats.grasps; },
          "grasps of the input assembly that its other parts do not block")
      .def_property_readonly("candidates",
                             [](const V& v) { return v.variable->stats.candidates(); })
      .def_property_readonly(
          "rejected", [](const V& v) { return rejected(v.variable->stats); },
          "rejections by check: out_of_reach, self_collision, floor, obstacles (by name), parts "
          "(by name), held_assembly")
      .def_property_readonly(
          "summary", [](const V& v) { return v.variable->stats.summary(); },
          "the counts in words, as tenon domains prints them")
      .def_property_readonly(
          "bases", [](const V& v) { return bases(*v.variable); },
          "base poses of the values, n x 3: x, y (m), yaw (rad)")
      .def_property_readonly(
          "joints", [](const V& v) { return joints(*v.variable); },
          "arm joint values of the values, n x k")
      .def("__repr__", [](const V& v) {
        return "<tenon.Variable '" + v.variable->name +
               "': " + std::to_string(v.variable->values.size()) + " values>";
      });
}

}  // namespace

void bind_domains(py::module_& m, ProblemClass& problem) {
  bind_variable(m);
  py::class_<BuiltDomains>(m, "Domains",
                           "Every variable's domain of a problem, from Problem.build_domains.")
      .def_property_readonly("variables", &variables, "in operation order, then input order")
      .def_property_readonly("total_values",
                             [](const BuiltDomains& d) { return d.domains->total_values(); })
      .def_property_readonly(
          "discretization",
          [](const BuiltDomains& d) {
            py::dict out;
            out["base_distance_step"] = d.discretization.base_distance_step;
            out["base_yaw_step"] = d.discretization.base_yaw_step;
            out["grasp_step"] = d.discretization.grasp_step;
            return out;
          },
          "the steps they were sampled at")
      .def("__len__", [](const BuiltDomains& d) { return d.domains->variables.size(); })
      .def("__repr__", &domains_repr);

  problem.def(
      "build_domains",
      [](const ProblemPtr& self, std::optional<double> base_distance_step,
         std::optional<double> base_yaw_step, std::optional<double> grasp_step,
         std::size_t max_base_poses_per_grasp, int threads, const py::object& progress) {
        return build(self, base_distance_step, base_yaw_step, grasp_step, max_base_poses_per_grasp,
                     threads, progress);
      },
      py::kw_only(), py::arg("base_distance_step") = py::none(),
      py::arg("base_yaw_step") = py::none(), py::arg("grasp_step") = py::none(),
      py::arg("max_base_poses_per_grasp") = 400, py::arg("threads") = 0,
      py::arg("progress") = py::none(),
      "Samples every variable's domain, as `tenon domains` does. The steps (m, rad) override the "
      "problem's discretization; threads=0 uses every core (the result does not depend on it); "
      "progress(done, total) is called after each variable. Ctrl-C raises KeyboardInterrupt. "
      "Raises tenon.Infeasible, with the operation and input, when a domain is empty.");
}

}  // namespace tenon::python
