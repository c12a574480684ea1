#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/robot/registry.h"
#include "tenon/robot/youbot.h"

namespace tenon::robot {
namespace {

// The InputError `make` throws, or a failure.
InputError make_error(const RobotRegistry& registry, const std::string& model,
                      const RobotModelOptions& options) {
  try {
    (void)registry.make(model, options, {"team.yaml", 2, 17});
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "made " << model << " without error";
  return InputError({}, "");
}

bool same_limits(const RobotModel& a, const RobotModel& b) {
  const auto x = a.joint_limits();
  const auto y = b.joint_limits();
  if (x.size() != y.size()) return false;
  for (std::size_t j = 0; j < x.size(); ++j) {
    if (x[j].lower != y[j].lower || x[j].upper != y[j].upper) return false;
  }
  return true;
}

TEST(RobotRegistry, DefaultRegistryShipsTheYouBot) {
  const RobotRegistry& registry = default_robot_registry();
  EXPECT_EQ(registry.names(), (std::vector<std::string>{"youbot", "urdf"}));
  EXPECT_EQ(&registry, &default_robot_registry());  // built once
  const RobotModelType* youbot = registry.find("youbot");
  ASSERT_NE(youbot, nullptr);
  EXPECT_EQ(youbot->option_names(),
            (std::vector<std::string>{"max_gripper_opening", "hardware_joint_limits",
                                      "collision_padding"}));
}

TEST(RobotRegistry, OptionsNotGivenTakeTheModelsDefaults) {
  const RobotModelPtr made = default_robot_registry().make("youbot", {});
  const RobotModelPtr direct = make_youbot();
  EXPECT_EQ(made->gripper().max_opening, direct->gripper().max_opening);
  EXPECT_TRUE(same_limits(*made, *direct));
}

TEST(RobotRegistry, GivenOptionsReachTheModel) {
  const RobotModelPtr made =
      default_robot_registry().make("youbot", {{.name = "max_gripper_opening", .value = 0.02},
                                               {.name = "hardware_joint_limits", .value = true}});
  EXPECT_EQ(made->gripper().max_opening, 0.02);
  EXPECT_TRUE(same_limits(*made, *make_youbot({.hardware_joint_limits = true})));
  EXPECT_FALSE(same_limits(*made, *make_youbot()));
}

TEST(RobotRegistry, UnknownModelListsTheKnownOnes) {
  const InputError error = make_error(default_robot_registry(), "pr2", {});
  EXPECT_EQ(error.message(), "unknown robot model 'pr2'; known models: youbot, urdf");
  EXPECT_EQ(error.where().line, 2);
}

TEST(RobotRegistry, UnknownOptionListsTheAllowedOnesAtTheOption) {
  const InputError error =
      make_error(default_robot_registry(), "youbot",
                 {{.name = "wrist_camera", .value = true, .where = {"team.yaml", 2, 40}}});
  EXPECT_EQ(error.message(),
            "unknown option 'wrist_camera' of robot model 'youbot'; allowed options: "
            "max_gripper_opening, hardware_joint_limits, collision_padding");
  EXPECT_EQ(error.where().column, 40);
}

TEST(RobotRegistry, OptionsAreCheckedAgainstTheirKindAndBound) {
  const RobotRegistry& registry = default_robot_registry();
  EXPECT_EQ(
      make_error(registry, "youbot", {{.name = "max_gripper_opening", .value = 0.0}}).message(),
      "max_gripper_opening (m) must be positive, got 0");
  EXPECT_EQ(
      make_error(registry, "youbot", {{.name = "collision_padding", .value = -0.5}}).message(),
      "collision_padding (m) must be zero or positive, got -0.5");
  EXPECT_EQ(
      make_error(registry, "youbot", {{.name = "hardware_joint_limits", .value = 1.0}}).message(),
      "expected true or false for hardware_joint_limits, got 1");
}

TEST(RobotRegistry, RefusesATypeTwiceAndDefaultsThatDoNotFit) {
  RobotRegistry registry;
  registry.add(youbot_model_type());
  EXPECT_THROW(registry.add(youbot_model_type()), Error);

  RobotModelType bad = youbot_model_type();
  bad.name = "youbot_bad_default";
  bad.options[0].default_value = -1.0;  // max_gripper_opening must be positive
  EXPECT_THROW(registry.add(bad), Error);

  RobotModelType no_factory = youbot_model_type();
  no_factory.name = "youbot_without_factory";
  no_factory.make = nullptr;
  EXPECT_THROW(registry.add(no_factory), Error);
  EXPECT_EQ(registry.names(), std::vector<std::string>{"youbot"});
}

TEST(RobotModelOptions, KeepTheOrderGivenAndReplaceInPlace) {
  RobotModelOptions options;
  options.set("collision_padding", 0.01);
  options.set("max_gripper_opening", 0.02);
  options.set("collision_padding", 0.03);
  ASSERT_EQ(options.given().size(), 2u);
  EXPECT_EQ(options.given()[0].name, "collision_padding");
  EXPECT_EQ(std::get<double>(options.given()[0].value), 0.03);
  EXPECT_EQ(options.find("max_gripper_opening")->name, "max_gripper_opening");
  EXPECT_EQ(options.find("hardware_joint_limits"), nullptr);
}

TEST(RobotOptionValues, AskingForAnUndeclaredOptionIsAFactoryBug) {
  const RobotOptionValues values("youbot", {{"collision_padding", 0.0}});
  EXPECT_EQ(values.number("collision_padding"), 0.0);
  EXPECT_THROW((void)values.number("wrist_camera"), Error);
  EXPECT_THROW((void)values.flag("collision_padding"), Error);
}

}  // namespace
}  // namespace tenon::robot
