#pragma once

#include <string>

#include "tenon/execution/execute.h"

namespace tenon::execution {

// The execution file (docs/execution-format.md) as JSON text.
std::string to_json_text(const ExecutionDocument& execution);

// The execution file read back, as to_json_text writes it (execution_read.cpp). Bad input throws
// an InputError naming `source` (the file) and the JSON path at fault, e.g. $.robots[1].start.
// Checks the format only; whether the file fits a problem and plan is the reader's to check.
ExecutionDocument parse_execution(const std::string& text, const std::string& source);
ExecutionDocument read_execution_file(const std::string& path);

}  // namespace tenon::execution
