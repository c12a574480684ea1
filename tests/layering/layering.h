#pragma once

// The layering rule the build enforces: a module's sources include only headers of the module
// itself and of modules it declares (DEPENDS or PRIVATE_DEPENDS of its tenon_module call) or
// reaches through the public dependencies of those; and the declared graph points up the module
// list of the top-level CMakeLists.txt, so it has no cycle. The graph is the text file the
// top-level CMakeLists.txt writes into the build tree (tenon_write_module_graph).

#include <filesystem>
#include <istream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace tenon::layering {

struct DeclaredModule {
  std::vector<std::string> depends;          // targets, as given to CMake
  std::vector<std::string> private_depends;  // targets, as given to CMake
};

struct ModuleGraph {
  std::vector<std::string> order;  // the module list, lowest first
  std::map<std::string, DeclaredModule> modules;
};

// Parses "order m1 m2 ..." and "module NAME depends T... private T..." lines. Throws
// std::runtime_error naming the line on anything else.
ModuleGraph parse_module_graph(std::istream& in);
ModuleGraph read_module_graph(const std::filesystem::path& file);

// Problems of the declared graph itself, one message each: a module not in the list, a listed
// module with a folder but no declaration, a dependency on a target named like a module that is
// none, a dependency on a module at or below the dependent in the list (a cycle or an upward
// edge). `source_root` holds tenon/<module>/ folders.
std::vector<std::string> check_module_graph(const ModuleGraph& graph,
                                            const std::filesystem::path& source_root);

// Every #include "tenon/<module>/..." in source_root/tenon/<m>/ checked against the graph: one
// message per include that names an unknown module, an upward module or an undeclared one,
// starting "FILE:LINE:" and naming both modules.
std::vector<std::string> check_includes(const ModuleGraph& graph,
                                        const std::filesystem::path& source_root);

// The modules whose headers sources of `module` may include (itself included).
std::set<std::string> usable_modules(const ModuleGraph& graph, const std::string& module);

}  // namespace tenon::layering
