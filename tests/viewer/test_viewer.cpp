// The viewer's scene document against the collision model: what the page draws for a robot is
// exactly the robot's collision bodies at its configuration (same shapes, same world poses), each
// operation has its robots and parts, and a plan of another problem is refused. The plans come
// from the real `tenon plan`, stopped on a regrasp target.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "cli/run_tenon.h"
#include "tenon/core/error.h"
#include "tenon/domain/domain.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/plan/plan_json.h"
#include "tenon/viewer/page.h"
#include "tenon/viewer/scene_document.h"

namespace tenon::viewer {
namespace {

using Json = nlohmann::ordered_json;
using tenon::testing::run_tenon;
using tenon::testing::slurp;
using tenon::testing::TempFolder;

const std::string kSource = TENON_SOURCE_DIR;
const std::string kChair = kSource + "/examples/chair.yaml";
const std::string kSmallPair = kSource + "/tests/data/small_pair.yaml";

// `tenon plan` with a regrasp target as its stop (the time limit is a net that never decides).
plan::PlanDocument plan_with_cli(const std::string& problem, int target_regrasps,
                                 const TempFolder& folder) {
  const std::string out = folder.file(std::filesystem::path(problem).stem().string() + ".json");
  const auto run =
      run_tenon({"plan", problem, "--seed", "1", "--target-regrasps",
                 std::to_string(target_regrasps), "--time-limit", "1000", "--quiet", "--out", out});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return plan::read_plan_file(out);
}

struct ChairScene {
  TempFolder folder;
  scene::Problem problem;
  plan::PlanDocument plan;
  Json document;
};

const ChairScene& chair() {
  static const std::unique_ptr<ChairScene> made = [] {
    auto result = std::make_unique<ChairScene>();
    result->problem = io::load_problem(kChair);
    result->plan = plan_with_cli(kChair, 1, result->folder);
    result->document = scene_document(result->problem, {.plan = &result->plan});
    return result;
  }();
  return *made;
}

double rotation_gap(const Pose& a, const Pose& b) {
  return (a.linear() - b.linear()).cwiseAbs().maxCoeff();
}
double translation_gap(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}

// The document's shape `index` is the model's shape.
void expect_same_shape(const Json& shapes, const Json& index, const geometry::Shape& shape,
                       const std::string& what) {
  const Json& drawn = shapes.at(index.get<std::size_t>());
  if (const auto* box = std::get_if<geometry::Box>(&shape)) {
    ASSERT_EQ(drawn.at("type"), "box") << what;
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(drawn.at("size").at(k).get<double>(), box->size[k]) << what;
  } else if (const auto* cylinder = std::get_if<geometry::Cylinder>(&shape)) {
    ASSERT_EQ(drawn.at("type"), "cylinder") << what;
    EXPECT_EQ(drawn.at("radius").get<double>(), cylinder->radius) << what;
    EXPECT_EQ(drawn.at("length").get<double>(), cylinder->length) << what;
  } else if (const auto* sphere = std::get_if<geometry::Sphere>(&shape)) {
    ASSERT_EQ(drawn.at("type"), "sphere") << what;
    EXPECT_EQ(drawn.at("radius").get<double>(), sphere->radius) << what;
  } else {
    ASSERT_EQ(drawn.at("type"), "mesh") << what;
  }
}

// Every primitive drawn for `robot` (a robot or a ghost entry of the document) is the matching
// collision primitive of the model at q, posed by the model's own body poses on the floor.
void expect_robot_is_collision_model(const scene::Problem& problem, const Json& document,
                                     const Json& robot, const robot::RobotConfiguration& q,
                                     const std::string& what) {
  const robot::RobotModel& model = *problem.team.model;
  std::vector<Pose> X_WB;
  model.body_poses(q, X_WB);
  const auto bodies = model.bodies();
  const Json& drawn_bodies = document.at("robot_model").at("bodies");
  ASSERT_EQ(drawn_bodies.size(), bodies.size());
  std::size_t k = 0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto& primitives = bodies[b].geometry.primitives();
    ASSERT_EQ(drawn_bodies[b].at("primitives").size(), primitives.size()) << bodies[b].name;
    for (std::size_t p = 0; p < primitives.size(); ++p, ++k) {
      const std::string where =
          what + ", body " + bodies[b].name + ", primitive " + std::to_string(p);
      expect_same_shape(document.at("shapes"), drawn_bodies[b]["primitives"][p].at("shape"),
                        primitives[p].shape, where);
      Pose X_WS = X_WB[b] * primitives[p].X_FS;
      X_WS.translation().z() += problem.floor_height;
      const Pose drawn = pose_from_array(robot.at("primitives").at(k));
      EXPECT_LT(translation_gap(drawn, X_WS), 1e-12) << where;
      EXPECT_LT(rotation_gap(drawn, X_WS), 1e-12) << where;
    }
  }
  EXPECT_EQ(robot.at("primitives").size(), k) << what;
}

robot::RobotConfiguration configuration_of(const Json& robot) {
  robot::RobotConfiguration q;
  q.base = {robot["base"]["x"].get<double>(), robot["base"]["y"].get<double>(),
            robot["base"]["yaw"].get<double>()};
  q.arm.size = static_cast<int>(robot["joints"].size());
  for (int j = 0; j < q.arm.size; ++j)
    q.arm[j] = robot["joints"][static_cast<std::size_t>(j)].get<double>();
  q.gripper_opening = robot["gripper_opening"].get<double>();
  return q;
}

TEST(SceneDocument, EveryRobotOfTheChairPlanIsItsCollisionBodiesAtItsConfiguration) {
  const ChairScene& c = chair();
  for (std::size_t o = 0; o < c.problem.operations.size(); ++o) {
    const Json& inputs = c.document["operations"][o]["inputs"];
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const Json& robot = inputs[i].at("robot");
      // The configuration drawn is the plan's, bit for bit.
      const auto& planned = c.plan.operations[o].inputs[i].q;
      const auto drawn = configuration_of(robot);
      EXPECT_EQ(drawn.base.x, planned.base.x);
      EXPECT_EQ(drawn.base.yaw, planned.base.yaw);
      for (int j = 0; j < planned.arm.size; ++j) EXPECT_EQ(drawn.arm[j], planned.arm[j]);
      expect_robot_is_collision_model(c.problem, c.document, robot, planned,
                                      c.problem.operations[o].name + " input " + std::to_string(i));
    }
  }
}

