#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/io/problem_writer.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/robot/registry.h"
#include "tenon/robot/youbot.h"
#include "tenon/scene/grasps.h"

namespace tenon::io {
namespace {

const std::string kData = std::string(TENON_SOURCE_DIR) + "/tests/data/";

bool near(const Pose& a, const Pose& b) {
  return a.isApprox(b, 1e-9);
}

class FrameAssembly : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    problem_ = new scene::Problem(load_problem(kData + "frame_assembly.yaml"));
  }
  static void TearDownTestSuite() { delete problem_; }
  static const scene::Problem& problem() { return *problem_; }
  static OperationId op(const std::string& name) { return problem().find_operation(name).value(); }
  static AssemblyId assembly(const std::string& name) {
    return problem().find_assembly(name).value();
  }

 private:
  static scene::Problem* problem_;
};
scene::Problem* FrameAssembly::problem_ = nullptr;

TEST_F(FrameAssembly, LoadsTheHeaderFields) {
  const scene::Problem& p = problem();
  EXPECT_EQ(p.name, "frame");
  EXPECT_EQ(p.source_file, kData + "frame_assembly.yaml");
  EXPECT_EQ(p.team.model_name, "youbot");
  EXPECT_EQ(p.team.count, 3);
  ASSERT_NE(p.team.model, nullptr);
  EXPECT_DOUBLE_EQ(p.team.model->gripper().max_opening, 0.023);
  EXPECT_DOUBLE_EQ(p.floor_height, 0.0);
  EXPECT_DOUBLE_EQ(p.discretization.base_distance_step, 0.02);
  EXPECT_NEAR(p.discretization.base_yaw_step, 10.0 * kPi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(p.discretization.grasp_step, 0.01);
}

TEST_F(FrameAssembly, CountsPartsAssembliesOperationsAndObstacles) {
  const scene::Problem& p = problem();
  ASSERT_EQ(p.parts.size(), 4u);
  EXPECT_EQ(p.assemblies.size(), 6u);  // one per part, one per assembly operation
  EXPECT_EQ(p.operations.size(), 4u);
  ASSERT_EQ(p.obstacles.size(), 1u);
  EXPECT_EQ(p.obstacles[0].name, "shelf");
  EXPECT_TRUE(near(p.obstacles[0].X_WB, make_pose(Vec3(1.0, 0, 0.3))));
  EXPECT_EQ(p.parts[1].shape.primitives.size(), 3u);
  EXPECT_EQ(p.parts[1].shape.primitives[2].name, "rail");
  for (std::size_t a = 0; a < 4; ++a) {
    EXPECT_EQ(p.assemblies[a].simple_part, PartId(a));
    EXPECT_EQ(p.assemblies[a].name, p.parts[a].name);
  }
  EXPECT_EQ(p.assembly(assembly("frame_done")).parts.size(), 4u);
  EXPECT_FALSE(p.assembly(assembly("frame_done")).simple_part.has_value());
}

TEST_F(FrameAssembly, OrdersOperationsSoInputsComeFirst) {
  const scene::Problem& p = problem();
  std::vector<std::string> names;
  for (const scene::Operation& o : p.operations) names.push_back(o.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"pick_panel", "pick_side", "attach_side", "insert_dowel"}));
  EXPECT_EQ(p.operation(op("attach_side")).where.line, 33);
}

TEST_F(FrameAssembly, PickOperationsHoldThePartsOwnAssembly) {
  const scene::Problem& p = problem();
  const scene::Operation& pick = p.operation(op("pick_side"));
  ASSERT_EQ(pick.inputs.size(), 1u);
  EXPECT_EQ(pick.inputs[0].assembly, assembly("side"));
  EXPECT_EQ(pick.output, assembly("side"));
  EXPECT_TRUE(near(pick.X_WO, make_pose(Vec3(1, 1, 0.2), rot_z(kPi / 2))));
  EXPECT_EQ(p.assembly(assembly("side")).producer, op("pick_side"));
  EXPECT_EQ(p.assembly(assembly("side")).consumer, op("attach_side"));
  EXPECT_FALSE(p.assembly(assembly("dowel")).producer.valid());
  EXPECT_EQ(p.assembly(assembly("dowel")).consumer, op("insert_dowel"));
  EXPECT_FALSE(p.assembly(assembly("frame_done")).consumer.valid());
}

