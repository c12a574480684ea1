#include "tenon/cli/commands.h"
namespace tenon::cli {
Command add_bench_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("bench", "in progress");
  return {sub, [] { return 1; }};
}
}  // namespace tenon::cli
