#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "tenon/plan/files.h"
#include "tenon/plan/plan_document.h"
#include "tenon/plan/plan_json.h"
#include "tenon/validate/validate.h"

namespace tenon::python {
namespace {

using plan::PlanDocument;

std::vector<const plan::PlannedInput*> planned_inputs(const PlanDocument& plan) {
  std::vector<const plan::PlannedInput*> inputs;
  for (const auto& operation : plan.operations) {
    for (const auto& input : operation.inputs) inputs.push_back(&input);
  }
  return inputs;
}

py::array_t<double> bases(const PlanDocument& plan) {
  const auto inputs = planned_inputs(plan);
  py::array_t<double> out({static_cast<py::ssize_t>(inputs.size()), py::ssize_t{3}});
  auto cells = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    cells(i, 0) = inputs[i]->q.base.x;
    cells(i, 1) = inputs[i]->q.base.y;
    cells(i, 2) = inputs[i]->q.base.yaw;
  }
  return out;
}

py::array_t<double> joints(const PlanDocument& plan) {
  const auto inputs = planned_inputs(plan);
  const int k = inputs.empty() ? 0 : inputs.front()->q.arm.size;
  py::array_t<double> out({static_cast<py::ssize_t>(inputs.size()), py::ssize_t{k}});
  auto cells = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (inputs[i]->q.arm.size != k) throw Error("the plan's robots have different arm sizes");
    for (int j = 0; j < k; ++j) cells(i, j) = inputs[i]->q.arm[j];
  }
  return out;
}

py::object json_module() {
  return py::module_::import("json");
}

PlanDocument from_dict(const py::dict& dict, const std::string& name) {
  const std::string text = json_module().attr("dumps")(dict).cast<std::string>();
  return plan::parse_plan(text, name);
}

std::string plan_repr(const PlanDocument& plan) {
  return "<tenon.Plan of '" + plan.problem_name + "' by " + plan.planner + ": " +
         std::to_string(plan.regrasps) + " regrasps, " + std::to_string(plan.transfers) + " of " +
         std::to_string(plan.potential_transfers) + " transfers" +
         (plan.optimal ? " (optimal)" : "") + ", stopped by " + plan.stopped_by + ">";
}

void bind_parts(py::module_& m) {
  py::class_<plan::TracePoint>(m, "TracePoint", "One improvement of the best plan.")
      .def_readonly("seconds", &plan::TracePoint::seconds, "since the planner started")
      .def_readonly("regrasps", &plan::TracePoint::regrasps)
      .def_readonly("transfers_imposed", &plan::TracePoint::transfers_imposed)
      .def("__repr__", [](const plan::TracePoint& p) {
        return "<tenon.TracePoint " + std::to_string(p.regrasps) + " regrasps at " +
               std::to_string(p.seconds) + " s>";
      });
  using Input = plan::PlannedInput;
  py::class_<Input>(m, "PlannedInput", "The robot holding one input of an operation.")
      .def_readonly("assembly", &Input::assembly, "the input assembly held")
      .def_readonly("part", &Input::part, "the part the gripper holds")
      .def_property_readonly("grasp_index", [](const Input& i) { return i.grasp_index.value(); })
      .def_property_readonly(
          "grasp_pose", [](const Input& i) -> Eigen::Matrix4d { return i.X_PG.matrix(); },
          "gripper frame in the part frame, X_PG (4 x 4)")
      .def_property_readonly(
          "base",
          [](const Input& i) {
            return std::vector<double>{i.q.base.x, i.q.base.y, i.q.base.yaw};
          },
          "x, y (m) and yaw (rad) of the base")
      .def_property_readonly(
          "joints",
          [](const Input& i) {
            return std::vector<double>(i.q.arm.values.begin(),
                                       i.q.arm.values.begin() + i.q.arm.size);
          },
          "arm joint values")
      .def_property_readonly("gripper_opening", [](const Input& i) { return i.q.gripper_opening; })
      .def("__repr__", [](const Input& i) {
        return "<tenon.PlannedInput '" + i.assembly + "' by part '" + i.part + "' grasp " +
               std::to_string(i.grasp_index.value()) + ">";
      });
  py::class_<plan::PlannedOperation>(m, "PlannedOperation", "One operation of a plan.")
      .def_readonly("name", &plan::PlannedOperation::name)
      .def_readonly("inputs", &plan::PlannedOperation::inputs)
      .def("__repr__", [](const plan::PlannedOperation& o) {
        return "<tenon.PlannedOperation '" + o.name + "'>";
      });
  using Pair = plan::PlannedPair;
  py::class_<Pair>(m, "PlannedPair", "A sequential pair: a transfer or a regrasp.")
      .def_readonly("producer", &Pair::producer)
      .def_readonly("consumer", &Pair::consumer)
      .def_readonly("assembly", &Pair::assembly)
      .def_readonly("transfer", &Pair::transfer)
      .def_property_readonly(
          "via_input",
          [](const Pair& p) { return p.transfer ? py::object(py::str(p.via_input)) : py::none(); },
          "the producer input whose grasp is kept, or None for a regrasp")
      .def("__repr__", [](const Pair& p) {
        return "<tenon.PlannedPair " + p.producer + " -> " + p.consumer + ": " +
               (p.transfer ? "transfer via '" + p.via_input + "'" : std::string("regrasp")) + ">";
      });
}

