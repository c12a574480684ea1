#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace tenon::cli {

// A subcommand: its CLI11 node and the action to run when it is chosen. The action returns the
// process exit code; errors are thrown as tenon::Error and mapped to exit codes by main.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> action;
};

// Option checks with plain messages ("must be a positive number").
CLI::Validator positive_number();
CLI::Validator non_negative_number();

// From the call on, SIGINT and SIGTERM stop a plan command and keep its best plan (exit 0, or 5
// when there is none) instead of ending the process. main calls it first thing when the command
// is `plan`, so that a signal while the arguments are read gives 5, not 130. Idempotent.
void stop_plan_on_signals();

Command add_domains_command(CLI::App& app);
Command add_plan_command(CLI::App& app);
Command add_validate_command(CLI::App& app);
Command add_execute_command(CLI::App& app);
Command add_generate_command(CLI::App& app);
Command add_bench_command(CLI::App& app);
Command add_view_command(CLI::App& app);
Command add_render_command(CLI::App& app);
Command add_export_command(CLI::App& app);
Command add_import_solution_command(CLI::App& app);

}  // namespace tenon::cli
