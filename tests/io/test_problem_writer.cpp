#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/same_problem.h"
#include "tenon/core/error.h"
#include "tenon/geometry/mesh.h"
#include "tenon/io/problem_text.h"
#include "tenon/io/problem_writer.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/robot/registry.h"
#include "tenon/scene/problem_builder.h"

namespace tenon::io {
namespace {

using tenon::testing::expect_same_problem;

const std::string kData = std::string(TENON_SOURCE_DIR) + "/tests/data/";

std::size_t count(const std::string& text, const std::string& word) {
  std::size_t found = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    ++found;
  }
  return found;
}

// Written and read back next to `folder`, so that relative mesh paths still resolve.
scene::Problem round_trip(const scene::Problem& problem, const std::string& folder) {
  return load_problem_from_string(to_yaml(problem), folder + "written.yaml");
}

TEST(ProblemWriter, FrameAssemblyReadsBackEqual) {
  const scene::Problem loaded = load_problem(kData + "frame_assembly.yaml");
  expect_same_problem(loaded, round_trip(loaded, kData));
}

TEST(ProblemWriter, ChairReadsBackEqual) {
  const std::string examples = std::string(TENON_SOURCE_DIR) + "/examples/";
  const scene::Problem loaded = load_problem(examples + "chair.yaml");
  expect_same_problem(loaded, round_trip(loaded, examples));
}

TEST(ProblemWriter, MeshChairReadsBackEqual) {
  const std::string examples = std::string(TENON_SOURCE_DIR) + "/examples/";
  const scene::Problem loaded = load_problem(examples + "chair-mesh.yaml");
  const std::string text = to_yaml(loaded);
  EXPECT_NE(text.find("{mesh: {file: meshes/rod.stl, scale: 0.001}"), std::string::npos) << text;
  expect_same_problem(loaded, round_trip(loaded, examples));
}

TEST(ProblemWriter, GraspFrictionIsWrittenWhenNotTheDefault) {
  scene::Problem problem = load_problem(kData + "frame_assembly.yaml");
  EXPECT_EQ(to_yaml(problem).find("grasp_generation"), std::string::npos);
  const std::string yaml = to_yaml(problem);
  const std::string with_friction = "grasp_generation: {friction: 0.35}\n" + yaml;
  const scene::Problem read = load_problem_from_string(with_friction, kData + "written.yaml");
  EXPECT_EQ(read.grasp_friction, 0.35);
  EXPECT_NE(to_yaml(read).find("grasp_generation: {friction: 0.35}"), std::string::npos);
  expect_same_problem(read, round_trip(read, kData));
}

TEST(ProblemWriter, RegraspCostsReadBackEqualAndOnlyWhereGiven) {
  const scene::Problem loaded = load_problem(kData + "small_tight_weighted.yaml");
  const std::string text = to_yaml(loaded);
  EXPECT_EQ(count(text, "regrasp_cost: "), 3u);
  EXPECT_NE(text.find("regrasp_cost: 0.75"), std::string::npos);
  const scene::Problem back = round_trip(loaded, kData);
  expect_same_problem(loaded, back);
  ASSERT_EQ(back.sequential_pairs.size(), 3u);
  EXPECT_EQ(back.sequential_pairs[1].regrasp_cost, 0.75);
  EXPECT_EQ(count(to_yaml(load_problem(kData + "small_tight.yaml")), "regrasp_cost"), 0u);
}

// A cost that is negative, not finite, or on an input no operation produces is refused at its
// line, naming the input and the operation.
TEST(ProblemReader, RefusesBadRegraspCosts) {
  const std::string chain = kData + "small_chain_weighted.yaml";
  std::ifstream in(chain);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string good = buffer.str();
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  const auto message = [&](const std::string& text) -> std::string {
    try {
      (void)load_problem_from_string(text, kData + "bad.yaml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_NE(message(with("regrasp_cost: 4", "regrasp_cost: -1")).find("zero or more"),
            std::string::npos);
  EXPECT_NE(message(with("regrasp_cost: 4", "regrasp_cost: .inf")).find("regrasp_cost"),
            std::string::npos);
  const std::string unproduced =
      message(with("{assembly: rod_b, pose: {xyz: [0, 0, 0.26]}}",
                   "{assembly: rod_b, pose: {xyz: [0, 0, 0.26]}, regrasp_cost: 2}"));
  EXPECT_NE(unproduced.find("no operation produces 'rod_b'"), std::string::npos) << unproduced;
  EXPECT_NE(unproduced.find("bad.yaml:"), std::string::npos) << unproduced;
}

TEST(ProblemWriter, WritingWhatWasWrittenGivesTheSameText) {
  const scene::Problem loaded = load_problem(kData + "frame_assembly.yaml");
  const std::string once = to_yaml(loaded);
  EXPECT_EQ(to_yaml(load_problem_from_string(once, kData + "written.yaml")), once);
}

TEST(ProblemWriter, WritesExplicitGraspsMeshFilesAndTheOptionsAsGiven) {
  const std::string text = to_yaml(load_problem(kData + "frame_assembly.yaml"));
  // Only the block has explicit grasps; the other parts' generated grasps are not written.
  EXPECT_EQ(count(text, "grasps:"), 1u) << text;
  EXPECT_NE(text.find("{mesh: {file: block_15mm.stl, scale: 0.001}}"), std::string::npos) << text;
  EXPECT_NE(text.find("quaternion: [0, 1, 0, 0]"), std::string::npos) << text;
  EXPECT_NE(text.find("robots: {model: youbot, count: 3, max_gripper_opening: 0.023, "
                      "hardware_joint_limits: false}"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("base_yaw_step_deg: 10"), std::string::npos) << text;
  // In the problem's order, inputs first, although the file lists attach_side first.
  EXPECT_LT(text.find("name: pick_side"), text.find("name: attach_side")) << text;
}

TEST(ProblemWriter, HeaderBecomesCommentLines) {
  const scene::Problem loaded = load_problem(kData + "frame_assembly.yaml");
  const std::string text = to_yaml(loaded, {.header = "A frame.\n\nWritten by a test.\n"});
  EXPECT_EQ(text.rfind("# A frame.\n#\n# Written by a test.\ntenon: 1\n", 0), 0u) << text;
}

// A problem made in code with names a YAML reader could misread, rotations of every kind and
// settings off their defaults.
scene::Problem awkward_problem() {
  scene::ProblemBuilder builder("two words: yes");
  builder.set_team({.model = robot::default_robot_registry().make(
                        "youbot", {{.name = "collision_padding", .value = 0.001},
                                   {.name = "hardware_joint_limits", .value = true}}),
                    .model_name = "youbot",
                    .count = 2,
                    .options = {{.name = "collision_padding", .value = 0.001},
                                {.name = "hardware_joint_limits", .value = true}}});
  builder.set_floor_height(-0.125);
  builder.set_discretization({.base_distance_step = 0.05,
                              .base_yaw_step = 0.3,
                              .grasp_step = 0.015,
                              .max_candidates = 5e10});
  const geometry::Primitive bar{geometry::Box{Vec3(0.3, 0.02, 0.02)},
                                make_pose(Vec3(0.1, 0, 0), rot_z(1.0 / 3.0)), "bar: long"};
  const geometry::Primitive post{geometry::Cylinder{.radius = 0.008, .length = 0.2},
                                 make_pose(Vec3(0, 0, 0.1), rot_rpy(0.1, 0.2, 0.3)), ""};
  builder.add_part({.name = "true", .shape = {{bar, post}}});
  builder.add_part({.name = "1e3", .shape = {{bar}}});
  builder.add_obstacle({.name = "wall \"west\"",
                        .shape = {{{geometry::Box{Vec3(0.1, 1, 1)}, Pose::Identity(), ""},
                                   {geometry::Box{Vec3(1, 0.1, 1)},
                                    make_pose(Vec3(0.5, 0, 0), rot_x(kPi / 7)), "side"},
                                   {geometry::Sphere{0.05}, make_pose(Vec3(0, 0.6, 0)), "knob"}}},
                        .X_WB = make_pose(Vec3(2, -0.0, 0.5), rot_y(-0.7))});
  builder.add_assembly_operation(
      {.name = "join",
       .output = "null",
       .inputs = {{.assembly = "true"}, {.assembly = "1e3", .X_OI = make_pose(Vec3(0, 0.3, 0))}},
       .X_WO = make_pose(Vec3(1, 1, 0.4), Quat(0.5, 0.5, -0.5, 0.5))});
  builder.add_pick(
      {.name = "pick", .part = "1e3", .X_WP = make_pose(Vec3(1, 2, 0.01), rot_z(2.5))});
  return builder.build();
}

TEST(ProblemWriter, ProblemMadeInCodeReadsBackEqual) {
  const scene::Problem built = awkward_problem();
  expect_same_problem(built, round_trip(built, kData));
  const std::string text = to_yaml(built);
  EXPECT_NE(text.find("name: \"two words: yes\""), std::string::npos) << text;
  EXPECT_NE(text.find("base_yaw_step: 0.3"), std::string::npos) << text;  // no exact degrees
  EXPECT_NE(text.find("{name: knob, sphere: {radius: 0.05}"), std::string::npos) << text;
}

// The fixed arms' mounts, a list of [x, y, yaw_deg] rows, are written as a list and read back
// equal; the older text form of the same mounts gives the same arms.
TEST(ProblemWriter, MountsListReadsBackEqualAndTheTextFormStillReads) {
  const std::string examples = std::string(TENON_SOURCE_DIR) + "/examples/";
  const scene::Problem loaded = load_problem(examples + "cell-arms.yaml");
  const robot::RobotOption* mounts = loaded.team.options.find("mounts");
  ASSERT_NE(mounts, nullptr);
  const auto& rows = std::get<robot::OptionRows>(mounts->value);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1], (std::vector<double>{0.55, -0.35, 147.5}));
  EXPECT_EQ(mounts->where.line, 24);  // the line of the list
  const std::string written = to_yaml(loaded);
  EXPECT_NE(written.find("mounts: [[-0.55, -0.35, 32.5], [0.55, -0.35, 147.5], [0.55, 0.35, "
                         "-147.5], [-0.55, 0.35, -32.5]]"),
            std::string::npos)
      << written;
  const scene::Problem again = round_trip(loaded, examples);
  expect_same_problem(loaded, again);
  EXPECT_EQ(again.team.options, loaded.team.options);

  std::ifstream in(examples + "cell-arms.yaml");
  std::ostringstream file;
  file << in.rdbuf();
  std::string text = file.str();
  const std::size_t from = text.find("  mounts:");
  const std::size_t to = text.find("  grasp_z:");
  ASSERT_TRUE(from != std::string::npos && to != std::string::npos && from < to);
  for (const std::string& form :
       {std::string("  mounts: \"-0.55 -0.35 32.5; 0.55 -0.35 147.5; 0.55 0.35 -147.5; "
                    "-0.55 0.35 -32.5\"\n"),
        std::string("  mounts:\n    - {x: -0.55, y: -0.35, yaw_deg: 32.5}\n"
                    "    - {yaw_deg: 147.5, x: 0.55, y: -0.35}\n    - [0.55, 0.35, -147.5]\n"
                    "    - {x: -0.55, y: 0.35, yaw_deg: -32.5}\n")}) {
    std::string other = text;
    other.replace(from, to - from, form);
    const scene::Problem read = load_problem_from_string(other, examples + "other.yaml");
    EXPECT_EQ(std::get<robot::OptionRows>(read.team.options.find("mounts")->value), rows) << form;
    const auto a = read.team.model->fixed_mounts(), b = loaded.team.model->fixed_mounts();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].x, b[i].x);
      EXPECT_EQ(a[i].y, b[i].y);
      EXPECT_EQ(a[i].yaw, b[i].yaw);
    }
  }
}

