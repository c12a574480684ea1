#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace tenon {

// What kind of failure an error reports: the library's own taxonomy, for callers to branch on.
// The `tenon` command maps each kind to its process exit code in one place (cli/exit_codes.h); the
// library knows nothing of exit codes.
enum class ErrorKind {
  kInput,        // a problem file, plan file, option or argument that makes no sense
  kInfeasible,   // the problem has no solution at its discretization
  kInvalidPlan,  // a plan breaks its problem
  kStopped,      // stopped (time limit, interrupt) before any result existed
  kIo,           // the system refused: a file could not be read or written, a program not started
  kInternal,     // a misuse of the library's API, or a bug
};

std::string_view to_string(ErrorKind kind);

// Where in an input file something was found. line and column are 1-based; 0 means unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  [[nodiscard]] std::string str() const;
};

// Base of every error tenon throws on purpose. Misuse and bad input are exceptions; a search that
// finds no solution is not (see planners' outcome values).
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, ErrorKind kind = ErrorKind::kInternal)
      : std::runtime_error(message), kind_(kind) {}
  [[nodiscard]] ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

// Input that makes no sense. The message says what was expected and what came; the location says
// where. what() holds "file:line:column: message".
class InputError : public Error {
 public:
  InputError(SourceLocation where, const std::string& message);
  [[nodiscard]] const SourceLocation& where() const { return where_; }
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// A problem that has no solution at its discretization: the message names the operation (and
// input) at fault and why.
class InfeasibleError : public Error {
 public:
  explicit InfeasibleError(const std::string& message) : Error(message, ErrorKind::kInfeasible) {}
};

// The system refused: a file could not be read or written, a program could not be started.
class IoError : public Error {
 public:
  explicit IoError(const std::string& message) : Error(message, ErrorKind::kIo) {}
};

// A shape pair or query that the collision library cannot answer. Never reported as "no contact".
class UnsupportedQuery : public Error {
 public:
  explicit UnsupportedQuery(const std::string& message) : Error(message, ErrorKind::kInternal) {}
};

}  // namespace tenon
