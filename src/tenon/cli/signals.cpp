#include "tenon/cli/signals.h"

#include <signal.h>

#include <memory>

namespace tenon::cli {
namespace {

// A signal handler can reach nothing but a global.
std::shared_ptr<StopFlag> g_interrupt;  // NOLINT

extern "C" void on_interrupt(int) {
  if (g_interrupt) g_interrupt->request();
}

}  // namespace

// Any number of signals, at any point, only raise the flag again, so that none can lose a file
// while it is written or turn the exit code into a signal's once it is in place.
void stop_on_signals() {
  if (g_interrupt) return;
  g_interrupt = std::make_shared<StopFlag>();
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // a write under way resumes instead of failing with EINTR
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

StopConditionPtr interrupt_stop() {
  stop_on_signals();
  return stop_on_flag(g_interrupt, StopReason::kInterrupt);
}

}  // namespace tenon::cli
