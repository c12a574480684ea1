#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <vector>

#include "tenon/cli/commands.h"
#include "tenon/core/error.h"
#include "tenon/execution/execution_json.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/files.h"
#include "tenon/plan/plan_json.h"
#include "tenon/viewer/browser.h"
#include "tenon/viewer/page.h"
#include "tenon/viewer/playback.h"
#include "tenon/viewer/scene_document.h"

namespace tenon::cli {
namespace {

namespace fs = std::filesystem;

struct RenderOptions {
  std::string problem_file;
  std::string plan_file;
  std::string execution_file;
  std::optional<double> time;  // s into the execution
  std::string operation;
  bool all = false;
  std::string out;
  std::string out_dir;
  std::string size = "1280x800";
  std::string camera;
  bool no_labels = false;
};

[[noreturn]] void bad_option(const std::string& message) {
  throw Error(message, ErrorKind::kInput);
}

void parse_size(const std::string& text, int& width, int& height) {
  static const std::regex pattern(R"(([0-9]{1,5})x([0-9]{1,5}))");
  std::smatch match;
  if (!std::regex_match(text, match, pattern))
    bad_option("--size: expected WIDTHxHEIGHT, e.g. 1280x800, found '" + text + "'");
  width = std::stoi(match[1]);
  height = std::stoi(match[2]);
  if (width < 64 || height < 64 || width > 8192 || height > 8192) {
    bad_option("--size: each side must be 64 to 8192 pixels, found '" + text + "'");
  }
}

// AZIMUTH,ELEVATION[,DISTANCE]: degrees, degrees, metres; checked here so the page gets sense.
void check_camera(const std::string& text) {
  std::vector<double> values;
  bool numbers = true;
  std::istringstream items(text);
  for (std::string item; std::getline(items, item, ',');) {
    std::size_t used = 0;
    try {
      values.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      numbers = false;
    }
    numbers = numbers && used == item.size() && std::isfinite(values.back());
  }
  const bool shaped = numbers && (values.size() == 2 || values.size() == 3);
  if (!shaped || std::abs(values[1]) > 90 || (values.size() == 3 && values[2] <= 0)) {
    bad_option(
        "--camera: expected AZIMUTH,ELEVATION[,DISTANCE] (degrees, degrees in [-90, 90], "
        "metres > 0), e.g. -120,35; found '" +
        text + "'");
  }
}

std::string fragment_for(const std::string& operation, const RenderOptions& options) {
  std::string fragment = (options.time ? "t=" + std::to_string(*options.time)
                                       : "op=" + viewer::percent_encoded(operation)) +
                         "&render=1&size=" + options.size;
  if (!options.camera.empty()) fragment += "&camera=" + viewer::percent_encoded(options.camera);
  if (options.no_labels) fragment += "&labels=0";
  return fragment;
}

// The operations to draw and the picture of each.
std::vector<std::pair<std::string, std::string>> pictures(const scene::Problem& problem,
                                                          const RenderOptions& options) {
  std::vector<std::pair<std::string, std::string>> result;
  if (options.time) {
    result.emplace_back("", options.out);
    return result;
  }
  if (options.all) {
    fs::create_directories(options.out_dir);
    for (const auto& operation : problem.operations) {
      result.emplace_back(operation.name,
                          (fs::path(options.out_dir) / (operation.name + ".png")).string());
    }
    return result;
  }
  if (!problem.find_operation(options.operation)) {
    bad_option("--op: the problem has no operation '" + options.operation + "'");
  }
  result.emplace_back(options.operation, options.out);
  return result;
}

// The page the browser loads lives in a private temporary folder, removed afterwards.
class PageFolder {
 public:
  PageFolder() {
    std::string pattern = (fs::temp_directory_path() / "tenon-page-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw IoError("cannot create a temporary folder for the page");
    path_ = pattern;
  }
  ~PageFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  PageFolder(const PageFolder&) = delete;
  PageFolder& operator=(const PageFolder&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string require_browser() {
  const auto chromium = viewer::find_chromium();
  if (chromium) return *chromium;
  throw Error(
      "tenon render needs a headless Chromium and found none: install Debian's package "
      "'chromium' (scripts/install-deps.sh does), or set TENON_CHROMIUM to the browser's "
      "path. `tenon view` writes the same page without a browser.",
      ErrorKind::kIo);
}

int run_render(const RenderOptions& options) {
  int width = 0, height = 0;
  parse_size(options.size, width, height);
  if (!options.camera.empty()) check_camera(options.camera);
  const std::string chromium = require_browser();
  const scene::Problem problem = io::load_problem(options.problem_file);
  const plan::PlanDocument plan = plan::read_plan_file(options.plan_file);
  try {
    viewer::check_plan_fits(problem, plan);
  } catch (const Error& e) {
    throw Error(options.plan_file + ": " + e.what(), e.kind());
  }
  std::optional<execution::ExecutionDocument> execution;
  if (!options.execution_file.empty()) {
    execution = execution::read_execution_file(options.execution_file);
    try {
      viewer::check_execution_fits(problem, plan, *execution,
                                   plan::sha256_of_file(options.plan_file));
    } catch (const Error& e) {
      throw Error(options.execution_file + ": " + e.what(), e.kind());
    }
    if (options.time && (*options.time < 0 || *options.time > execution->makespan)) {
      bad_option("--time: " + std::to_string(*options.time) + " s is outside the execution, 0 to " +
                 std::to_string(execution->makespan) + " s");
    }
  }
  const auto shots = pictures(problem, options);
  const PageFolder folder;
  const std::string page = (folder.path() / "plan.html").string();
  viewer::write_page(page,
                     viewer::scene_document(
                         problem, {.plan = &plan, .execution = execution ? &*execution : nullptr}));
  for (const auto& [operation, png] : shots) {
    viewer::take_screenshot(chromium, {page, fragment_for(operation, options), width, height, png});
    std::cout << "wrote " << png << "\n";
  }
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* sub = app.add_subcommand(
      "render",
      "Write a PNG picture of an operation of a plan (or of every operation), drawn by "
      "the viewer page in headless Chromium (docs/viewer.md)");
  sub->add_option("problem", options->problem_file, "problem file (YAML)")->required();
  sub->add_option("plan", options->plan_file, "plan file (JSON)")->required();
  auto* op = sub->add_option("--op", options->operation, "the operation to draw, by name");
  auto* execution = sub->add_option("--execution", options->execution_file,
                                    "an execution of the plan (tenon execute), for --time");
  auto* time = sub->add_option("--time", options->time,
                               "draw the execution at this time (s), instead of an operation")
                   ->needs(execution)
                   ->excludes(op);
  auto* all = sub->add_flag("--all", options->all, "draw every operation, one picture each");
  op->excludes(all);
  auto* out = sub->add_option("--out", options->out, "the picture (PNG), with --op or --time")
                  ->excludes(all);
  auto* out_dir = sub->add_option("--out-dir", options->out_dir,
                                  "folder for the pictures, OPERATION.png each, with --all")
                      ->needs(all);
  op->needs(out);
  time->needs(out);
  time->excludes(all);
  all->needs(out_dir);
  sub->add_option("--size", options->size,
                  "picture size in pixels, WIDTHxHEIGHT (default 1280x800)");
  sub->add_option("--camera", options->camera,
                  "view direction AZIMUTH,ELEVATION[,DISTANCE]: degrees from +x toward +y, degrees "
                  "above the floor, metres from the operation's centre (default -120,35, fitted)");
  sub->add_flag("--no-labels", options->no_labels, "no labels over the robots");
  sub->callback([op, all, time] {
    if (op->count() == 0 && all->count() == 0 && time->count() == 0) {
      throw CLI::RequiredError(
          "--op NAME with --out FILE, --all with --out-dir DIR, or --execution FILE --time T with "
          "--out FILE,");
    }
  });
  return {sub, [options] { return run_render(*options); }};
}

}  // namespace tenon::cli
