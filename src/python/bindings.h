#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <optional>

#include "tenon/domain/domain.h"
#include "tenon/scene/problem.h"

namespace tenon::python {

namespace py = pybind11;

// Held by Python as a shared object; nothing changes it after it is built.
using ProblemPtr = std::shared_ptr<scene::Problem>;

// Domains with the problem and the discretization they were built for: the planner needs all
// three, and a plan records the discretization.
struct BuiltDomains {
  ProblemPtr problem;
  std::shared_ptr<const domain::Domains> domains;
  scene::Discretization discretization;
};

using ProblemClass = py::class_<scene::Problem, ProblemPtr>;

// Each adds its part of the module.
void bind_errors(py::module_& m);
ProblemClass bind_problem(py::module_& m);
void bind_domains(py::module_& m, ProblemClass& problem);
void bind_plan(py::module_& m);
void bind_planning(py::module_& m);
void bind_options(py::module_& m);

// Builds the domains as Problem.build_domains does, watched for Ctrl-C (planning.cpp).
BuiltDomains build_watched(const ProblemPtr& problem, const domain::DomainOptions& options,
                           const scene::Discretization& discretization, const py::object& progress);

// Raises tenon.Infeasible for the first variable with an empty domain, with the CLI's message.
void raise_if_empty(const scene::Problem& problem, const domain::Domains& domains);
// Raises tenon.Infeasible with `operation`, `input` and `reason` and the message `message`.
[[noreturn]] void raise_infeasible(const std::string& message, const std::string& operation,
                                   const std::string& input, const std::string& reason);

}  // namespace tenon::python
