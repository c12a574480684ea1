#include "tenon/core/error.h"

#include <sstream>

namespace tenon {

std::string_view to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kInput:
      return "input";
    case ErrorKind::kInfeasible:
      return "infeasible";
    case ErrorKind::kInvalidPlan:
      return "invalid_plan";
    case ErrorKind::kStopped:
      return "stopped";
    case ErrorKind::kIo:
      return "io";
    case ErrorKind::kInternal:
      return "internal";
  }
  return "internal";
}

std::string SourceLocation::str() const {
  std::ostringstream text;
  text << (file.empty() ? "<input>" : file);
  if (line > 0) {
    text << ':' << line;
    if (column > 0) text << ':' << column;
  }
  return text.str();
}

InputError::InputError(SourceLocation where, const std::string& message)
    : Error(where.str() + ": " + message, ErrorKind::kInput),
      where_(std::move(where)),
      message_(message) {}

}  // namespace tenon
