#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "tenon/experiments/instances.h"
#include "tenon/io/problem_writer.h"
#include "tenon/io/problem_yaml.h"

namespace tenon::python {
namespace {

using Matrix4 = Eigen::Matrix4d;

// Read-only views of a problem's entities, by name: what Python code reads.
struct OperationView {
  std::string name;
  std::vector<std::string> inputs;  // the input assemblies, in the operation's order
  std::vector<Matrix4> X_OI;        // each input's pose in the output assembly
  std::string output;
  Matrix4 X_WO;
  std::string location;
};

struct GraspView {
  Matrix4 X_PG;
  double width;
  bool explicit_grasp;
};

struct PartView {
  std::string name;
  std::vector<GraspView> grasps;
  std::string location;
};

struct AssemblyView {
  std::string name;
  std::vector<std::string> parts;
  std::optional<std::string> producer;  // None for a part that no operation makes
  std::optional<std::string> consumer;  // None for the final assembly
};

struct PairView {
  std::string producer;
  std::string consumer;
  std::string assembly;  // what the producer makes and the consumer takes
};

std::optional<std::string> operation_name(const scene::Problem& problem, OperationId id) {
  if (!id.valid()) return std::nullopt;
  return problem.operation(id).name;
}

std::vector<OperationView> operations(const scene::Problem& problem) {
  std::vector<OperationView> views;
  for (const auto& operation : problem.operations) {
    OperationView view{operation.name,
                       {},
                       {},
                       problem.assembly(operation.output).name,
                       operation.X_WO.matrix(),
                       operation.where.str()};
    for (const auto& input : operation.inputs) {
      view.inputs.push_back(problem.assembly(input.assembly).name);
      view.X_OI.push_back(input.X_OI.matrix());
    }
    views.push_back(std::move(view));
  }
  return views;
}

std::vector<PartView> parts(const scene::Problem& problem) {
  std::vector<PartView> views;
  for (const auto& part : problem.parts) {
    PartView view{part.name, {}, part.where.str()};
    for (const auto& grasp : part.grasps) {
      view.grasps.push_back({grasp.X_PG.matrix(), grasp.width, grasp.explicit_grasp});
    }
    views.push_back(std::move(view));
  }
  return views;
}

std::vector<AssemblyView> assemblies(const scene::Problem& problem) {
  std::vector<AssemblyView> views;
  for (const auto& assembly : problem.assemblies) {
    AssemblyView view{assembly.name,
                      {},
                      operation_name(problem, assembly.producer),
                      operation_name(problem, assembly.consumer)};
    for (const auto& placement : assembly.parts) {
      view.parts.push_back(problem.part(placement.part).name);
    }
    views.push_back(std::move(view));
  }
  return views;
}

std::vector<PairView> sequential_pairs(const scene::Problem& problem) {
  std::vector<PairView> views;
  for (const auto& pair : problem.sequential_pairs) {
    const auto& consumer = problem.operation(pair.consumer);
    views.push_back({problem.operation(pair.producer).name, consumer.name,
                     problem.assembly(consumer.input(pair.consumer_input).assembly).name});
  }
  return views;
}

py::dict discretization(const scene::Problem& problem) {
  const auto& d = problem.discretization;
  py::dict out;
  out["base_distance_step"] = d.base_distance_step;
  out["base_yaw_step"] = d.base_yaw_step;
  out["grasp_step"] = d.grasp_step;
  out["max_candidates"] = d.max_candidates;
  return out;
}

std::string problem_repr(const scene::Problem& problem) {
  return "<tenon.Problem '" + problem.name + "': " + std::to_string(problem.operations.size()) +
         " operations, " + std::to_string(problem.parts.size()) + " parts, " +
         std::to_string(problem.sequential_pairs.size()) + " sequential pairs, " +
         std::to_string(problem.team.count) + " " + problem.team.model_name + " robots>";
}

ProblemPtr shared(scene::Problem problem) {
  return std::make_shared<scene::Problem>(std::move(problem));
}

void bind_views(py::module_& m) {
  py::class_<OperationView>(m, "Operation", "An assembly operation o = (A_in, a_out, p).")
      .def_readonly("name", &OperationView::name)
      .def_readonly("inputs", &OperationView::inputs, "input assemblies, in order")
      .def_readonly("input_poses", &OperationView::X_OI,
                    "each input's pose X_OI in the output assembly frame (4 x 4)")
      .def_readonly("output", &OperationView::output, "the assembly it makes")
      .def_readonly("pose", &OperationView::X_WO, "the output's pose X_WO in the world (4 x 4)")
      .def_readonly("location", &OperationView::location, "file:line:column of its entry")
      .def("__repr__", [](const OperationView& o) {
        return "<tenon.Operation '" + o.name + "': " + std::to_string(o.inputs.size()) +
               " inputs -> '" + o.output + "'>";
      });
  py::class_<GraspView>(m, "Grasp", "A parallel-jaw grasp of a part.")
      .def_readonly("pose", &GraspView::X_PG, "gripper frame in the part frame, X_PG (4 x 4)")
      .def_readonly("width", &GraspView::width, "finger opening when closed on the part (m)")
      .def_readonly("explicit", &GraspView::explicit_grasp, "given in the problem file")
      .def("__repr__", [](const GraspView& g) {
        return "<tenon.Grasp width " + std::to_string(g.width) + " m>";
      });
  py::class_<PartView>(m, "Part", "A part and its grasps.")
      .def_readonly("name", &PartView::name)
      .def_readonly("grasps", &PartView::grasps)
      .def_readonly("location", &PartView::location, "file:line:column of its entry")
      .def("__repr__", [](const PartView& p) {
        return "<tenon.Part '" + p.name + "': " + std::to_string(p.grasps.size()) + " grasps>";
      });
  py::class_<AssemblyView>(m, "Assembly", "Parts at fixed relative poses; a part alone is one.")
      .def_readonly("name", &AssemblyView::name)
      .def_readonly("parts", &AssemblyView::parts, "names of its parts")
      .def_readonly("producer", &AssemblyView::producer, "operation that makes it, or None")
      .def_readonly("consumer", &AssemblyView::consumer, "operation that takes it, or None")
      .def("__repr__", [](const AssemblyView& a) {
        return "<tenon.Assembly '" + a.name + "': " + std::to_string(a.parts.size()) + " parts>";
      });
  py::class_<PairView>(m, "SequentialPair",
                       "The producer makes `assembly`, which the consumer takes: a potential "
                       "transfer.")
      .def_readonly("producer", &PairView::producer)
      .def_readonly("consumer", &PairView::consumer)
      .def_readonly("assembly", &PairView::assembly)
      .def("__repr__", [](const PairView& p) {
        return "<tenon.SequentialPair " + p.producer + " -> " + p.consumer + " ('" + p.assembly +
               "')>";
      });
}

}  // namespace

ProblemClass bind_problem(py::module_& m) {
  bind_views(m);
  ProblemClass problem(m, "Problem",
                       "A grasp-planning problem: robots, parts, operations, obstacles.");
  problem
      .def_static(
          "from_yaml",
          [](const std::string& text, const std::string& name) {
            return shared(io::load_problem_from_string(text, name));
          },
          py::arg("text"), py::arg("name") = "<string>",
          "Reads problem text (docs/problem-format.md); `name` stands for the file in messages "
          "and mesh paths are relative to its folder. Raises tenon.InputError.")
      .def_readonly("name", &scene::Problem::name)
      .def_readonly("source_file", &scene::Problem::source_file)
      .def_property_readonly("operations", &operations, "operations, inputs before their users")
      .def_property_readonly("parts", &parts)
      .def_property_readonly("assemblies", &assemblies)
      .def_property_readonly("sequential_pairs", &sequential_pairs, "the potential transfers")
      .def_property_readonly("robot_model",
                             [](const scene::Problem& p) { return p.team.model_name; })
      .def_property_readonly("robot_count", [](const scene::Problem& p) { return p.team.count; })
      .def_property_readonly(
          "obstacles",
          [](const scene::Problem& p) {
            std::vector<std::string> names;
            for (const auto& obstacle : p.obstacles) names.push_back(obstacle.name);
            return names;
          },
          "names of the obstacles")
      .def_readonly("floor_height", &scene::Problem::floor_height, "world z of the floor (m)")
      .def_property_readonly("discretization", &discretization,
                             "the sampling steps (m, rad) and the candidate cap")
      .def(
          "to_yaml", [](const scene::Problem& p) { return io::to_yaml(p); },
          "The problem as problem file text, which from_yaml reads back into an equal problem.")
      .def("__repr__", &problem_repr);

  m.def(
      "load_problem", [](const std::string& path) { return shared(io::load_problem(path)); },
      py::arg("path"),
      "Reads a problem file (YAML, docs/problem-format.md). Raises tenon.InputError with the "
      "file, line and column of the entry at fault.");
  m.def(
      "generate",
      [](const std::string& kind, int size) {
        return shared(experiments::make_instance(kind, size).problem);
      },
      py::arg("kind"), py::arg("size"),
      "The paper's instances: generate('stairs', N) is Stairs-N, generate('grid', N) Grid-NxN.");
  m.def("generate_yaml", &experiments::generate_problem, py::arg("kind"), py::arg("size"),
        "The problem file of generate(kind, size), as `tenon generate` writes it.");
  return problem;
}

}  // namespace tenon::python
