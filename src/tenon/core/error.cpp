#include "tenon/core/error.h"

#include <sstream>

namespace tenon {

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
    : Error(where.str() + ": " + message, ExitCode::kInvalidInput),
      where_(std::move(where)),
      message_(message) {}

}  // namespace tenon