// A problem whose one obstacle has a box at each rotation.
scene::Problem boxes_at(const std::vector<Mat3>& rotations) {
  scene::ObstacleSpec boxes{.name = "boxes"};
  for (const Mat3& R : rotations) {
    boxes.shape.primitives.push_back(
        {geometry::Box{Vec3(0.1, 0.1, 0.1)}, make_pose(Vec3(1, 2, 3), R), ""});
  }
  scene::ProblemBuilder builder("rotations");
  builder.set_team({.model = robot::default_robot_registry().make("youbot", {}),
                    .model_name = "youbot",
                    .count = 1});
  builder.add_part(
      {.name = "bar", .shape = {{{geometry::Box{Vec3(0.3, 0.02, 0.02)}, Pose::Identity(), ""}}}});
  builder.add_pick({.name = "pick_bar", .part = "bar", .X_WP = make_pose(Vec3(0, 0, 0.01))});
  builder.add_obstacle(std::move(boxes));
  return builder.build();
}

// Rotations as a reader makes them from rpy_deg text (any angles, a few decimals), from rpy text
// and about one axis: each is written so that it reads back bit for bit.
TEST(ProblemWriter, RotationsFromDegreesRadiansAndOneAxisAreWrittenExactly) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_int_distribution<int> centidegrees(-36000, 36000);
  std::vector<Mat3> rotations;
  for (int i = 0; i < 150; ++i) {
    const Vec3 whole(centidegrees(random) / 100, centidegrees(random) / 100,
                     centidegrees(random) / 100);
    rotations.push_back(problem_text::rotation_from_rpy_deg(whole));
    const Vec3 fine(centidegrees(random) / 100.0, centidegrees(random) / 100.0,
                    centidegrees(random) / 100.0);
    rotations.push_back(problem_text::rotation_from_rpy_deg(fine));
    rotations.push_back(problem_text::rotation_from_rpy_deg(Vec3(whole.x(), 90, whole.z())));
    rotations.push_back(rot_rpy(angle(random), angle(random) / 2, angle(random)));
    rotations.push_back(rot_x(angle(random)));
    rotations.push_back(rot_y(angle(random)));
    rotations.push_back(rot_z(angle(random)));
  }
  const scene::Problem built = boxes_at(rotations);
  expect_same_problem(built, round_trip(built, kData));
}