TEST(SceneDocument, TheGripperDrawnSitsOnThePlannedGrasp) {
  const ChairScene& c = chair();
  for (std::size_t o = 0; o < c.problem.operations.size(); ++o) {
    const auto& operation = c.problem.operations[o];
    for (std::size_t i = 0; i < operation.inputs.size(); ++i) {
      const auto& planned = c.plan.operations[o].inputs[i];
      const auto& assembly = c.problem.assembly(operation.inputs[i].assembly);
      const auto part = *c.problem.find_part(planned.part);
      const auto placement = std::find_if(assembly.parts.begin(), assembly.parts.end(),
                                          [&](const auto& p) { return p.part == part; });
      ASSERT_NE(placement, assembly.parts.end());
      const Pose X_WG_expected =
          operation.X_WO * operation.inputs[i].X_OI * placement->X_AP * planned.X_PG;
      const Pose drawn = pose_from_array(c.document["operations"][o]["inputs"][i]["robot"]["X_WG"]);
      EXPECT_LT(translation_gap(drawn, X_WG_expected), 1e-6) << operation.name;
      EXPECT_LT(rotation_gap(drawn, X_WG_expected), 1e-6) << operation.name;
    }
  }
}

TEST(SceneDocument, EachChairOperationHasItsRobotsAndParts) {
  const ChairScene& c = chair();
  // Robots: one per input. Parts: every part of every input (the chair grows 3, 5, 8).
  const std::map<std::string, std::pair<std::size_t, std::size_t>> assembly_counts = {
      {"attach_back", {3, 3}}, {"attach_seat", {3, 5}}, {"attach_side", {4, 8}}};
  const Json& operations = c.document.at("operations");
  ASSERT_EQ(operations.size(), 11u);
  for (const Json& operation : operations) {
    const std::string name = operation.at("name");
    const auto found = assembly_counts.find(name);
    const auto expected =
        found == assembly_counts.end() ? std::pair<std::size_t, std::size_t>{1, 1} : found->second;
    EXPECT_EQ(operation.at("kind"), found == assembly_counts.end() ? "pick" : "assembly") << name;
    EXPECT_EQ(operation.at("inputs").size(), expected.first) << name;
    EXPECT_EQ(operation.at("parts").size(), expected.second) << name;
    for (const Json& input : operation["inputs"]) EXPECT_TRUE(input.contains("robot")) << name;
  }
  EXPECT_EQ(c.document.at("sequential_pairs").size(), 10u);
  int regrasps = 0;
  for (const Json& pair : c.document["sequential_pairs"]) regrasps += pair.at("kind") == "regrasp";
  EXPECT_EQ(regrasps, c.plan.regrasps);
  EXPECT_EQ(c.document.at("plan").at("trace").size(), c.plan.trace.size());
}