void bind_validate(py::module_& m) {
  using validate::Violation;
  py::class_<Violation>(m, "Violation", "One way a plan breaks its problem.")
      .def_readonly("kind", &Violation::kind,
                    "scene, structure, grasp, joint_limits, gripper_pose, self_collision, floor, "
                    "obstacle, part, robot_robot, transfer, count or problem_hash")
      .def_readonly("operation", &Violation::operation, "empty when not about one operation")
      .def_readonly("input", &Violation::input, "the input assembly, when about one robot")
      .def_readonly("message", &Violation::message)
      .def("__repr__", [](const Violation& v) {
        return "<tenon.Violation " + v.kind + (v.operation.empty() ? "" : " in " + v.operation) +
               ": " + v.message + ">";
      });
  m.def(
      "validate",
      [](const scene::Problem& problem, const PlanDocument& plan) {
        const py::gil_scoped_release release;
        return validate::validate_plan(problem, plan).violations;
      },
      py::arg("problem"), py::arg("plan"),
      "Checks the plan against the problem from first principles, as `tenon validate` does, and "
      "returns every violation; an empty list means the plan is valid.");
}

}  // namespace

void bind_plan(py::module_& m) {
  bind_validate(m);
  bind_parts(m);
  py::class_<PlanDocument>(m, "Plan",
                           "A plan (docs/plan-format.md): every robot's configuration and grasp, "
                           "every sequential pair's transfer or regrasp, the totals and trace.")
      .def_readonly("problem_name", &PlanDocument::problem_name)
      .def_readonly("problem_file", &PlanDocument::problem_file)
      .def_readonly("problem_sha256", &PlanDocument::problem_sha256)
      .def_readonly("planner", &PlanDocument::planner)
      .def_readonly("seed", &PlanDocument::seed)
      .def_readonly("options", &PlanDocument::options, "every option of the run, as text")
      .def_readonly("operations", &PlanDocument::operations)
      .def_readonly("pairs", &PlanDocument::pairs)
      .def_readonly("regrasps", &PlanDocument::regrasps)
      .def_readonly("transfers", &PlanDocument::transfers)
      .def_readonly("potential_transfers", &PlanDocument::potential_transfers)
      .def_readonly("optimal", &PlanDocument::optimal, "proven: no plan has fewer regrasps")
      .def_readonly("stopped_by", &PlanDocument::stopped_by)
      .def_readonly("trace", &PlanDocument::trace, "every improvement, in order")
      .def_readonly("seconds", &PlanDocument::seconds, "of planning")
      .def_property_readonly("bases", &bases,
                             "base poses of every planned input (operation order, then input "
                             "order), n x 3: x, y (m), yaw (rad)")
      .def_property_readonly("joints", &joints, "arm joints of every planned input, n x k")
      .def("to_json", &plan::to_json, "The plan file's text.")
      .def(
          "to_dict",
          [](const PlanDocument& p) { return json_module().attr("loads")(plan::to_json(p)); },
          "The plan file's content as dicts and lists.")
      .def(
          "write",
          [](const PlanDocument& p, const std::string& path) {
            plan::write_file_atomically(path, plan::to_json(p));
          },
          py::arg("path"), "Writes the plan file atomically.")
      .def_static("from_json", &plan::parse_plan, py::arg("text"), py::arg("name") = "<string>",
                  "Reads plan file text; raises tenon.InputError naming the entry at fault.")
      .def_static("from_dict", &from_dict, py::arg("dict"), py::arg("name") = "<dict>",
                  "Reads what to_dict returns.")
      .def_static("read", &plan::read_plan_file, py::arg("path"), "Reads a plan file.")
      .def("__repr__", &plan_repr);
}

}  // namespace tenon::python
