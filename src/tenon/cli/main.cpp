#include <CLI/CLI.hpp>

#include <iostream>
#include <string_view>
#include <vector>

#include "tenon/cli/commands.h"
#include "tenon/cli/exit_codes.h"
#include "tenon/cli/signals.h"
#include "tenon/core/error.h"
#include "tenon/core/version.h"

int main(int argc, char** argv) {
  using tenon::cli::ExitCode;
  using tenon::cli::status;
  if (argc > 1 && (std::string_view(argv[1]) == "plan" || std::string_view(argv[1]) == "export")) {
    tenon::cli::stop_on_signals();
  }
  CLI::App app{
      "tenon: multi-robot grasp planning for sequential assembly.\n"
      "Exit codes: 0 success, 1 other failure, 2 invalid input, 3 infeasible, 4 invalid plan,\n"
      "5 stopped before any plan was found, or an export before its last check."};
  app.set_version_flag("--version", std::string("tenon ") + tenon::kVersion);
  app.require_subcommand(1);

  std::vector<tenon::cli::Command> commands;
  commands.push_back(tenon::cli::add_domains_command(app));
  commands.push_back(tenon::cli::add_plan_command(app));
  commands.push_back(tenon::cli::add_validate_command(app));
  commands.push_back(tenon::cli::add_execute_command(app));
  commands.push_back(tenon::cli::add_generate_command(app));
  commands.push_back(tenon::cli::add_bench_command(app));
  commands.push_back(tenon::cli::add_view_command(app));
  commands.push_back(tenon::cli::add_render_command(app));
  commands.push_back(tenon::cli::add_export_command(app));
  commands.push_back(tenon::cli::add_import_solution_command(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    // CLI11 uses 0 for --help and --version; any real parse error is invalid input.
    return code == 0 ? 0 : status(ExitCode::kInvalidInput);
  }

  try {
    for (const auto& command : commands) {
      if (command.app->parsed()) return command.action();
    }
    std::cerr << "tenon: no command given; see tenon --help\n";
    return status(ExitCode::kInvalidInput);
  } catch (const tenon::Error& e) {
    std::cerr << "tenon: error: " << e.what() << "\n";
    return status(tenon::cli::exit_code_for(e.kind()));
  } catch (const std::exception& e) {
    std::cerr << "tenon: internal error: " << e.what() << "\n";
    return status(ExitCode::kFailure);
  }
}
