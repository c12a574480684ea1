#pragma once

#include "tenon/core/error.h"

namespace tenon::cli {

// Process exit codes of the `tenon` command, documented in README.md. The one place where the
// library's error kinds become exit codes.
enum class ExitCode : int {
  kSuccess = 0,
  kFailure = 1,       // anything not covered below (I/O error, internal error)
  kInvalidInput = 2,  // a problem file, plan file or option that makes no sense
  kInfeasible = 3,    // a variable has an empty domain, or an operation has no solution
  kInvalidPlan = 4,   // `tenon validate` found violations
  kNoPlan = 5,        // stopped (time limit, Ctrl-C) before any plan existed, or an export before
                      // its last check
};

constexpr ExitCode exit_code_for(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kInput:
      return ExitCode::kInvalidInput;
    case ErrorKind::kInfeasible:
      return ExitCode::kInfeasible;
    case ErrorKind::kInvalidPlan:
      return ExitCode::kInvalidPlan;
    case ErrorKind::kStopped:
      return ExitCode::kNoPlan;
    case ErrorKind::kIo:
    case ErrorKind::kInternal:
      return ExitCode::kFailure;
  }
  return ExitCode::kFailure;
}

// The status a command's action returns to main.
constexpr int status(ExitCode code) {
  return static_cast<int>(code);
}

}  // namespace tenon::cli
