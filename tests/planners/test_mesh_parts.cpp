// A part given as a triangle mesh plans like the same part given as primitives: a box as 12
// triangles gets the box's grasps within the grasp step and the same optimum; the chair with its
// parts as meshes (examples/chair-mesh.yaml) reaches the chair's optimum.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "planners/budget.h"
#include "planners/small_problems.h"
#include "tenon/planners/grasp_csp.h"
#include "tenon/planners/plan_export.h"
#include "tenon/planners/planner.h"
#include "tenon/validate/validate.h"

namespace tenon::planners {
namespace {

namespace fs = std::filesystem;
using tenon::testing::solve_within;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// An ASCII STL of the box of the given full sizes centred on the origin, 12 triangles
// counter-clockwise seen from outside.
std::string box_stl(const Vec3& size) {
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  const auto corner = [&](int i) {
    return Vec3((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                (i & 4 ? 0.5 : -0.5) * size.z());
  };
  std::ostringstream out;
  out.precision(17);
  out << "solid box\n";
  for (const auto& f : faces) {
    out << "facet normal 0 0 0\nouter loop\n";
    for (const int i : f) out << "vertex " << corner(i).transpose() << "\n";
    out << "endloop\nendfacet\n";
  }
  out << "endsolid box\n";
  return out.str();
}

// tests/data/small_pair.yaml with its plate as a mesh, written with the mesh into a fresh folder.
fs::path small_pair_with_mesh_plate() {
  const fs::path folder =
      fs::path(::testing::TempDir()) / ("tenon_mesh_parts_" + std::to_string(::getpid()));
  fs::create_directories(folder);
  std::ofstream(folder / "plate.stl") << box_stl(Vec3(0.16, 0.012, 0.12));
  std::string yaml = read_text(fs::path(TENON_SOURCE_DIR) / "tests/data/small_pair.yaml");
  const std::string box = "{box: [0.16, 0.012, 0.12]}";
  const auto at = yaml.find(box);
  EXPECT_NE(at, std::string::npos);
  yaml.replace(at, box.size(), "{mesh: {file: plate.stl}}");
  std::ofstream(folder / "small_pair_mesh.yaml") << yaml;
  return folder / "small_pair_mesh.yaml";
}

// The naive planner with label arc consistency runs to its end on the small problems: an optimum.
PlannerResult optimum(const tenon::testing::LoadedProblem& p) {
  GraspCsp csp(p.problem, p.domains);
  const auto planner = make_planner(kNaivePlanner);
  return solve_within(*planner, csp, {.seed = 1, .label_arc_consistency = true},
                      {.budget = {.solver_calls = 100000}});
}

TEST(MeshParts, ABoxAsAMeshGetsTheBoxGraspsAndPlansToTheSameOptimum) {
  const auto& with_box =
      tenon::testing::loaded(std::string(TENON_SOURCE_DIR) + "/tests/data/small_pair.yaml");
  const fs::path mesh_problem = small_pair_with_mesh_plate();
  const auto& with_mesh = tenon::testing::loaded(mesh_problem.string());
  // Loading read the mesh into the problem: its folder is not read again, and is not left behind.
  fs::remove_all(mesh_problem.parent_path());
  const auto& box_grasps = with_box.problem.parts[0].grasps;
  const auto& mesh_grasps = with_mesh.problem.parts[0].grasps;
  const double step = with_box.problem.discretization.grasp_step;
  ASSERT_FALSE(mesh_grasps.empty());
  const auto has_near = [&](const std::vector<scene::Grasp>& grasps, const scene::Grasp& grasp) {
    for (const scene::Grasp& other : grasps) {
      if (rotation_distance(other.X_PG, grasp.X_PG) < 1e-9 &&
          translation_distance(other.X_PG, grasp.X_PG) < step)
        return true;
    }
    return false;
  };
  for (const auto& grasp : box_grasps) EXPECT_TRUE(has_near(mesh_grasps, grasp));
  for (const auto& grasp : mesh_grasps) EXPECT_TRUE(has_near(box_grasps, grasp));

  const PlannerResult box_plan = optimum(with_box);
  const PlannerResult mesh_plan = optimum(with_mesh);
  ASSERT_EQ(box_plan.stopped_by, StopReason::kCompleted);
  ASSERT_EQ(mesh_plan.stopped_by, StopReason::kCompleted);
  ASSERT_TRUE(box_plan.best && mesh_plan.best);
  EXPECT_TRUE(box_plan.optimal && mesh_plan.optimal);
  EXPECT_EQ(mesh_plan.regrasps, box_plan.regrasps);
  EXPECT_EQ(mesh_plan.transfers, box_plan.transfers);
}

const std::string kChairMesh = std::string(TENON_SOURCE_DIR) + "/examples/chair-mesh.yaml";

// The chair's optimum is one regrasp (test_chair.cpp); the mesh chair reaches it within the same
// solver-call budget and the plan validates.
TEST(ChairMesh, AnytimeReachesTheChairsOneRegraspAndThePlanValidates) {
  const auto& p = tenon::testing::loaded(kChairMesh);
  ASSERT_TRUE(p.domains.empty_variables().empty());
  GraspCsp csp(p.problem, p.domains);
  SCOPED_TRACE("tenon plan " + kChairMesh + " --target-regrasps 1 --seed 1");
  const auto planner = make_planner(kAnytimePlanner);
  const auto result = solve_within(*planner, csp, {.seed = 1},
                                   {.budget = {.solver_calls = 1000}, .target_regrasps = 1});
  ASSERT_TRUE(result.best.has_value());
  std::cout << "[ figures  ] mesh chair anytime: " << result.regrasps << " regrasps after "
            << result.seconds << " s, " << result.solver_calls << " solver calls\n";
  EXPECT_EQ(result.stopped_by, StopReason::kTarget);
  EXPECT_EQ(result.regrasps, 1);
  const auto report = validate::validate_plan(
      p.problem, make_plan_document(csp, result, std::string(kAnytimePlanner), 1, {}));
  EXPECT_TRUE(report.valid());
  EXPECT_EQ(report.configurations_checked, 18);
}

}  // namespace
}  // namespace tenon::planners
