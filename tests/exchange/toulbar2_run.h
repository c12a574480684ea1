#pragma once

// Runs the toulbar2 solver, when installed (Debian package toulbar2, scripts/install-deps.sh), on
// an exported network. toulbar2 exits 0 whatever happens, so the outcome is read from its output.

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <regex>
#include <sstream>
#include <string>

#include "cli/run_tenon.h"

namespace tenon::testing {

// The toulbar2 program on PATH; empty when it is not installed.
inline std::string toulbar2_program() {
  const char* path = std::getenv("PATH");
  std::istringstream folders(path ? path : "");
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    const auto candidate = std::filesystem::path(folder) / "toulbar2";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return {};
}

struct Toulbar2Outcome {
  std::optional<long> optimum;  // "Optimum: N"
  bool no_solution = false;     // "No solution found"
  std::string output;
};

// toulbar2 NETWORK -w=SOLUTION, its output kept in `folder`.
inline Toulbar2Outcome run_toulbar2(const std::string& network, const std::string& solution,
                                    const TempFolder& folder) {
  const std::string log = folder.file("toulbar2.log");
  const std::string command =
      toulbar2_program() + " '" + network + "' -w='" + solution + "' > '" + log + "' 2>&1";
  Toulbar2Outcome outcome;
  if (std::system(command.c_str()) == -1) return outcome;
  outcome.output = slurp(log);
  std::smatch match;
  if (std::regex_search(outcome.output, match, std::regex("Optimum: ([0-9]+)"))) {
    outcome.optimum = std::stol(match[1]);
  }
  outcome.no_solution = outcome.output.find("No solution") != std::string::npos;
  return outcome;
}

}  // namespace tenon::testing

#define TENON_SKIP_WITHOUT_TOULBAR2()                                                  \
  if (tenon::testing::toulbar2_program().empty()) {                                    \
    GTEST_SKIP() << "toulbar2 is not installed (apt-get install toulbar2, or run "     \
                    "scripts/install-deps.sh): the cross-check against it cannot run"; \
  }
