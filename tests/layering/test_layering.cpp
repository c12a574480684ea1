// The layering of the modules, checked on the real sources against the module graph the build
// declares, and the checker itself on small trees that break the rule in each way.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/run_tenon.h"
#include "layering/layering.h"

namespace tenon::layering {
namespace {

namespace fs = std::filesystem;
using tenon::testing::TempFolder;

const fs::path kSources = fs::path(TENON_SOURCE_DIR) / "src";
const fs::path kGraph = fs::path(TENON_BINARY_DIR) / "module_graph.txt";

std::string listed(const std::vector<std::string>& problems) {
  std::string text;
  for (const auto& problem : problems) text += "\n  " + problem;
  return text;
}

ModuleGraph graph_of(const std::string& text) {
  std::istringstream in(text);
  return parse_module_graph(in);
}

// A source tree under a temporary folder: root()/tenon/<module>/<file>.
class Tree {
 public:
  void write(const std::string& relative, const std::string& text) {
    const fs::path file = root() / "tenon" / relative;
    fs::create_directories(file.parent_path());
    std::ofstream(file) << text;
  }
  [[nodiscard]] fs::path root() const { return fs::path(folder_.path()) / "src"; }

 private:
  TempFolder folder_;
};

// core <- geometry (core private) <- robot (geometry public) <- app (robot public).
const std::string kSmallGraph =
    "order core geometry robot app\n"
    "module core depends Eigen3::Eigen private\n"
    "module geometry depends private tenon::core fcl tenon_warnings\n"
    "module robot depends tenon::geometry private\n"
    "module app depends tenon::robot private\n";

TEST(Layering, TheDeclaredModuleGraphPointsUpTheModuleList) {
  const auto graph = read_module_graph(kGraph);
  ASSERT_FALSE(graph.order.empty());
  EXPECT_EQ(graph.order.front(), "core");
  const auto problems = check_module_graph(graph, kSources);
  EXPECT_TRUE(problems.empty()) << listed(problems);
}

TEST(Layering, EveryIncludeOfTheSourcesIsOfTheModuleOrOneItDependsOn) {
  const auto problems = check_includes(read_module_graph(kGraph), kSources);
  EXPECT_TRUE(problems.empty()) << listed(problems);
}

TEST(Layering, TheValidatorReachesNoSolver) {
  const auto usable = usable_modules(read_module_graph(kGraph), "validate");
  for (const std::string module : {"scene", "robot", "geometry", "plan", "core"}) {
    EXPECT_TRUE(usable.count(module)) << module;
  }
  for (const std::string module : {"domain", "csp", "planners", "io"}) {
    EXPECT_FALSE(usable.count(module)) << module;
  }
}

TEST(Layering, ThePlanModuleStandsOnTheRobotAlone) {
  const auto usable = usable_modules(read_module_graph(kGraph), "plan");
  EXPECT_EQ(usable, (std::set<std::string>{"plan", "robot", "geometry", "core"}));
}

TEST(LayeringChecker, AcceptsIncludesOfTheModuleItsDependenciesAndTheirPublicOnes) {
  Tree tree;
  tree.write("app/app.cpp",
             "#include \"tenon/app/app.h\"\n#include \"tenon/robot/robot.h\"\n"
             "#include <tenon/geometry/shape.h>\n#include <vector>\n");
  tree.write("geometry/shape.cpp", "#include \"tenon/core/math.h\"\n");
  const auto graph = graph_of(kSmallGraph);
  EXPECT_TRUE(check_module_graph(graph, tree.root()).empty());
  const auto problems = check_includes(graph, tree.root());
  EXPECT_TRUE(problems.empty()) << listed(problems);
}

TEST(LayeringChecker, RejectsAnUpwardIncludeNamingFileLineAndBothModules) {
  Tree tree;
  tree.write("core/math.h", "#pragma once\n\n#include \"tenon/robot/robot_model.h\"\n");
  const auto problems = check_includes(graph_of(kSmallGraph), tree.root());
  ASSERT_EQ(problems.size(), 1u) << listed(problems);
  EXPECT_EQ(problems[0],
            "src/tenon/core/math.h:3: upward include: module 'core' includes "
            "tenon/robot/robot_model.h, but 'robot' comes after 'core' in the module list");
}

TEST(LayeringChecker, RejectsAnIncludeOfAModuleThatIsNotDeclared) {
  Tree tree;
  tree.write("app/app.cpp", "// uses the base\n#  include \"tenon/core/math.h\"\n");
  auto graph = graph_of(kSmallGraph);
  graph.modules["app"].depends = {"tenon::geometry"};
  const auto problems = check_includes(graph, tree.root());
  ASSERT_EQ(problems.size(), 1u) << listed(problems);
  EXPECT_NE(problems[0].find("src/tenon/app/app.cpp:2: undeclared include"), std::string::npos)
      << problems[0];
  EXPECT_NE(problems[0].find("'app' does not depend on 'core'"), std::string::npos) << problems[0];
}

TEST(LayeringChecker, APrivateDependencyIsNotPassedOn) {
  Tree tree;
  tree.write("robot/robot.cpp", "#include \"tenon/core/math.h\"\n");
  const auto problems = check_includes(graph_of(kSmallGraph), tree.root());
  ASSERT_EQ(problems.size(), 1u) << listed(problems);
  EXPECT_NE(problems[0].find("'robot' does not depend on 'core'"), std::string::npos)
      << problems[0];
}

TEST(LayeringChecker, RejectsAnIncludeOfNoModule) {
  Tree tree;
  tree.write("app/app.cpp", "#include \"tenon/viewer/window.h\"\n");
  const auto problems = check_includes(graph_of(kSmallGraph), tree.root());
  ASSERT_EQ(problems.size(), 1u) << listed(problems);
  EXPECT_NE(problems[0].find("there is no module 'viewer'"), std::string::npos) << problems[0];
}

TEST(LayeringChecker, TheRealGraphRejectsTheValidatorIncludingAPlanner) {
  Tree tree;
  tree.write("validate/validate.cpp",
             "#include \"tenon/validate/validate.h\"\n#include \"tenon/planners/planner.h\"\n");
  const auto problems = check_includes(read_module_graph(kGraph), tree.root());
  ASSERT_EQ(problems.size(), 1u) << listed(problems);
  EXPECT_NE(problems[0].find("src/tenon/validate/validate.cpp:2: undeclared include: module "
                             "'validate' includes tenon/planners/planner.h"),
            std::string::npos)
      << problems[0];
}

TEST(LayeringChecker, RejectsACycleInTheDeclaredGraph) {
  Tree tree;
  tree.write("core/math.h", "");
  tree.write("robot/robot.h", "");
  const auto graph = graph_of(
      "order core robot\n"
      "module core depends tenon::robot private\n"
      "module robot depends tenon::core private\n");
  const auto problems = check_module_graph(graph, tree.root());
  ASSERT_EQ(problems.size(), 1u) << listed(problems);
  EXPECT_NE(problems[0].find("module 'core' depends on 'robot', which does not come before it"),
            std::string::npos)
      << problems[0];
}

TEST(LayeringChecker, RejectsModulesTheListDoesNotHave) {
  Tree tree;
  tree.write("core/math.h", "");
  tree.write("viewer/window.h", "");
  auto graph = graph_of("order core robot\nmodule core depends private\n");
  graph.modules["robot"].depends = {"tenon::viewer"};
  graph.modules["extra"] = {};
  const auto problems = check_module_graph(graph, tree.root());
  EXPECT_EQ(problems.size(), 3u) << listed(problems);
  const std::string all = listed(problems);
  EXPECT_NE(all.find("module 'extra' is declared but not in the module list"), std::string::npos);
  EXPECT_NE(all.find("depends on 'tenon::viewer', which is not a module"), std::string::npos);
  EXPECT_NE(all.find("folder src/tenon/viewer is not a module of the list"), std::string::npos);
}

TEST(LayeringChecker, RefusesAGraphItCannotRead) {
  EXPECT_THROW(graph_of("order core\nmodul core depends\n"), std::runtime_error);
  EXPECT_THROW(graph_of("module core private\n"), std::runtime_error);
  EXPECT_THROW(read_module_graph("/nonexistent/module_graph.txt"), std::runtime_error);
}

}  // namespace
}  // namespace tenon::layering
