#include <pybind11/pybind11.h>

#include <string>

#include "bindings.h"
#include "tenon/core/error.h"

namespace tenon::python {
namespace {

// The exception classes, created once when the module is imported.
struct ExceptionTypes {
  py::object error;
  py::object input;
  py::object infeasible;
  py::object invalid_plan;
  py::object stopped;
  py::object io;
};

ExceptionTypes& types() {
  static ExceptionTypes* classes = new ExceptionTypes();  // never destroyed: outlives the module
  return *classes;
}

py::object make_class(py::module_& m, const char* name, py::tuple bases, const char* doc) {
  py::dict namespace_;
  namespace_["__doc__"] = doc;
  namespace_["__module__"] = "tenon";
  py::object type = py::reinterpret_borrow<py::object>(reinterpret_cast<PyObject*>(&PyType_Type));
  py::object cls = type(name, bases, namespace_);
  m.attr(name) = cls;
  return cls;
}

[[noreturn]] void raise(const py::object& cls, const std::string& message, py::dict fields) {
  py::object exception = cls(message);
  for (auto [name, value] : fields) py::setattr(exception, name, value);
  PyErr_SetObject(cls.ptr(), exception.ptr());
  throw py::error_already_set();
}

const py::object& class_of(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kInput:
      return types().input;
    case ErrorKind::kInfeasible:
      return types().infeasible;
    case ErrorKind::kInvalidPlan:
      return types().invalid_plan;
    case ErrorKind::kStopped:
      return types().stopped;
    case ErrorKind::kIo:
      return types().io;
    case ErrorKind::kInternal:
      break;
  }
  return types().error;
}

// A tenon::Error as the tenon exception of its kind, with what the CLI prints after "error: ".
void translate(const Error& error) {
  py::dict fields;
  fields["kind"] = std::string(to_string(error.kind()));
  if (const auto* input = dynamic_cast<const InputError*>(&error)) {
    fields["file"] = input->where().file;
    fields["line"] = input->where().line;
    fields["column"] = input->where().column;
    fields["message"] = input->message();
  } else if (error.kind() == ErrorKind::kInfeasible) {
    fields["operation"] = py::none();
    fields["input"] = py::none();
    fields["reason"] = std::string(error.what());
  }
  raise(class_of(error.kind()), error.what(), fields);
}

}  // namespace

void raise_infeasible(const std::string& message, const std::string& operation,
                      const std::string& input, const std::string& reason) {
  py::dict fields;
  fields["kind"] = std::string(to_string(ErrorKind::kInfeasible));
  fields["operation"] = operation.empty() ? py::object(py::none()) : py::str(operation);
  fields["input"] = input.empty() ? py::object(py::none()) : py::str(input);
  fields["reason"] = reason;
  raise(types().infeasible, message, fields);
}

void bind_errors(py::module_& m) {
  auto& t = types();
  const auto base = [](const py::object& cls) { return py::make_tuple(cls); };
  const auto builtin = [](PyObject* cls) { return py::reinterpret_borrow<py::object>(cls); };
  t.error = make_class(m, "Error", base(builtin(PyExc_RuntimeError)),
                       "Base of every error tenon raises; `kind` names its kind (input, "
                       "infeasible, invalid_plan, stopped, io, internal).");
  t.input = make_class(m, "InputError", py::make_tuple(t.error, builtin(PyExc_ValueError)),
                       "A problem file, plan or option that makes no sense: `file`, `line` and "
                       "`column` say where (0 when unknown), `message` what.");
  t.infeasible = make_class(m, "Infeasible", base(t.error),
                            "The problem has no solution at its discretization: `operation` and "
                            "`input` name where (None when not known), `reason` why.");
  t.invalid_plan = make_class(m, "InvalidPlan", base(t.error), "A plan breaks its problem.");
  t.stopped = make_class(m, "Stopped", base(t.error),
                         "Stopped (time limit, stop callback) before any plan was found.");
  t.io = make_class(m, "IoError", py::make_tuple(t.error, builtin(PyExc_OSError)),
                    "The system refused: a file could not be read or written.");
  py::register_exception_translator([](std::exception_ptr pointer) {
    try {
      if (pointer) std::rethrow_exception(pointer);
    } catch (const Error& error) {
      try {
        translate(error);
      } catch (py::error_already_set& raised) {
        raised.restore();
      }
    }
  });
}

}  // namespace tenon::python