TEST(SceneDocument, PartsAreDrawnWhereTheOperationHoldsThem) {
  const ChairScene& c = chair();
  for (std::size_t o = 0; o < c.problem.operations.size(); ++o) {
    const auto placed = scene::operation_parts(c.problem, OperationId(o));
    const Json& parts = c.document["operations"][o]["parts"];
    ASSERT_EQ(parts.size(), placed.size());
    for (std::size_t k = 0; k < placed.size(); ++k) {
      EXPECT_EQ(parts[k].at("part").get<int>(), placed[k].part.value());
      EXPECT_EQ(parts[k].at("input").get<int>(), placed[k].input.value());
      const auto& primitives = c.problem.part(placed[k].part).body.primitives();
      ASSERT_EQ(parts[k].at("primitives").size(), primitives.size());
      for (std::size_t p = 0; p < primitives.size(); ++p) {
        const Pose X_WS = placed[k].X_WP * primitives[p].X_FS;
        EXPECT_LT(translation_gap(pose_from_array(parts[k]["primitives"][p]), X_WS), 1e-12);
      }
    }
  }
}

void expect_refused(const scene::Problem& problem, const plan::PlanDocument& plan,
                    const std::string& words) {
  try {
    (void)scene_document(problem, {.plan = &plan});
    ADD_FAILURE() << "the plan was not refused; expected a message with '" << words << "'";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(SceneDocument, RefusesAPlanOfAnotherProblem) {
  const ChairScene& c = chair();
  TempFolder folder;
  const plan::PlanDocument small_pair_plan = plan_with_cli(kSmallPair, 0, folder);
  expect_refused(c.problem, small_pair_plan, "made for problem 'small_pair', not 'chair'");
  expect_refused(io::load_problem(kSmallPair), c.plan,
                 "made for problem 'chair', not 'small_pair'");
}

TEST(SceneDocument, RefusesAPlanOfAnEditedProblemFile) {
  const ChairScene& c = chair();
  TempFolder folder;
  const std::string edited = folder.file("chair.yaml");
  std::ofstream(edited) << slurp(kChair) << "# edited after planning\n";
  expect_refused(io::load_problem(edited), c.plan, "has changed since the plan was made");
}

TEST(SceneDocument, RefusesAPlanWhoseOperationsDoNotMatch) {
  const ChairScene& c = chair();
  plan::PlanDocument renamed = c.plan;
  renamed.problem_sha256.clear();
  renamed.operations[8].name = "attach_front";
  expect_refused(c.problem, renamed, "operation 9 is 'attach_back'");
  plan::PlanDocument wrong_part = c.plan;
  wrong_part.problem_sha256.clear();
  wrong_part.operations[8].inputs[0].part = "seat";
  expect_refused(c.problem, wrong_part, "part 'seat' is not in 'back'");
  plan::PlanDocument missing_pair = c.plan;
  missing_pair.problem_sha256.clear();
  missing_pair.pairs.pop_back();
  expect_refused(c.problem, missing_pair, "is missing");
}

// small_pair lifted onto a floor 0.25 m up: the same problem, so the floor shift must show.
scene::Problem raised_small_pair() {
  std::string text = slurp(kSmallPair);
  const std::vector<std::pair<std::string, std::string>> lifts = {
      {"[2.0, -2.0, 0.08]", "[2.0, -2.0, 0.33]"},
      {"[0.0, -2.0, 0.06]", "[0.0, -2.0, 0.31]"},
      {"[2.0, -2.0, 0.169]", "[2.0, -2.0, 0.419]"},
      {"[1.0, 0.0, 0.10]", "[1.0, 0.0, 0.35]"},
      {"robots: {model: youbot, count: 2}",
       "robots: {model: youbot, count: 2}\nfloor: {height: 0.25}"}};
  for (const auto& [from, to] : lifts) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return io::load_problem_from_string(text, kSmallPair);
}

TEST(SceneDocument, ProblemOnlyWithDomainsHasSizesAndGhostsOnTheRaisedFloor) {
  const scene::Problem problem = raised_small_pair();
  ASSERT_EQ(problem.floor_height, 0.25);
  const domain::Domains domains = domain::build_domains(problem, {});
  const Json document = scene_document(problem, {.domains = &domains}, {.ghosts_per_variable = 5});
  EXPECT_TRUE(document.at("plan").is_null());
  std::size_t ghosts = 0;
  for (std::size_t o = 0; o < problem.operations.size(); ++o) {
    for (std::size_t i = 0; i < problem.operations[o].inputs.size(); ++i) {
      const Json& input = document["operations"][o]["inputs"][i];
      EXPECT_FALSE(input.contains("robot"));
      const auto& variable = domains.variable(domains.of_operation[o][i]);
      EXPECT_EQ(input.at("variable").at("domain_size").get<std::size_t>(), variable.values.size());
      const Json& sample = input["variable"].at("ghosts");
      EXPECT_EQ(sample.size(), std::min<std::size_t>(5, variable.values.size()));
      for (const Json& ghost : sample) {
        const auto& value = variable.values.at(ghost.at("value").get<std::size_t>());
        expect_robot_is_collision_model(problem, document, ghost, value.q,
                                        variable.name + " ghost");
        ++ghosts;
      }
    }
  }
  EXPECT_GT(ghosts, 0u);
}

// A sphere is drawn as a sphere of its radius (the shelf's knob of frame_assembly.yaml).
TEST(SceneDocument, ASphereIsDrawnAsASphere) {
  const scene::Problem problem =
      io::load_problem(std::string(TENON_SOURCE_DIR) + "/tests/data/frame_assembly.yaml");
  const Json document = scene_document(problem, {});
  int spheres = 0;
  for (const Json& obstacle : document.at("obstacles")) {
    for (const Json& primitive : obstacle.at("primitives")) {
      if (primitive.at("name") != "knob") continue;
      expect_same_shape(document.at("shapes"), primitive.at("shape"), geometry::Sphere{0.02},
                        "knob");
      ++spheres;
    }
  }
  EXPECT_EQ(spheres, 1);
}

TEST(SceneDocument, PosesRoundTrip) {
  const Pose X = make_pose(Vec3(0.1, -2.5, 0.3), rot_rpy(0.3, -1.2, 2.9));
  const Pose back = pose_from_array(pose_array(X));
  EXPECT_LT(translation_gap(X, back), 1e-15);
  EXPECT_LT(rotation_gap(X, back), 1e-15);
}

TEST(Page, TheChairPageIsSelfContainedAndUnderThreeMegabytes) {
  const std::string page = page_html(chair().document);
  EXPECT_LT(page.size(), 3'000'000u);
  // The four scripts (scene, three.js, orbit controls, viewer) and nothing loaded from elsewhere.
  const std::regex external(R"(<(script|link|img|iframe)[^>]*(src|href)\s*=)", std::regex::icase);
  EXPECT_FALSE(std::regex_search(page, external));
  std::size_t scripts = 0;
  for (auto at = page.find("</script>"); at != std::string::npos;
       at = page.find("</script>", at + 1))
    ++scripts;
  EXPECT_EQ(scripts, 4u);
}

TEST(Page, NoNameInTheSceneCanCloseItsScriptElement) {
  Json scene = chair().document;
  scene["problem"]["name"] = "chair</script><script>alert(1)";
  const std::string page = page_html(scene);
  EXPECT_NE(page.find(R"(chair<\/script><script>alert(1))"), std::string::npos);
  EXPECT_NE(page.find("<title>tenon: chair&lt;/script&gt;&lt;script&gt;alert(1)</title>"),
            std::string::npos);
  std::size_t scripts = 0;
  for (auto at = page.find("</script>"); at != std::string::npos;
       at = page.find("</script>", at + 1))
    ++scripts;
  EXPECT_EQ(scripts, 4u);
}

}  // namespace
}  // namespace tenon::viewer
