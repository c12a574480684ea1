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
