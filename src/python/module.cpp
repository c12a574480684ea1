#include <pybind11/pybind11.h>

#include "bindings.h"
#include "tenon/core/version.h"

PYBIND11_MODULE(tenon, m) {
  namespace python = tenon::python;
  m.doc() =
      "tenon: multi-robot grasp planning for sequential assembly (Dogar et al., ICRA 2015).\n\n"
      "load_problem() or Problem.from_yaml() reads a problem, plan() plans it, validate() checks "
      "a plan; docs/python.md is the tutorial.";
  m.attr("__version__") = tenon::kVersion;
  python::bind_errors(m);
  auto problem = python::bind_problem(m);
  python::bind_domains(m, problem);
  python::bind_plan(m);
  python::bind_options(m);
  python::bind_planning(m);
}
