#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "tenon/cli/commands.h"
#include "tenon/cli/exit_codes.h"
#include "tenon/cli/parameter_flags.h"
#include "tenon/core/error.h"
#include "tenon/experiments/bench.h"
#include "tenon/experiments/plots.h"
#include "tenon/plan/files.h"

namespace tenon::cli {
namespace {

struct BenchOptions {
  std::vector<std::string> problem_files;
  std::vector<std::string> planners{std::string(planners::default_planner().name)};
  int seeds = 1;
  int naive_seeds = -1;
  std::uint64_t first_seed = 1;
  double time_limit = 60.0;
  double naive_time_limit = -1.0;
  std::string out = "bench-results";
  bool plots = true;
  bool regrasp_plots = true;
  int threads = 0;
  std::shared_ptr<ParameterFlags> flags;  // the planner parameters
  std::shared_ptr<ResolutionFlags> resolution;
};

std::string planner_list() {
  std::string list;
  for (const auto& name : planners::planner_names()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

experiments::BenchConfig bench_config(const BenchOptions& options) {
  experiments::BenchConfig config;
  config.problem_files = options.problem_files;
  config.planners = options.planners;
  config.seeds = options.seeds;
  config.naive_seeds = options.naive_seeds;
  config.first_seed = options.first_seed;
  config.time_limit = options.time_limit;
  config.naive_time_limit = options.naive_time_limit;
  config.threads = options.threads;
  planners::RunOptions run;
  planners::apply_option_texts(run, options.flags->given(), "the command line");
  config.planner_options = run.planner_options;
  config.resolution = options.resolution->given();
  return config;
}

// runs.csv, runs.json and table.txt into the output folder; the table also on standard output.
void write_results(const BenchOptions& options, const std::vector<experiments::RunRecord>& runs,
                   const std::vector<experiments::TableRow>& table) {
  const std::filesystem::path folder(options.out);
  std::filesystem::create_directories(folder);
  std::ostringstream csv;
  experiments::write_csv(csv, runs);
  plan::write_file_atomically((folder / "runs.csv").string(), csv.str());
  plan::write_file_atomically((folder / "runs.json").string(), experiments::to_json(runs));
  std::ostringstream text;
  experiments::print_table_one(text, table);
  plan::write_file_atomically((folder / "table.txt").string(), text.str());
  std::cout << text.str();
}

void draw_plots(const BenchOptions& options, const std::vector<experiments::RunRecord>& runs,
                const std::vector<experiments::TableRow>& table) {
  for (const auto& row : table) {
    std::string error;
    if (options.regrasp_plots && !experiments::plot_regrasps(runs, row.instance, options.out,
                                                             row.instance + "-regrasps", error)) {
      std::cerr << "bench: warning: " << error << "\n";
    }
    if (!experiments::plot_transfers(runs, row.instance, options.out, row.instance + "-transfers",
                                     error)) {
      std::cerr << "bench: warning: " << error << "\n";
    }
  }
}

int run_bench_command(const BenchOptions& options) {
  plan::check_output_folder(options.out);
  const experiments::BenchConfig config = bench_config(options);
  const bool terminal = isatty(STDERR_FILENO) != 0;
  experiments::BenchProgress progress;
  progress.status = [terminal](const std::string& line) {
    if (terminal) {
      std::cerr << "\r\033[K"
                << "bench: " << line << std::flush;
    } else {
      std::cerr << "bench: " << line << "\n";
    }
  };
  const auto runs = experiments::run_bench(config, progress);
  if (terminal) std::cerr << "\n";

  const auto table = experiments::table_one(runs);
  write_results(options, runs, table);
  if (options.plots) draw_plots(options, runs, table);
  std::cerr << "bench: " << runs.size() << " runs; results in " << options.out
            << "/runs.csv, runs.json, table.txt" << (options.plots ? " and the plots there" : "")
            << "\n";
  int invalid = 0;
  for (const auto& run : runs) invalid += run.plan_found && !run.plan_valid;
  if (invalid > 0) {
    std::cerr << "bench: " << invalid << " plans failed validation (see the violations column)\n";
    return status(ExitCode::kInvalidPlan);
  }
  return 0;
}

}  // namespace

Command add_bench_command(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* sub = app.add_subcommand(
      "bench",
      "Run planners over problem files for several seeds, validate every plan, and write "
      "a CSV and JSON row per run, the paper's Table I and plots");
  sub->add_option("problems", options->problem_files, "problem files (YAML)")->required();
  sub->add_option("--planners", options->planners, "planners to run, of " + planner_list())
      ->check(CLI::IsMember(planners::planner_names()))
      ->capture_default_str();
  sub->add_option("--seeds", options->seeds,
                  "runs per planner and problem, seeds first-seed, +1, ...")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--naive-seeds", options->naive_seeds,
                  "runs per problem of each planner that is not anytime, such as naive (default: "
                  "--seeds)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--first-seed", options->first_seed, "seed of the first run")
      ->capture_default_str();
  sub->add_option("--time-limit", options->time_limit, "seconds per run at most")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--naive-time-limit", options->naive_time_limit,
                  "seconds per run of a planner that is not anytime, such as naive, at most "
                  "(default: --time-limit)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--out", options->out, "folder for runs.csv, runs.json, table.txt and plots")
      ->capture_default_str();
  sub->add_flag("!--no-plots", options->plots, "do not call gnuplot");
  sub->add_flag("!--no-regrasp-plots", options->regrasp_plots,
                "only the transfers-over-time plots, not the Fig. 5 regrasp plots");
  options->flags = std::make_shared<ParameterFlags>(*sub, planners::planner_parameters());
  options->resolution = std::make_shared<ResolutionFlags>(*sub);
  sub->add_option("--threads", options->threads, "threads for building domains (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  return {sub, [options] { return run_bench_command(*options); }};
}

}  // namespace tenon::cli
