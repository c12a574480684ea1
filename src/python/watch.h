#pragma once

#include <pybind11/pybind11.h>

#include <exception>
#include <functional>
#include <memory>
#include <optional>

#include "tenon/core/stop.h"

namespace tenon::python {

namespace py = pybind11;

// Runs a long C++ computation on a thread of its own while the calling Python thread, the GIL
// released between looks, watches: every few milliseconds it runs Python's signal handlers
// (PyErr_CheckSignals, which only the main thread may run and only with the GIL) and asks the
// `stop` callable. A KeyboardInterrupt, a true answer from `stop` or an exception in a callback
// raises the flag that the computation's stop condition polls, so that it ends as the CLI's
// Ctrl-C ends it: with what it has found so far.
class Watch {
 public:
  explicit Watch(py::object stop = py::none());

  // Polled by the computation: kInterrupt once the flag is raised.
  [[nodiscard]] StopConditionPtr condition() const;
  // Runs `work` (which must not touch Python without acquiring the GIL) and returns when it ends;
  // rethrows what it threw. Call with the GIL held.
  void run(const std::function<void()>& work);

  // From a callback, with the GIL held: stop, and raise `error` once the computation has ended.
  void fail(py::error_already_set error);
  // Asks the computation to stop.
  void request_stop() { flag_->request(); }
  // Whether a KeyboardInterrupt stopped it.
  [[nodiscard]] bool interrupted() const { return interrupted_; }
  // Raises the exception a callback or signal handler raised, if any. GIL held.
  void raise_pending();

 private:
  void look();

  std::shared_ptr<StopFlag> flag_ = std::make_shared<StopFlag>();
  py::object stop_;
  bool interrupted_ = false;
  std::optional<py::error_already_set> error_;
};

}  // namespace tenon::python
