#pragma once

#include "tenon/core/stop.h"

namespace tenon::cli {

// From the call on, SIGINT (Ctrl-C) and SIGTERM (timeout, container stops, schedulers) raise one
// flag instead of ending the process, until it ends: `plan` stops and keeps its best plan (exit 0,
// or 5 when there is none), `export` stops its checks and writes nothing (exit 5). main calls it
// first thing for those commands, so that a signal while the arguments are read gives 5, not 130.
// Idempotent.
void stop_on_signals();

// The stop condition the signals raise (kInterrupt); installs the handlers if they are not yet.
StopConditionPtr interrupt_stop();

}  // namespace tenon::cli
