#include "layering/layering.h"

#include <algorithm>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace tenon::layering {
namespace {

namespace fs = std::filesystem;

// "tenon::scene" and "tenon_scene" name the module scene; other targets name none ("").
std::string module_of_target(const std::string& target) {
  for (const std::string prefix : {"tenon::", "tenon_"}) {
    if (target.rfind(prefix, 0) == 0) return target.substr(prefix.size());
  }
  return {};
}

int position(const ModuleGraph& graph, const std::string& module) {
  const auto it = std::find(graph.order.begin(), graph.order.end(), module);
  return it == graph.order.end() ? -1 : static_cast<int>(it - graph.order.begin());
}

// The modules among the targets; a tenon_ target that is no module (tenon_warnings) is skipped.
std::vector<std::string> modules_among(const ModuleGraph& graph,
                                       const std::vector<std::string>& targets) {
  std::vector<std::string> modules;
  for (const auto& target : targets) {
    const std::string module = module_of_target(target);
    if (!module.empty() && position(graph, module) >= 0) modules.push_back(module);
  }
  return modules;
}

DeclaredModule parse_module_line(std::istringstream& tokens, const std::string& line) {
  DeclaredModule declared;
  std::string token;
  if (!(tokens >> token) || token != "depends") {
    throw std::runtime_error("module graph: expected 'depends' in: " + line);
  }
  std::vector<std::string>* into = &declared.depends;
  while (tokens >> token) {
    if (token == "private") {
      into = &declared.private_depends;
    } else {
      into->push_back(token);
    }
  }
  return declared;
}

std::string relative_name(const fs::path& file, const fs::path& source_root) {
  return fs::relative(file, source_root.parent_path()).generic_string();
}

// The message for one include of `module` that names module `used`, or "" if it may.
std::string include_problem(const ModuleGraph& graph, const std::string& module,
                            const std::set<std::string>& usable, const std::string& used,
                            const std::string& header) {
  if (used == module || usable.count(used) > 0) return {};
  const std::string includes = "module '" + module + "' includes " + header;
  if (position(graph, used) < 0) return includes + ", but there is no module '" + used + "'";
  if (position(graph, used) > position(graph, module)) {
    return "upward include: " + includes + ", but '" + used + "' comes after '" + module +
           "' in the module list";
  }
  return "undeclared include: " + includes + ", but '" + module + "' does not depend on '" + used +
         "' (src/tenon/" + module + "/CMakeLists.txt declares what it depends on)";
}

void check_file(const ModuleGraph& graph, const std::string& module,
                const std::set<std::string>& usable, const fs::path& file,
                const fs::path& source_root, std::vector<std::string>& problems) {
  static const std::regex include(R"(^\s*#\s*include\s*["<](tenon/([A-Za-z0-9_]+)/[^">]*)[">])");
  std::ifstream in(file);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::smatch match;
    if (!std::regex_search(line, match, include)) continue;
    const std::string problem = include_problem(graph, module, usable, match[2], match[1]);
    if (!problem.empty()) {
      problems.push_back(relative_name(file, source_root) + ":" + std::to_string(number) + ": " +
                         problem);
    }
  }
}

void check_dependencies(const ModuleGraph& graph, const std::string& module,
                        const DeclaredModule& declared, std::vector<std::string>& problems) {
  std::vector<std::string> targets = declared.depends;
  targets.insert(targets.end(), declared.private_depends.begin(), declared.private_depends.end());
  for (const auto& target : targets) {
    const std::string used = module_of_target(target);
    if (used.empty()) continue;
    if (position(graph, used) < 0) {
      if (target.rfind("tenon::", 0) == 0) {
        problems.push_back("module '" + module + "' depends on '" + target +
                           "', which is not a module of the list");
      }
      continue;
    }
    if (position(graph, used) >= position(graph, module)) {
      problems.push_back("module '" + module + "' depends on '" + used +
                         "', which does not come before it in the module list: dependencies "
                         "point up the list (core first), so the graph has no cycle");
    }
  }
}

}  // namespace

ModuleGraph parse_module_graph(std::istream& in) {
  ModuleGraph graph;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream tokens(line);
    std::string keyword;
    if (!(tokens >> keyword)) continue;
    if (keyword == "order") {
      for (std::string module; tokens >> module;) graph.order.push_back(module);
    } else if (std::string name; keyword == "module" && tokens >> name) {
      graph.modules[name] = parse_module_line(tokens, line);
    } else {
      throw std::runtime_error("module graph: expected 'order ...' or 'module NAME ...', found: " +
                               line);
    }
  }
  return graph;
}

ModuleGraph read_module_graph(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read the module graph " + file.string());
  return parse_module_graph(in);
}

std::vector<std::string> check_module_graph(const ModuleGraph& graph, const fs::path& source_root) {
  std::vector<std::string> problems;
  for (const auto& [name, declared] : graph.modules) {
    if (position(graph, name) < 0) {
      problems.push_back("module '" + name + "' is declared but not in the module list");
      continue;
    }
    check_dependencies(graph, name, declared, problems);
  }
  for (const auto& module : graph.order) {
    if (fs::is_directory(source_root / "tenon" / module) && graph.modules.count(module) == 0) {
      problems.push_back("module '" + module + "' has a folder but declares no dependencies");
    }
  }
  for (const auto& entry : fs::directory_iterator(source_root / "tenon")) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && position(graph, name) < 0) {
      problems.push_back("folder " + relative_name(entry.path(), source_root) +
                         " is not a module of the list");
    }
  }
  return problems;
}

std::set<std::string> usable_modules(const ModuleGraph& graph, const std::string& module) {
  std::set<std::string> usable{module};
  const auto declared = graph.modules.find(module);
  if (declared == graph.modules.end()) return usable;
  std::vector<std::string> pending = modules_among(graph, declared->second.depends);
  for (const auto& m : modules_among(graph, declared->second.private_depends)) pending.push_back(m);
  // A dependency's own public dependencies come with it; its private ones do not.
  while (!pending.empty()) {
    const std::string next = pending.back();
    pending.pop_back();
    if (!usable.insert(next).second) continue;
    const auto it = graph.modules.find(next);
    if (it == graph.modules.end()) continue;
    for (const auto& m : modules_among(graph, it->second.depends)) pending.push_back(m);
  }
  return usable;
}

std::vector<std::string> check_includes(const ModuleGraph& graph, const fs::path& source_root) {
  std::vector<std::string> problems;
  for (const auto& module : graph.order) {
    const fs::path folder = source_root / "tenon" / module;
    if (!fs::is_directory(folder)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(folder)) {
      if (entry.is_regular_file()) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    const auto usable = usable_modules(graph, module);
    for (const auto& file : files) check_file(graph, module, usable, file, source_root, problems);
  }
  return problems;
}

}  // namespace tenon::layering
