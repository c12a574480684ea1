#include "watch.h"

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace tenon::python {
namespace {

// How often the Python thread looks for signals and asks the stop callable.
constexpr std::chrono::milliseconds kLookInterval{20};

}  // namespace

Watch::Watch(py::object stop) : stop_(std::move(stop)) {}

StopConditionPtr Watch::condition() const {
  return stop_on_flag(flag_, StopReason::kInterrupt);
}

void Watch::fail(py::error_already_set error) {
  if (!error_) error_ = std::move(error);
  flag_->request();
}

void Watch::raise_pending() {
  if (!error_) return;
  py::error_already_set error = std::move(*error_);
  error_.reset();
  throw error;
}

// With the GIL held. Every KeyboardInterrupt is taken here, so that none escapes after the
// computation has kept its result, as further Ctrl-Cs in the CLI only raise the flag again.
void Watch::look() {
  if (PyErr_CheckSignals() != 0) {
    py::error_already_set error;
    if (error.matches(PyExc_KeyboardInterrupt)) {
      interrupted_ = true;
      flag_->request();
    } else {
      fail(std::move(error));
    }
  }
  if (stop_.is_none() || flag_->requested()) return;
  try {
    if (py::bool_(stop_())) flag_->request();
  } catch (py::error_already_set& error) {
    fail(std::move(error));
  }
}

void Watch::run(const std::function<void()>& work) {
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  std::exception_ptr thrown;
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      thrown = std::current_exception();
    }
    const std::lock_guard lock(mutex);
    done = true;
    finished.notify_all();
  });
  for (;;) {
    bool ended = false;
    {
      const py::gil_scoped_release release;
      std::unique_lock lock(mutex);
      ended = finished.wait_for(lock, kLookInterval, [&] { return done; });
    }
    look();
    if (ended) break;
  }
  worker.join();
  if (thrown) std::rethrow_exception(thrown);
}

}  // namespace tenon::python
