#pragma once

#include <stdexcept>
#include <string>

namespace tenon {

// Process exit codes of the `tenon` command; documented in README.md and docs/cli.md.
enum class ExitCode : int {
  kSuccess = 0,
  kFailure = 1,       // anything not covered below (I/O error, internal error)
  kInvalidInput = 2,  // a problem file, plan file or option that makes no sense
  kInfeasible = 3,    // a variable has an empty domain, or an operation has no solution
  kInvalidPlan = 4,   // `tenon validate` found violations
  kNoPlan = 5,        // stopped (time limit, Ctrl-C) before any plan existed
};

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
  explicit Error(const std::string& message, ExitCode code = ExitCode::kFailure)
      : std::runtime_error(message), code_(code) {}
  [[nodiscard]] ExitCode exit_code() const { return code_; }

 private:
  ExitCode code_;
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

// A shape pair or query that the collision library cannot answer. Never reported as "no contact".
class UnsupportedQuery : public Error {
 public:
  explicit UnsupportedQuery(const std::string& message) : Error(message, ExitCode::kFailure) {}
};

}  // namespace tenon
