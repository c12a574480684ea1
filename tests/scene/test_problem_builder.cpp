#include <gtest/gtest.h>

#include <limits>

#include <string>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/robot/registry.h"
#include "tenon/scene/grasps.h"
#include "tenon/scene/problem_builder.h"

namespace tenon::scene {
namespace {

geometry::CompositeShape bar_shape() {
  return {{{geometry::Box{Vec3(0.3, 0.02, 0.02)}, Pose::Identity(), ""}}};
}

RobotTeam youbots(int count) {
  return {.model = robot::default_robot_registry().make("youbot", {}),
          .model_name = "youbot",
          .count = count};
}

// Two bars joined with the rod `rod_y` beside the bar; nothing picked yet.
ProblemBuilder bars_joined(double rod_y) {
  ProblemBuilder builder("two_bars");
  builder.set_team(youbots(2));
  builder.add_part({.name = "bar", .shape = bar_shape()});
  builder.add_part({.name = "rod", .shape = bar_shape()});
  builder.add_assembly_operation(
      {.name = "join",
       .output = "frame",
       .inputs = {{.assembly = "bar"}, {.assembly = "rod", .X_OI = make_pose(Vec3(0, rod_y, 0))}},
       .X_WO = make_pose(Vec3(1, 0, 0.3))});
  return builder;
}

// Two bars picked, then joined; the join is added first, as a file may list it.
ProblemBuilder two_bars() {
  ProblemBuilder builder = bars_joined(0.1);
  builder.add_pick({.name = "pick_rod", .part = "rod", .X_WP = make_pose(Vec3(2, 0, 0.01))});
  builder.add_pick({.name = "pick_bar", .part = "bar", .X_WP = make_pose(Vec3(3, 0, 0.01))});
  return builder;
}

std::vector<std::string> operation_names(const Problem& problem) {
  std::vector<std::string> names;
  for (const Operation& op : problem.operations) names.push_back(op.name);
  return names;
}

TEST(ProblemBuilder, OrdersOperationsInputsFirstThenInTheOrderAdded) {
  const Problem problem = two_bars().build();
  EXPECT_EQ(operation_names(problem), (std::vector<std::string>{"pick_rod", "pick_bar", "join"}));
}

TEST(ProblemBuilder, LinksProducersConsumersAndSequentialPairs) {
  const Problem problem = two_bars().build();
  const AssemblyId bar = problem.find_assembly("bar").value();
  const AssemblyId frame = problem.find_assembly("frame").value();
  const OperationId join = problem.find_operation("join").value();
  EXPECT_EQ(problem.assembly(bar).producer, problem.find_operation("pick_bar").value());
  EXPECT_EQ(problem.assembly(bar).consumer, join);
  EXPECT_EQ(problem.assembly(frame).producer, join);
  EXPECT_FALSE(problem.assembly(frame).consumer.valid());
  ASSERT_EQ(problem.assembly(frame).parts.size(), 2u);
  EXPECT_TRUE(problem.assembly(frame).parts[1].X_AP.isApprox(make_pose(Vec3(0, 0.1, 0)), 0.0));
  ASSERT_EQ(problem.sequential_pairs.size(), 2u);
  EXPECT_EQ(problem.sequential_pairs[0].producer, problem.find_operation("pick_bar").value());
  EXPECT_EQ(problem.sequential_pairs[0].consumer, join);
  EXPECT_EQ(problem.sequential_pairs[0].consumer_input, InputIndex(0));
  EXPECT_EQ(problem.sequential_pairs[1].producer, problem.find_operation("pick_rod").value());
  EXPECT_EQ(problem.sequential_pairs[1].consumer_input, InputIndex(1));
}

TEST(ProblemBuilder, GeneratesGraspsAtTheGraspStepAndMeasuresExplicitOnes) {
  ProblemBuilder coarse = two_bars();
  coarse.set_discretization({.grasp_step = 0.04});
  const Problem fine = two_bars().build();
  EXPECT_LT(coarse.build().parts[0].grasps.size(), fine.parts[0].grasps.size());

  ProblemBuilder builder = two_bars();
  const Pose X_PG = make_pose(Vec3(0, 0, 0.0225), rot_x(kPi));  // from above, closing across y
  builder.add_part({.name = "block", .shape = bar_shape(), .grasps = {X_PG}});
  const Problem built = builder.build();
  const Part& block = built.parts.at(2);
  ASSERT_EQ(block.grasps.size(), 1u);
  EXPECT_TRUE(block.grasps[0].explicit_grasp);
  EXPECT_NEAR(block.grasps[0].width, 0.02, 1e-5);
  EXPECT_EQ(block.grasps[0].primitive, 0);
}

TEST(ProblemBuilder, BuildingTwiceGivesTheSameProblem) {
  const ProblemBuilder builder = two_bars();
  const Problem first = builder.build();
  const Problem second = builder.build();
  EXPECT_EQ(operation_names(first), operation_names(second));
  EXPECT_EQ(first.parts[1].grasps.size(), second.parts[1].grasps.size());
}

// The InputError build() throws, or a failure.
InputError build_error(const ProblemBuilder& builder) {
  try {
    (void)builder.build();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "built without error";
  return InputError({}, "");
}

void expect_words(const InputError& error, const std::vector<std::string>& words) {
  for (const std::string& word : words) {
    EXPECT_NE(error.message().find(word), std::string::npos)
        << "'" << word << "' missing from: " << error.message();
  }
}

TEST(ProblemBuilderErrors, InCodeTheyNameTheEntityWithoutALocation) {
  ProblemBuilder builder = two_bars();
  builder.add_pick({.name = "pick_seat", .part = "seat"});
  const InputError error = build_error(builder);
  expect_words(error, {"unknown part 'seat'", "operation 'pick_seat'", "bar, rod"});
  EXPECT_EQ(error.where().line, 0);
  EXPECT_TRUE(error.where().file.empty());
}

TEST(ProblemBuilderErrors, PointAtTheFieldGivenAndFallBackToTheEntity) {
  ProblemBuilder builder = two_bars();
  builder.add_pick({.name = "pick_seat",
                    .part = "seat",
                    .where = {"seat.yaml", 12, 5},
                    .part_where = {"seat.yaml", 12, 30}});
  EXPECT_EQ(build_error(builder).where().column, 30);

  ProblemBuilder without_field = two_bars();
  without_field.add_pick({.name = "pick_seat", .part = "seat", .where = {"seat.yaml", 12, 5}});
  const InputError error = build_error(without_field);
  EXPECT_EQ(error.where().line, 12);
  EXPECT_EQ(error.where().column, 5);
  EXPECT_EQ(std::string(error.what()).rfind("seat.yaml:12:5: unknown part 'seat'", 0), 0u)
      << error.what();
}

TEST(ProblemBuilderErrors, DuplicateNamesCiteTheFirstDefinitionWhenItHasALocation) {
  ProblemBuilder builder = two_bars();
  builder.add_assembly_operation({.name = "join_again",
                                  .output = "bar",
                                  .inputs = {{.assembly = "frame"}},
                                  .output_where = {"f.yaml", 20, 13}});
  const InputError error = build_error(builder);
  expect_words(error, {"duplicate assembly name 'bar'", "as part 'bar'"});
  EXPECT_EQ(error.message().find(" at "), std::string::npos) << error.message();
  EXPECT_EQ(error.where().line, 20);

  ProblemBuilder located("located");
  located.set_team(youbots(1));
  located.add_part({.name = "bar", .shape = bar_shape(), .name_where = {"f.yaml", 4, 11}});
  located.add_part({.name = "bar", .shape = bar_shape(), .name_where = {"f.yaml", 5, 11}});
  located.add_pick({.name = "pick_bar", .part = "bar"});
  expect_words(build_error(located),
               {"duplicate part name 'bar'", "already defined at f.yaml:4:11"});
}

TEST(ProblemBuilderErrors, AnAssemblyIsUsedOnceAndAPartPickedOnce) {
  ProblemBuilder used_twice = two_bars();
  used_twice.add_assembly_operation(
      {.name = "again", .output = "frame2", .inputs = {{.assembly = "rod"}}});
  expect_words(build_error(used_twice),
               {"'rod' is an input of operation 'again'", "already an input of operation 'join'"});

  ProblemBuilder picked_twice = two_bars();
  picked_twice.add_pick({.name = "pick_bar_again", .part = "bar"});
  expect_words(build_error(picked_twice), {"'bar' is picked twice", "'pick_bar'"});
}

TEST(ProblemBuilderErrors, EveryInputNeedsARobot) {
  ProblemBuilder builder = two_bars();
  builder.set_team(youbots(1));
  expect_words(build_error(builder), {"'join' has 2 inputs", "only 1 robots"});
}

TEST(ProblemBuilderErrors, CyclesAreNamed) {
  ProblemBuilder builder = two_bars();
  builder.add_assembly_operation({.name = "first", .output = "x", .inputs = {{.assembly = "y"}}});
  builder.add_assembly_operation({.name = "second", .output = "y", .inputs = {{.assembly = "x"}}});
  expect_words(build_error(builder),
               {"operations form a cycle", "'first' needs the output of 'second'",
                "which needs the output of 'first'"});
}

TEST(ProblemBuilderErrors, UnknownInputListsPartsAndOutputs) {
  ProblemBuilder builder = two_bars();
  builder.add_assembly_operation(
      {.name = "more", .output = "frame3", .inputs = {{.assembly = "seat"}}});
  expect_words(build_error(builder), {"unknown assembly 'seat' in input 1 of operation 'more'",
                                      "(bar, rod)", "(frame, frame3)"});
}

TEST(ProblemBuilderErrors, WhatAFileCannotSayIsCheckedToo) {
  ProblemBuilder no_team("no_team");
  no_team.add_part({.name = "bar", .shape = bar_shape()});
  no_team.add_pick({.name = "pick_bar", .part = "bar"});
  expect_words(build_error(no_team), {"problem 'no_team' has no robot model"});

  ProblemBuilder flat = two_bars();
  flat.add_part(
      {.name = "sheet", .shape = {{{geometry::Box{Vec3(0.1, 0.1, 0.0)}, Pose::Identity(), ""}}}});
  expect_words(build_error(flat), {"shape 1 of part 'sheet'", "positive size"});

  ProblemBuilder skewed = two_bars();
  Pose shear = Pose::Identity();
  shear.linear()(0, 1) = 0.5;
  skewed.add_part({.name = "plate", .shape = bar_shape()});
  skewed.add_pick({.name = "pick_skewed", .part = "plate", .X_WP = shear});
  expect_words(build_error(skewed), {"pose of operation 'pick_skewed'", "not a rigid transform"});

  ProblemBuilder no_inputs = two_bars();
  no_inputs.add_assembly_operation({.name = "empty", .output = "nothing"});
  expect_words(build_error(no_inputs),
               {"inputs of operation 'empty' must list at least one entry"});
}

TEST(ProblemBuilderErrors, GraspFrictionMustBeFiniteAndAboveZero) {
  for (const double friction : {0.0, -0.1, std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN()}) {
    ProblemBuilder builder = two_bars();
    builder.set_grasp_friction(friction, {"f.yaml", 3, 19});
    const InputError error = build_error(builder);
    expect_words(error, {"grasp friction must be a finite number above zero"});
    EXPECT_EQ(error.where().line, 3);
  }
  ProblemBuilder builder = two_bars();
  builder.set_grasp_friction(0.2);
  EXPECT_EQ(builder.build().grasp_friction, 0.2);
}

TEST(ProblemBuilderErrors, PartWithoutGrasps) {
  ProblemBuilder builder = two_bars();
  builder.add_part({.name = "cube",
                    .shape = {{{geometry::Box{Vec3(0.1, 0.1, 0.1)}, Pose::Identity(), ""}}},
                    .where = {"f.yaml", 7, 5}});
  const InputError error = build_error(builder);
  expect_words(error, {"part 'cube' has no grasps"});
  EXPECT_EQ(error.where().line, 7);
}

// The scene check: bodies of one operation may touch, not interpenetrate by more than 1 mm.
ProblemBuilder two_bars_with_bar_picked_at(double z) {
  ProblemBuilder builder("two_bars");
  builder.set_team(youbots(2));
  builder.add_part({.name = "bar", .shape = bar_shape()});
  builder.add_part({.name = "rod", .shape = bar_shape()});
  builder.add_pick({.name = "pick_bar",
                    .part = "bar",
                    .X_WP = make_pose(Vec3(3, 0, z)),
                    .where = {"bars.yaml", 9, 5}});
  return builder;
}

TEST(SceneCheck, ContactAndShallowOverlapAreAllowed) {
  EXPECT_NO_THROW((void)two_bars_with_bar_picked_at(0.01).build());    // on the floor
  EXPECT_NO_THROW((void)two_bars_with_bar_picked_at(0.0095).build());  // 0.5 mm into it
}

TEST(SceneCheck, APartBelowTheFloorIsRefusedAtItsOperation) {
  const InputError error = build_error(two_bars_with_bar_picked_at(0.008));
  expect_words(error, {"operation 'pick_bar'", "part 'bar'", "the floor", "by about 2 mm", "1 mm"});
  EXPECT_EQ(error.where().line, 9);
}

TEST(SceneCheck, APartInsideTheStandItIsPickedFromIsRefused) {
  ProblemBuilder builder = two_bars_with_bar_picked_at(0.17);
  builder.add_obstacle({.name = "stand",
                        .shape = {{{geometry::Box{Vec3(0.1, 0.1, 0.16)}, Pose::Identity(), ""}}},
                        .X_WB = make_pose(Vec3(3, 0, 0.08))});
  EXPECT_NO_THROW((void)builder.build());  // on top of it
  ProblemBuilder inside = two_bars_with_bar_picked_at(0.10);
  inside.add_obstacle({.name = "stand",
                       .shape = {{{geometry::Box{Vec3(0.1, 0.1, 0.16)}, Pose::Identity(), ""}}},
                       .X_WB = make_pose(Vec3(3, 0, 0.08))});
  expect_words(build_error(inside), {"operation 'pick_bar'", "part 'bar'", "obstacle 'stand'"});
}

TEST(SceneCheck, InputsThatInterpenetrateAreRefused) {
  ProblemBuilder builder = bars_joined(0.01);
  expect_words(build_error(builder),
               {"operation 'join'", "part 'bar' penetrates part 'rod'", "by about 10 mm"});
}

TEST(SceneCheck, AnObstacleThroughAnAssemblyIsRefused) {
  ProblemBuilder builder = two_bars();
  builder.add_obstacle({.name = "post",
                        .shape = {{{geometry::Box{Vec3(0.05, 0.05, 1.0)}, Pose::Identity(), ""}}},
                        .X_WB = make_pose(Vec3(1, 0.1, 0.5))});
  expect_words(build_error(builder), {"operation 'join'", "part 'rod'", "obstacle 'post'"});
}

}  // namespace
}  // namespace tenon::scene
