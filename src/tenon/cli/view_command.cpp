#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "tenon/cli/commands.h"
#include "tenon/core/error.h"
#include "tenon/domain/domain.h"
#include "tenon/execution/execution_json.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/files.h"
#include "tenon/plan/plan_json.h"
#include "tenon/viewer/page.h"
#include "tenon/viewer/playback.h"
#include "tenon/viewer/scene_document.h"

namespace tenon::cli {
namespace {

struct ViewOptions {
  std::string problem_file;
  std::string plan_file;
  std::string execution_file;
  bool domains = false;
  std::string out;
};

std::string megabytes(std::uintmax_t bytes) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(2) << static_cast<double>(bytes) / 1e6 << " MB";
  return text.str();
}

int run_view(const ViewOptions& options) {
  plan::check_output_file(options.out,
                          {options.problem_file, options.plan_file, options.execution_file});
  if (!options.execution_file.empty() && options.plan_file.empty()) {
    throw Error("--execution " + options.execution_file +
                    ": an execution is played with the plan it executes; give it: tenon view "
                    "PROBLEM.yaml PLAN.json --execution EXECUTION.json --out PAGE.html",
                ErrorKind::kInput);
  }
  const scene::Problem problem = io::load_problem(options.problem_file);
  std::optional<plan::PlanDocument> plan;
  if (!options.plan_file.empty()) {
    plan = plan::read_plan_file(options.plan_file);
    try {
      viewer::check_plan_fits(problem, *plan);
    } catch (const Error& e) {
      throw Error(options.plan_file + ": " + e.what(), e.kind());
    }
  }
  std::optional<execution::ExecutionDocument> execution;
  if (!options.execution_file.empty()) {
    execution = execution::read_execution_file(options.execution_file);
    try {
      viewer::check_execution_fits(problem, *plan, *execution,
                                   plan::sha256_of_file(options.plan_file));
    } catch (const Error& e) {
      throw Error(options.execution_file + ": " + e.what(), e.kind());
    }
  }
  // Without a plan the page shows each variable's domain size, so the domains are built then too.
  std::optional<domain::Domains> domains;
  if (!plan || options.domains) {
    std::cerr << "tenon: building the domains\n";
    domains = domain::build_domains(problem, {});
  }
  const viewer::SceneSources sources{plan ? &*plan : nullptr, domains ? &*domains : nullptr,
                                     execution ? &*execution : nullptr};
  const viewer::SceneOptions scene_options{.ghosts_per_variable =
                                               options.domains ? viewer::kGhostsPerVariable : 0};
  viewer::write_page(options.out, viewer::scene_document(problem, sources, scene_options));
  std::cout << "wrote " << options.out << " (" << megabytes(std::filesystem::file_size(options.out))
            << ")\n";
  return 0;
}

}  // namespace

Command add_view_command(CLI::App& app) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* sub = app.add_subcommand(
      "view",
      "Write a self-contained HTML page that shows a problem, or a plan of it, in 3D "
      "(docs/viewer.md); open it from disk in any browser");
  sub->add_option("problem", options->problem_file, "problem file (YAML)")->required();
  sub->add_option("plan", options->plan_file,
                  "plan file (JSON); without it the page shows the problem and its domain sizes");
  sub->add_flag("--domains", options->domains,
                "also build the domains and embed a sample of every variable's configurations "
                "as ghosts");
  sub->add_option("--execution", options->execution_file,
                  "an execution of the plan (tenon execute) to play on the page with a time "
                  "slider");
  sub->add_option("--out", options->out, "the page to write (HTML)")->required();
  return {sub, [options] { return run_view(*options); }};
}

}  // namespace tenon::cli