TEST_F(FrameAssembly, FillsSequentialPairs) {
  const scene::Problem& p = problem();
  ASSERT_EQ(p.sequential_pairs.size(), 3u);
  const auto has_pair = [&](const std::string& producer, const std::string& consumer, int input) {
    for (const scene::SequentialPair& pair : p.sequential_pairs) {
      if (pair.producer == op(producer) && pair.consumer == op(consumer) &&
          pair.consumer_input == InputIndex(input)) {
        return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(has_pair("pick_panel", "attach_side", 0));
  EXPECT_TRUE(has_pair("pick_side", "attach_side", 1));
  EXPECT_TRUE(has_pair("attach_side", "insert_dowel", 0));
}

TEST_F(FrameAssembly, ComposesPosesThroughAssemblies) {
  const scene::Problem& p = problem();
  const Pose X_W_attach = make_pose(Vec3(0.5, 0.5, 0.3), rot_z(kPi / 2));
  EXPECT_TRUE(near(p.operation(op("attach_side")).X_WO, X_W_attach));

  const auto attach_parts = scene::operation_parts(p, op("attach_side"));
  ASSERT_EQ(attach_parts.size(), 2u);
  EXPECT_EQ(attach_parts[1].part, p.find_part("side").value());
  EXPECT_TRUE(near(attach_parts[1].X_WP, make_pose(Vec3(0.5 - 0.016, 0.5, 0.3), rot_z(kPi / 2))));

  const auto insert_parts = scene::operation_parts(p, op("insert_dowel"));
  ASSERT_EQ(insert_parts.size(), 4u);
  // The side keeps its pose in panel_side, which sits at the insert operation's origin.
  EXPECT_TRUE(near(insert_parts[1].X_WP, make_pose(Vec3(0.5, 0.516, 0.4))));
  // The dowel's cylinder is turned 90 degrees about y inside the part.
  EXPECT_TRUE(near(p.parts[2].shape.primitives[0].X_FS, make_pose(Vec3::Zero(), rot_y(kPi / 2))));
  EXPECT_EQ(insert_parts[2].input, InputIndex(1));
  EXPECT_TRUE(near(insert_parts[2].X_WP, make_pose(Vec3(0.5, 0.5, 0.55))));
}

TEST_F(FrameAssembly, GeneratesGraspsAndKeepsExplicitOnes) {
  const scene::Problem& p = problem();
  for (std::size_t part = 0; part < 3; ++part) {
    EXPECT_FALSE(p.parts[part].grasps.empty()) << p.parts[part].name;
    for (const scene::Grasp& grasp : p.parts[part].grasps) EXPECT_FALSE(grasp.explicit_grasp);
  }
  const scene::Part& block = p.parts[3];
  ASSERT_EQ(block.grasps.size(), 1u);
  EXPECT_TRUE(block.grasps[0].explicit_grasp);
  EXPECT_NEAR(block.grasps[0].width, 0.015, 1e-5);
  EXPECT_EQ(block.grasps[0].primitive, 0);
  EXPECT_TRUE(near(block.grasps[0].X_PG, make_pose(Vec3(0, 0, 0.02), rot_x(kPi))));
}

TEST_F(FrameAssembly, AssembledPartsBlockSomeOfEachOthersGrasps) {
  const scene::Problem& p = problem();
  const std::size_t alone = p.parts[0].grasps.size() + p.parts[1].grasps.size();
  const std::size_t together = scene::assembly_grasps(p, assembly("panel_side")).size();
  EXPECT_GT(together, 0u);
  EXPECT_LT(together, alone);
}

TEST(LoadProblem, GraspStepControlsTheGeneratedGrasps) {
  const auto text = [](const std::string& step) {
    return "tenon: 1\nrobots: {count: 1}\nfloor: {height: -1}\ndiscretization: {grasp_step: " +
           step +
           "}\nparts:\n  - {name: bar, shapes: [{box: [0.3, 0.02, 0.02]}]}\n"
           "operations:\n  - {name: pick_bar, pick: bar}\n";
  };
  const auto coarse = load_problem_from_string(text("0.02"), "coarse.yaml");
  const auto fine = load_problem_from_string(text("0.005"), "fine.yaml");
  EXPECT_LT(coarse.parts[0].grasps.size(), fine.parts[0].grasps.size());
  EXPECT_EQ(coarse.name, "coarse");  // the file stem when no name is given
}

TEST(LoadProblem, GraspFrictionIsReadAndDefaultsToTheDocumentedValue) {
  const auto text = [](const std::string& extra) {
    return "tenon: 1\nrobots: {count: 1}\n" + extra +
           "parts:\n  - {name: bar, shapes: [{box: [0.3, 0.02, 0.02]}]}\n"
           "operations:\n  - {name: pick_bar, pick: bar, pose: {xyz: [0, 0, 0.01]}}\n";
  };
  EXPECT_EQ(load_problem_from_string(text(""), "a.yaml").grasp_friction,
            scene::kDefaultGraspFriction);
  EXPECT_EQ(load_problem_from_string(text("grasp_generation: {friction: 0.3}\n"), "b.yaml")
                .grasp_friction,
            0.3);
}

TEST(LoadProblem, PartsDrawnFromOneMeshFileShareItsTriangles) {
  const scene::Problem p =
      load_problem(std::string(TENON_SOURCE_DIR) + "/examples/chair-mesh.yaml");
  using MeshPtr = std::shared_ptr<const geometry::TriangleMesh>;
  const auto mesh_of = [&](const std::string& part, std::size_t shape) {
    return std::get<MeshPtr>(p.part(*p.find_part(part)).shape.primitives.at(shape).shape);
  };
  EXPECT_EQ(mesh_of("rod_back", 0), mesh_of("rod_front_high", 0));
  EXPECT_EQ(mesh_of("side_a", 2), mesh_of("side_b", 2));
  EXPECT_NE(mesh_of("side_a", 0), mesh_of("side_a", 1));
  // Generated on the same triangles, the grasps of both side frames are the same.
  EXPECT_EQ(p.part(*p.find_part("side_a")).grasps.size(),
            p.part(*p.find_part("side_b")).grasps.size());
}

TEST(LoadProblem, QuaternionAndRpyGiveTheSamePose) {
  const auto load_pose = [](const std::string& pose) {
    const std::string text =
        "tenon: 1\nrobots: {count: 1}\nfloor: {height: -1}\nparts:\n  - {name: bar, shapes: [{box: "
        "[0.3, 0.02, "
        "0.02]}]}\noperations:\n  - {name: pick_bar, pick: bar, pose: " +
        pose + "}\n";
    return load_problem_from_string(text, "pose.yaml").operations[0].X_WO;
  };
  const double s = std::sqrt(0.5);
  const Pose from_quaternion = load_pose("{xyz: [1, 2, 3], quaternion: [" + std::to_string(s) +
                                         ", 0, 0, " + std::to_string(s) + "]}");
  const Pose from_degrees = load_pose("{xyz: [1, 2, 3], rpy_deg: [0, 0, 90]}");
  const Pose from_radians = load_pose("{xyz: [1, 2, 3], rpy: [0, 0, 1.5707963267948966]}");
  EXPECT_TRUE(from_quaternion.isApprox(from_degrees, 1e-6));
  EXPECT_TRUE(from_radians.isApprox(from_degrees, 1e-12));
  EXPECT_TRUE(load_pose("{}").isApprox(Pose::Identity(), 0.0));
}

// ---- Robot models come from a registry: a second model needs no change to the reader.

// The youBot on its driver's joint ranges, with only the padding left to choose.
robot::RobotRegistry registry_with_driver_youbot() {
  robot::RobotRegistry registry = robot::default_robot_registry();
  registry.add({.name = "youbot_driver",
                .description = "KUKA youBot limited to the encoder ranges of its driver",
                .options = {{.name = "collision_padding",
                             .kind = robot::OptionKind::kNumber,
                             .unit = "m",
                             .bound = robot::OptionBound::kNonNegative,
                             .default_value = 0.0,
                             .help = "Added to every collision box and cylinder."}},
                .make = [](const robot::RobotOptionValues& values) {
                  return robot::make_youbot(
                      {.hardware_joint_limits = true,
                       .collision_padding = values.number("collision_padding")});
                }});
  return registry;
}

std::string team_problem(const std::string& robots) {
  return "tenon: 1\nrobots: " + robots +
         "\nfloor: {height: -1}\nparts:\n  - {name: bar, shapes: [{box: [0.3, 0.02, 0.02]}]}\n"
         "operations:\n  - {name: pick_bar, pick: bar}\n";
}

TEST(RobotRegistryInProblems, ASecondModelLoadsThroughItsRegistry) {
  const robot::RobotRegistry registry = registry_with_driver_youbot();
  const scene::Problem problem = load_problem_from_string(
      team_problem("{model: youbot_driver, count: 2, collision_padding: 0.01}"), "driver.yaml",
      registry);
  EXPECT_EQ(problem.team.model_name, "youbot_driver");
  const auto limits = problem.team.model->joint_limits();
  const auto driver_model = robot::make_youbot({.hardware_joint_limits = true});
  const auto driver = driver_model->joint_limits();  // a view into the model, which must live
  ASSERT_EQ(limits.size(), driver.size());
  for (std::size_t j = 0; j < limits.size(); ++j) EXPECT_EQ(limits[j].lower, driver[j].lower);
  EXPECT_NE(limits[0].lower, robot::make_youbot()->joint_limits()[0].lower);
  // Written and read back through the same registry.
  const scene::Problem again = load_problem_from_string(to_yaml(problem), "again.yaml", registry);
  EXPECT_EQ(again.team.model_name, "youbot_driver");
  EXPECT_TRUE(again.team.options == problem.team.options);
}

TEST(RobotRegistryInProblems, TheModelDecidesWhichKeysRobotsMayHold) {
  const robot::RobotRegistry registry = registry_with_driver_youbot();
  try {
    (void)load_problem_from_string(
        team_problem("{model: youbot_driver, count: 2, max_gripper_opening: 0.02}"), "bad.yaml",
        registry);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 2);
    EXPECT_NE(std::string(e.what()).find("unknown key 'max_gripper_opening' in robots; allowed "
                                         "keys: model, count, collision_padding"),
              std::string::npos)
        << e.what();
  }
  try {
    (void)load_problem_from_string(team_problem("{model: youbot_driver, count: 2}"), "bad.yaml");
    FAIL() << "the default registry knows no youbot_driver";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("unknown robot model 'youbot_driver'; known models: youbot"),
        std::string::npos)
        << e.what();
  }
}

// ---- Bad input: one test per case. Each names the file, the line and the offending thing.

// A small valid problem, line by line; cases below change one line.
std::vector<std::string> base_lines() {
  return {
      "tenon: 1",                                                    // 1
      "robots: {model: youbot, count: 2}",                           // 2
      "parts:",                                                      // 3
      "  - {name: bar, shapes: [{box: [0.3, 0.02, 0.02]}]}",         // 4
      "  - {name: rod, shapes: [{box: [0.3, 0.02, 0.02]}]}",         // 5
      "operations:",                                                 // 6
      "  - {name: pick_bar, pick: bar, pose: {xyz: [0, 0, 0.01]}}",  // 7
      "  - name: join",                                              // 8
      "    output: frame",                                           // 9
      "    inputs:",                                                 // 10
      "      - {assembly: bar, pose: {xyz: [0, 0, 0.3]}}",           // 11
      "      - {assembly: rod, pose: {xyz: [0, 0.1, 0.3]}}",         // 12
  };
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

std::string with_line(int line, const std::string& replacement) {
  auto lines = base_lines();
  lines.at(static_cast<std::size_t>(line - 1)) = replacement;
  return join_lines(lines);
}

std::string with_appended(const std::vector<std::string>& extra) {
  auto lines = base_lines();
  lines.insert(lines.end(), extra.begin(), extra.end());
  return join_lines(lines);
}

void expect_input_error(const std::string& text, int line, const std::vector<std::string>& words) {
  try {
    (void)load_problem_from_string(text, "bad.yaml");
    ADD_FAILURE() << "loaded without error:\n" << text;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_EQ(e.where().file, "bad.yaml");
    EXPECT_EQ(e.where().line, line) << what;
    EXPECT_EQ(what.rfind("bad.yaml:" + std::to_string(line) + ":", 0), 0u) << what;
    for (const std::string& word : words) {
      EXPECT_NE(what.find(word), std::string::npos) << "'" << word << "' missing from: " << what;
    }
  }
}

TEST(BadProblem, BaseProblemLoads) {
  const scene::Problem p = load_problem_from_string(join_lines(base_lines()), "good.yaml");
  EXPECT_EQ(p.operations.size(), 2u);
  EXPECT_EQ(p.sequential_pairs.size(), 1u);
}

// The other bad problems of this kind are data files of the bad-input suite
// (tests/data/bad/cases.tsv), run through the `tenon` command.
TEST(BadProblem, NonPositiveGraspFriction) {
  for (const std::string value : {"0", "-0.5"}) {
    expect_input_error(with_line(1, "tenon: 1\ngrasp_generation: {friction: " + value + "}"), 2,
                       {"grasp friction", "above zero", "got " + value});
  }
  expect_input_error(with_line(1, "tenon: 1\ngrasp_generation: {friction: .inf}"), 2, {"friction"});
  expect_input_error(with_line(1, "tenon: 1\ngrasp_generation: {friction: high}"), 2, {"friction"});
  expect_input_error(with_line(1, "tenon: 1\ngrasp_generation: {mu: 0.5}"), 2,
                     {"grasp_generation", "friction"});
}

TEST(BadProblem, MissingProblemFile) {
  try {
    (void)load_problem(kData + "no_such_problem.yaml");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find("no_such_problem.yaml"), std::string::npos) << e.what();
  }
}

TEST(BadProblem, MeshFromAFileResolvesRelativeToIt) {
  // The same mesh reference loads from the data folder and fails from elsewhere.
  const std::string part =
      "  - {name: rod, shapes: [{mesh: {file: block_15mm.stl, scale: 0.001}}], grasps: [{pose: "
      "{xyz: [0, 0, 0.02], rpy_deg: [180, 0, 0]}}]}";
  const std::string text = with_line(5, part);
  EXPECT_NO_THROW((void)load_problem_from_string(text, kData + "inline.yaml"));
  // From elsewhere: tests/data/bad/mesh_file_relative_to_the_problem.yaml.
}

// ---- Work caps: a discretization that asks for too many candidates is refused at its field.

std::string chair_with_discretization(const std::string& discretization) {
  std::ifstream in(std::string(TENON_SOURCE_DIR) + "/examples/chair.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string chair = text.str();
  const std::string floor = "floor: {height: 0.0}\n";
  chair.replace(chair.find(floor), floor.size(),
                floor + "discretization: " + discretization + "\n");
  return chair;
}

int line_of(const std::string& text, const std::string& what) {
  const auto at = text.find(what);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

TEST(WorkCap, AbsurdStepsOnTheChairAreRefusedAtTheirField) {
  for (const std::string field :
       {"grasp_step: 1e-9", "base_yaw_step_deg: 1e-6", "base_distance_step: 1e-9"}) {
    const std::string text = chair_with_discretization("{" + field + "}");
    const std::string name = field.substr(0, field.find(':'));
    const std::string named = name == "base_yaw_step_deg" ? "base_yaw_step" : name;
    expect_input_error(text, line_of(text, "discretization: {"),
                       {"candidate base poses", "more than the cap of 1e+11", "coarsen " + named,
                        "max_candidates"});
  }
}

TEST(WorkCap, TheErrorPointsAtTheFieldsColumn) {
  const std::string text =
      chair_with_discretization("{base_distance_step: 0.04,\n  grasp_step: 1e-9}");
  expect_input_error(text, line_of(text, "  grasp_step: 1e-9"), {"coarsen grasp_step"});
}

TEST(WorkCap, MaxCandidatesLowersOrRaisesTheCap) {
  // The chair at its own steps asks for about 1.4e8 candidates (an upper estimate).
  EXPECT_NO_THROW((void)load_problem_from_string(chair_with_discretization("{}"), "chair.yaml"));
  const std::string low = chair_with_discretization("{max_candidates: 1e6}");
  expect_input_error(low, line_of(low, "discretization:"), {"more than the cap of 1e+06"});
  const std::string fine = chair_with_discretization("{base_yaw_step_deg: 0.5}");
  expect_input_error(fine, line_of(fine, "discretization:"), {"coarsen base_yaw_step"});
  EXPECT_NO_THROW((void)load_problem_from_string(
      chair_with_discretization("{base_yaw_step_deg: 0.5, max_candidates: 1e12}"), "chair.yaml"));
  expect_input_error(chair_with_discretization("{max_candidates: 0}"),
                     line_of(low, "discretization:"), {"max_candidates must be positive"});
}

// ---- The loader's own guards.

TEST(LoaderGuards, ANameThatIsNotUtf8IsRefusedAtItsLine) {
  expect_input_error(with_line(4, "  - {name: b\xe9r, shapes: [{box: [0.3, 0.02, 0.02]}]}"), 4,
                     {"part name is not valid UTF-8 text"});
  expect_input_error(
      with_line(4, "  - {name: bar\xed\xa0\x80, shapes: [{box: [0.3, 0.02, 0.02]}]}"), 4,
      {"not valid UTF-8"});  // an encoded surrogate
  // Well-formed UTF-8 is a name like any other.
  const std::string accented = "  - {name: b\xc3\xa9r, shapes: [{box: [0.3, 0.02, 0.02]}]}";
  auto lines = base_lines();
  lines[3] = accented;
  lines[6] = "  - {name: pick_bar, pick: b\xc3\xa9r, pose: {xyz: [0, 0, 0.01]}}";
  lines[10] = "      - {assembly: b\xc3\xa9r, pose: {xyz: [0, 0, 0.3]}}";
  EXPECT_NO_THROW((void)load_problem_from_string(join_lines(lines), "accented.yaml"));
}

TEST(LoaderGuards, ASecondDocumentIsRefusedNotIgnored) {
  expect_input_error(with_appended({"---", "tenon: 1"}), 13, {"more than one YAML document"});
  expect_input_error("---\n" + join_lines(base_lines()) + "---\n", 14,
                     {"more than one YAML document"});
  EXPECT_NO_THROW((void)load_problem_from_string("---\n" + join_lines(base_lines()), "one.yaml"));
}

TEST(LoaderGuards, DeepNestingGetsAClearMessage) {
  expect_input_error("tenon: 1\nname: " + std::string(5000, '[') + std::string(5000, ']') + "\n", 2,
                     {"levels deep, more than the parser accepts"});
}

TEST(LoaderGuards, AMeshPathThatIsNotARegularFileSaysSo) {
  for (const std::string& path : {std::string("/dev/null"), std::string("/dev/zero"), kData}) {
    expect_input_error(with_line(5, "  - {name: rod, shapes: [{mesh: {file: " + path + "}}]}"), 5,
                       {"is not a regular file"});
  }
  expect_input_error(with_line(5, "  - {name: rod, shapes: [{mesh: {file: no_such.stl}}]}"), 5,
                     {"not found"});
}

TEST(LoaderGuards, AFileAbove2MiBIsRefusedBeforeParsing) {
  // A 20 MiB list: the parser would spend 15 s and 3 GB on it.
  std::string huge = "tenon: 1\nname: [";
  while (huge.size() < (20u << 20)) huge += "0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, ";
  huge += "0]\n";
  try {
    (void)load_problem_from_string(huge, "huge.yaml");
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than 2 MiB"), std::string::npos) << e.what();
  }
  const std::string path =
      (std::filesystem::temp_directory_path() / "tenon-huge-problem.yaml").string();
  std::ofstream(path, std::ios::binary) << huge;
  EXPECT_THROW((void)load_problem(path), InputError);
  std::filesystem::remove(path);
  // A device that never ends is read only up to the limit.
  EXPECT_THROW((void)load_problem("/dev/zero"), InputError);
}

TEST(LoaderGuards, AListLongerThan100000EntriesIsRefused) {
  std::string parts = "parts: [";
  for (int i = 0; i < 100001; ++i) parts += "{}, ";  // 400 KB, under the size limit
  parts += "{}]";
  expect_input_error("tenon: 1\nrobots: {count: 2}\n" + parts + "\noperations: []\n", 3,
                     {"parts lists 100002 entries; at most 100000"});
}

}  // namespace
}  // namespace tenon::io
