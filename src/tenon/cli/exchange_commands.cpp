#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "tenon/cli/commands.h"
#include "tenon/cli/domain_report.h"
#include "tenon/cli/exit_codes.h"
#include "tenon/cli/parameter_flags.h"
#include "tenon/cli/signals.h"
#include "tenon/core/error.h"
#include "tenon/core/text.h"
#include "tenon/domain/domain.h"
#include "tenon/exchange/cost_network.h"
#include "tenon/exchange/toulbar2.h"
#include "tenon/exchange/value_map.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/files.h"
#include "tenon/plan/plan_json.h"
#include "tenon/planners/grasp_csp.h"

namespace tenon::cli {
namespace {

struct ExportOptions {
  std::string problem_file;
  std::string format = "wcsp";
  std::string out;
  std::string map;  // default: out + ".map.json"
  int threads = 0;
  double max_pairs = kDefaultMaxPairs;
  bool quiet = false;
  std::shared_ptr<ResolutionFlags> resolution;

  // About half a minute of collision checks on one core, for a network of at most half as many
  // tuples (under 1 GB of memory and of file): beyond it toulbar2 is rarely of use. The full
  // resolution of a Table I instance is far beyond (Stairs-4: 3.8e9 pairs, up to 1.9e9 tuples).
  static constexpr double kDefaultMaxPairs = 1e8;
};

struct ImportOptions {
  std::string problem_file;
  std::string solution_file;
  std::string map;
  std::string out;
  int threads = 0;
};

std::string map_file_of(const ExportOptions& options) {
  return options.map.empty() ? options.out + ".map.json" : options.map;
}

std::string read_text(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError({path, 0, 0}, "cannot read the " + what + " " + path +
                                       ": it does not exist or is not a readable file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Refuses an export that would check more configuration pairs than --max-pairs, before any is
// checked, naming the operation with the most and what to do.
void check_pair_count(const ExportOptions& options, const scene::Problem& problem,
                      const exchange::PairCount& pairs) {
  if (static_cast<double>(pairs.total) <= options.max_pairs) return;
  throw Error(
      "exporting " + options.problem_file + " would check " +
          rough_text(static_cast<double>(pairs.total)) + " configuration pairs (operation " +
          in_quotes(problem.operation(pairs.operation_with_most).name) + " alone " +
          rough_text(static_cast<double>(pairs.largest_operation)) + "), more than --max-pairs " +
          rough_text(options.max_pairs) + ": at a few million pairs a second that is " +
          rough_text(static_cast<double>(pairs.total) / 3e6 / 60) +
          " minutes or so, for a network of up to " +
          rough_text(static_cast<double>(pairs.total) / 2) +
          " tuples. Export at coarser steps (for example --base-distance-step 0.12 "
          "--base-yaw-step-deg 60 --grasp-step 0.06, docs/exchange.md), or raise --max-pairs if "
          "you mean it",
      ErrorKind::kInput);
}

// The pair checks' progress on stderr: a line redrawn on a terminal, else a line every 10 s.
class PairProgressLine {
 public:
  PairProgressLine() : terminal_(isatty(STDERR_FILENO) != 0) {}
  void operator()(std::uint64_t checked, std::uint64_t total) {
    const auto now = std::chrono::steady_clock::now();
    const double interval = terminal_ ? 0.1 : 10.0;
    const bool done = checked == total;
    if (!done && std::chrono::duration<double>(now - last_).count() < interval) return;
    last_ = now;
    std::ostringstream line;
    line << "tenon: checking configuration pairs: " << rough_text(static_cast<double>(checked))
         << " of " << rough_text(static_cast<double>(total)) << " (" << std::fixed
         << std::setprecision(0)
         << 100.0 * static_cast<double>(checked) / static_cast<double>(total) << " %)";
    if (terminal_) {
      std::cerr << "\r\033[K" << line.str() << (done ? "\n" : "") << std::flush;
      open_line_ = !done;
    } else if (!done) {
      std::cerr << line.str() << "\n";
    }
  }

  // Ends a line left open on a terminal, so that what follows starts on a line of its own.
  void close_line() {
    if (open_line_) std::cerr << "\n";
    open_line_ = false;
  }

 private:
  bool terminal_;
  bool open_line_ = false;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

int run_export(const ExportOptions& options) {
  const auto format = exchange::format_named(options.format);
  const std::string map_file = map_file_of(options);
  plan::check_output_file(options.out, {options.problem_file});
  plan::check_output_file(map_file, {options.problem_file, options.out});
  const scene::Problem problem =
      io::load_problem(options.problem_file, options.resolution->given());
  // main has installed the handlers already; an export run in-process has not.
  const StopConditionPtr interrupt = interrupt_stop();
  const domain::Domains domains =
      build_domains_telling(problem, options.threads, options.quiet, interrupt);
  if (!domains.complete) {
    std::cerr << "tenon: interrupted while building domains; nothing written\n";
    return status(ExitCode::kNoPlan);
  }
  if (report_empty_domains(problem, domains)) return status(ExitCode::kInfeasible);
  const exchange::PairCount pairs = exchange::configuration_pairs(domains);
  check_pair_count(options, problem, pairs);
  if (!options.quiet) {
    std::cerr << "tenon: " << domains.total_values() << " configurations in "
              << domains.variables.size() << " variables; checking "
              << rough_text(static_cast<double>(pairs.total)) << " configuration pairs\n";
  }
  planners::GraspCsp csp(problem, domains);
  PairProgressLine progress;
  std::uint64_t pairs_checked = 0;
  const auto tell = [&](std::uint64_t checked, std::uint64_t total) {
    pairs_checked = checked;
    if (!options.quiet) progress(checked, total);
  };
  const std::optional<exchange::CostNetwork> built =
      exchange::build_cost_network(csp, tell, interrupt);
  if (!built) {
    progress.close_line();
    std::cerr << "tenon: interrupted after checking "
              << rough_text(static_cast<double>(pairs_checked)) << " of "
              << rough_text(static_cast<double>(pairs.total))
              << " configuration pairs; nothing written\n";
    return status(ExitCode::kNoPlan);
  }
  // From here a signal only raises the flag again: both files are written whole.
  const exchange::CostNetwork& network = *built;
  plan::write_file_atomically(
      options.out, [&](std::ostream& out) { exchange::write_text(out, network, *format); });
  plan::write_file_atomically(map_file, exchange::value_map_json(csp, network, *format));
  std::cerr << "tenon: " << network.variables.size() << " variables (" << domains.variables.size()
            << " configurations, " << csp.slots().size() << " transfers), "
            << network.functions.size() << " cost functions, " << network.tuple_count()
            << " tuples written to " << options.out << "; value map in " << map_file << "\n";
  return 0;
}

// The problem as exported: the map's discretization in place of the file's.
scene::Problem problem_of_map(const ImportOptions& options, const exchange::ValueMap& map) {
  const scene::ResolutionOverride resolution{
      .base_distance_step = map.discretization.base_distance_step,
      .base_yaw_step = map.discretization.base_yaw_step,
      .grasp_step = map.discretization.grasp_step};
  scene::Problem problem = io::load_problem(options.problem_file, resolution);
  if (!map.problem_sha256.empty() &&
      plan::sha256_of_file(options.problem_file) != map.problem_sha256) {
    // A map beside the wrong network is the likelier slip than an edited file: say which.
    if (!map.problem_name.empty() && map.problem_name != problem.name) {
      throw InputError({options.map, 0, 0},
                       "the value map was exported from problem '" + map.problem_name +
                           "', not from '" + problem.name + "' of " + options.problem_file +
                           "; give the map written beside the network of this problem");
    }
    throw InputError({options.map, 0, 0}, "the value map was exported from another version of " +
                                              options.problem_file +
                                              " (its sha256 differs); export again from this file");
  }
  return problem;
}

int run_import(const ImportOptions& options) {
  plan::check_output_file(options.out, {options.problem_file, options.solution_file, options.map});
  const exchange::ValueMap map =
      exchange::read_value_map(read_text(options.map, "value map"), options.map);
  const auto solution = exchange::read_solution(read_text(options.solution_file, "solution file"),
                                                options.solution_file, map.domain_sizes);
  const scene::Problem problem = problem_of_map(options, map);
  const domain::Domains domains =
      build_domains_telling(problem, options.threads, /*quiet=*/true, nullptr);
  planners::GraspCsp csp(problem, domains);
  const plan::PlanDocument document =
      exchange::plan_from_solution(csp, map, solution, options.solution_file);
  plan::write_file_atomically(options.out, plan::to_json(document));
  std::cerr << "tenon: " << document.regrasps << " regrasps, " << document.transfers << " of "
            << document.potential_transfers << " transfers; plan written to " << options.out
            << "\n";
  return 0;
}

}  // namespace

Command add_export_command(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "Write the whole discrete problem (domains, forbidden configuration pairs, transfer costs) "
      "as a cost function network in toulbar2's wcsp or cfn format, with a value map");
  sub->add_option("problem", options->problem_file, "problem file (YAML)")->required();
  sub->add_option("--format", options->format, "wcsp or cfn")
      ->check(CLI::IsMember({"wcsp", "cfn"}))
      ->default_str("wcsp");
  sub->add_option("--out", options->out, "the network file to write")->required();
  sub->add_option("--map", options->map,
                  "the value map to write (JSON: every variable's values as configurations and "
                  "grasps); OUT.map.json if omitted");
  options->resolution = std::make_shared<ResolutionFlags>(*sub);
  sub->add_option("--threads", options->threads, "threads for building domains (0: all cores)")
      ->check(non_negative_number());
  sub->add_option("--max-pairs", options->max_pairs,
                  "the most configuration pairs the export may check (every two robots of an "
                  "operation); more is refused with exit 2 before any check")
      ->check(CLI::PositiveNumber)
      ->default_str("1e8");
  sub->add_flag("--quiet", options->quiet, "no progress on stderr, only the closing line");
  return {sub, [options] { return run_export(*options); }};
}

Command add_import_solution_command(CLI::App& app) {
  auto options = std::make_shared<ImportOptions>();
  CLI::App* sub = app.add_subcommand(
      "import-solution",
      "Turn a toulbar2 solution (toulbar2 FILE -w=SOLUTION) of an exported network into a plan "
      "file that tenon validate checks");
  sub->add_option("problem", options->problem_file, "problem file (YAML) that was exported")
      ->required();
  sub->add_option("solution", options->solution_file, "solution file toulbar2 wrote")->required();
  sub->add_option("--map", options->map, "the value map tenon export wrote")->required();
  sub->add_option("--out", options->out, "plan file to write (JSON)")->required();
  sub->add_option("--threads", options->threads, "threads for building domains (0: all cores)")
      ->check(non_negative_number());
  return {sub, [options] { return run_import(*options); }};
}

}  // namespace tenon::cli
