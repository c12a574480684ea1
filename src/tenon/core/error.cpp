#include "tenon/core/error.h"

namespace tenon {

std::string SourceLocation::str() const {
  std::string text = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    text += ":" + std::to_string(line);
    if (column > 0) text += ":" + std::to_string(column);
  }
  return text;
}

InputError::InputError(SourceLocation where, const std::string& message)
    : Error(where.str() + ": " + message, ExitCode::kInvalidInput),
      where_(std::move(where)),
      message_(message) {}

}  // namespace tenon
