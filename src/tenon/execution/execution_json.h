#pragma once

#include <string>

#include "tenon/execution/execute.h"

namespace tenon::execution {

// The execution file (docs/execution-format.md) as JSON text.
std::string to_json_text(const ExecutionDocument& execution);

}  // namespace tenon::execution