// Any other rotation (a random quaternion, a product in code) reads back within 1e-15.
TEST(ProblemWriter, AnyRotationReadsBackWithinRounding) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Mat3> rotations;
  for (int i = 0; i < 300; ++i) {
    rotations.push_back(Quat(unit(random), unit(random), unit(random), unit(random))
                            .normalized()
                            .toRotationMatrix());
    rotations.push_back(rot_x(3 * unit(random)) * rot_z(3 * unit(random)) *
                        rot_y(3 * unit(random)));
  }
  const scene::Problem built = boxes_at(rotations);
  const scene::Problem read = round_trip(built, kData);
  const auto& written = built.obstacles[0].body.primitives();
  const auto& back = read.obstacles[0].body.primitives();
  ASSERT_EQ(written.size(), back.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < written.size(); ++i) {
    worst =
        std::max(worst, (written[i].X_FS.matrix() - back[i].X_FS.matrix()).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-15);
}

TEST(ProblemWriter, MeshWithoutAFileIsRefused) {
  const scene::Problem frame = load_problem(kData + "frame_assembly.yaml");
  scene::ProblemBuilder builder("mesh");
  builder.set_team(frame.team);
  const scene::Part& block = frame.parts.at(3);
  builder.add_part({.name = "block", .shape = block.shape, .grasps = {block.grasps[0].X_PG}});
  builder.add_pick({.name = "pick_block", .part = "block", .X_WP = make_pose(Vec3(0, 0, 0.5))});
  const scene::Problem problem = builder.build();
  try {
    (void)to_yaml(problem);
    FAIL() << "wrote a mesh without a file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("shape 1 of part 'block'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tenon::io
