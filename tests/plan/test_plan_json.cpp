// The plan file's JSON: what is written is read back unchanged, and every malformed entry is
// refused with the file and the JSON path at fault (docs/plan-format.md).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <string>

#include "cli/run_tenon.h"
#include "tenon/core/error.h"
#include "tenon/plan/plan_json.h"

namespace tenon::plan {
namespace {

using tenon::testing::TempFolder;

PlannedInput held(const std::string& assembly, const std::string& part, int grasp, double x) {
  PlannedInput input;
  input.assembly = assembly;
  input.q.base = {x, -0.25, 1.5};
  input.q.arm.size = 5;
  for (int j = 0; j < 5; ++j) input.q.arm[j] = 0.1 * (j + 1) + x;
  input.q.gripper_opening = 0.0123;
  input.part = part;
  input.grasp_index = GraspId(grasp);
  input.X_PG =
      make_pose(Vec3(0.01, -0.02, 0.3), Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())));
  return input;
}

// A plan of two operations and their pair, every field set away from its default.
PlanDocument sample_plan() {
  PlanDocument plan;
  plan.problem_file = "examples/pair.yaml";
  plan.problem_name = "pair";
  plan.problem_sha256 = std::string(64, 'a');
  plan.planner = "anytime";
  plan.seed = 18446744073709551615ull;
  plan.options = {{"local_search", "min-conflicts"}, {"time_limit", "30"}};
  plan.operations = {{"pick_leg", {held("leg", "leg", 3, 0.5)}},
                     {"attach", {held("leg", "leg", 3, 0.75), held("seat", "seat", 0, -1.0)}}};
  plan.pairs = {{"pick_leg", "attach", "leg", true, "leg"}, {"attach", "done", "chair", false, ""}};
  plan.regrasps = 1;
  plan.transfers = 1;
  plan.potential_transfers = 2;
  plan.optimal = true;
  plan.stopped_by = "completed";
  plan.trace = {{0.125, 2, 0}, {0.5, 1, 1}};
  plan.seconds = 0.75;
  return plan;
}

void expect_same_input(const PlannedInput& a, const PlannedInput& b) {
  EXPECT_EQ(a.assembly, b.assembly);
  EXPECT_EQ(a.part, b.part);
  EXPECT_EQ(a.grasp_index, b.grasp_index);
  EXPECT_EQ(a.q.base.x, b.q.base.x);
  EXPECT_EQ(a.q.base.y, b.q.base.y);
  EXPECT_EQ(a.q.base.yaw, b.q.base.yaw);
  ASSERT_EQ(a.q.arm.size, b.q.arm.size);
  for (int j = 0; j < a.q.arm.size; ++j) EXPECT_EQ(a.q.arm[j], b.q.arm[j]);
  EXPECT_EQ(a.q.gripper_opening, b.q.gripper_opening);
  EXPECT_LT(translation_distance(a.X_PG, b.X_PG), 1e-15);
  EXPECT_LT(rotation_distance(a.X_PG, b.X_PG), 1e-12);
}

TEST(PlanJson, WhatIsWrittenIsReadBack) {
  const PlanDocument plan = sample_plan();
  const PlanDocument read = parse_plan(to_json(plan), "plan.json");
  EXPECT_EQ(read.format_version, 1);
  EXPECT_EQ(read.problem_file, plan.problem_file);
  EXPECT_EQ(read.problem_name, plan.problem_name);
  EXPECT_EQ(read.problem_sha256, plan.problem_sha256);
  EXPECT_EQ(read.planner, plan.planner);
  EXPECT_EQ(read.seed, plan.seed);
  ASSERT_EQ(read.operations.size(), 2u);
  EXPECT_EQ(read.operations[1].name, "attach");
  ASSERT_EQ(read.operations[1].inputs.size(), 2u);
  expect_same_input(read.operations[0].inputs[0], plan.operations[0].inputs[0]);
  expect_same_input(read.operations[1].inputs[1], plan.operations[1].inputs[1]);
  ASSERT_EQ(read.pairs.size(), 2u);
  EXPECT_TRUE(read.pairs[0].transfer);
  EXPECT_EQ(read.pairs[0].via_input, "leg");
  EXPECT_FALSE(read.pairs[1].transfer);
  EXPECT_EQ(read.pairs[1].assembly, "chair");
  EXPECT_EQ(read.regrasps, 1);
  EXPECT_EQ(read.transfers, 1);
  EXPECT_EQ(read.potential_transfers, 2);
  EXPECT_TRUE(read.optimal);
  EXPECT_EQ(read.stopped_by, "completed");
  EXPECT_EQ(read.seconds, 0.75);
  ASSERT_EQ(read.trace.size(), 2u);
  EXPECT_EQ(read.trace[1].seconds, 0.5);
  EXPECT_EQ(read.trace[1].regrasps, 1);
  EXPECT_EQ(read.trace[1].transfers_imposed, 1);
}

TEST(PlanJson, RegraspCostAndLowerBoundAreReadBackAndOptional) {
  PlanDocument plan = sample_plan();
  EXPECT_FALSE(parse_plan(to_json(plan), "plan.json").regrasp_cost.has_value());
  EXPECT_FALSE(parse_plan(to_json(plan), "plan.json").lower_bound.has_value());
  plan.regrasp_cost = 2.5;
  plan.lower_bound = 1.25;
  const PlanDocument read = parse_plan(to_json(plan), "plan.json");
  EXPECT_EQ(read.regrasp_cost, 2.5);
  EXPECT_EQ(read.lower_bound, 1.25);
  const auto document = nlohmann::ordered_json::parse(to_json(plan));
  std::vector<std::string> keys;
  for (const auto& item : document.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"format", "version", "problem", "planner", "operations",
                                            "sequential_pairs", "regrasps", "regrasp_cost",
                                            "transfers", "potential_transfers", "optimal",
                                            "lower_bound", "stopped_by", "seconds", "trace"}));
  auto negative = nlohmann::json::parse(to_json(plan));
  negative["lower_bound"] = -1;
  EXPECT_THROW(parse_plan(negative.dump(), "bad.json"), InputError);
}

TEST(PlanJson, OptionsAreWrittenAsGiven) {
  const auto document = nlohmann::json::parse(to_json(sample_plan()));
  EXPECT_EQ(document["planner"]["options"]["local_search"], "min-conflicts");
  EXPECT_EQ(document["planner"]["options"]["time_limit"], "30");
}

TEST(PlanJson, WritingWhatWasReadGivesTheSameText) {
  PlanDocument plan = sample_plan();
  plan.options.clear();
  const std::string text = to_json(plan);
  EXPECT_EQ(to_json(parse_plan(text, "plan.json")), text);
  EXPECT_EQ(text.back(), '\n');
}

TEST(PlanJson, TheTopLevelFieldsComeInTheDocumentedOrder) {
  const auto document = nlohmann::ordered_json::parse(to_json(sample_plan()));
  std::vector<std::string> keys;
  for (const auto& item : document.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"format", "version", "problem", "planner", "operations",
                                            "sequential_pairs", "regrasps", "transfers",
                                            "potential_transfers", "optimal", "stopped_by",
                                            "seconds", "trace"}));
  EXPECT_EQ(document["format"], "tenon-plan");
  EXPECT_EQ(document["sequential_pairs"][1].count("via_input"), 0u);
}

// The message of the InputError that parsing `document` throws, or "" if it parses.
std::string refusal(const nlohmann::json& document) {
  try {
    parse_plan(document.dump(), "bad.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "bad.json");
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    return e.message();
  }
  return "";
}

nlohmann::json sample_json() {
  return nlohmann::json::parse(to_json(sample_plan()));
}

TEST(PlanJson, AMissingFieldIsNamedWithItsPath) {
  auto document = sample_json();
  document["operations"][1]["inputs"][0]["grasp"].erase("index");
  EXPECT_EQ(refusal(document), "$.operations[1].inputs[0].grasp: missing field 'index'");
}

TEST(PlanJson, AFieldOfTheWrongTypeIsNamedWithItsPath) {
  auto document = sample_json();
  document["operations"][0]["inputs"][0]["configuration"]["joints"][2] = "x";
  EXPECT_EQ(refusal(document),
            "$.operations[0].inputs[0].configuration.joints[2]: expected a number, found string");
  document = sample_json();
  document["trace"][0]["regrasps"] = 1.5;
  EXPECT_EQ(refusal(document), "$.trace[0].regrasps: expected an integer");
}

TEST(PlanJson, RefusesWhatIsNoPlanOfThisVersion) {
  EXPECT_NE(refusal(nlohmann::json{{"format", "something-else"}}).find("not a tenon plan file"),
            std::string::npos);
  auto document = sample_json();
  document["version"] = 2;
  EXPECT_NE(refusal(document).find("unsupported plan format version 2"), std::string::npos);
}

TEST(PlanJson, RefusesAnUnknownPairKindAndANonUnitQuaternion) {
  auto document = sample_json();
  document["sequential_pairs"][0]["kind"] = "handover";
  EXPECT_EQ(refusal(document),
            "$.sequential_pairs[0].kind: expected \"transfer\" or \"regrasp\", found \"handover\"");
  document = sample_json();
  document["operations"][0]["inputs"][0]["grasp"]["X_PG"]["quaternion"] = {1.0, 1.0, 0.0, 0.0};
  EXPECT_EQ(refusal(document),
            "$.operations[0].inputs[0].grasp.X_PG.quaternion: not a unit quaternion");
}

// The document's text with the string value "@" replaced by `raw`: JSON the library would not
// write.
std::string with_raw(const nlohmann::json& document, const std::string& raw) {
  std::string text = document.dump();
  const auto at = text.find("\"@\"");
  EXPECT_NE(at, std::string::npos);
  return text.replace(at, 3, raw);
}

std::string refusal_of_text(const std::string& text) {
  try {
    parse_plan(text, "bad.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    return e.message();
  }
  return "";
}

// get<int>() would wrap 2^32 + 3 to 3, a grasp that exists.
TEST(PlanJson, RefusesIntegersOutOfRangeInsteadOfWrappingThem) {
  auto document = sample_json();
  document["operations"][1]["inputs"][0]["grasp"]["index"] = 4294967299ll;
  EXPECT_EQ(refusal(document),
            "$.operations[1].inputs[0].grasp.index: expected an integer from 0 "
            "to 2147483647, found 4294967299");
  document = sample_json();
  document["regrasps"] = 4294967297ll;
  EXPECT_NE(refusal(document).find("$.regrasps: expected an integer from 0"), std::string::npos);
  document = sample_json();
  document["transfers"] = -1;
  EXPECT_NE(refusal(document).find("$.transfers: expected an integer from 0"), std::string::npos);
  document = sample_json();
  document["trace"][1]["transfers_imposed"] = 18446744073709551615ull;
  EXPECT_NE(refusal(document).find("$.trace[1].transfers_imposed: expected an integer"),
            std::string::npos);
  document = sample_json();
  document["planner"]["seed"] = -1;
  EXPECT_EQ(refusal(document), "$.planner.seed: expected an integer from 0 to 2^64 - 1");
}

TEST(PlanJson, ANumberBeyondADoubleIsInputNamingItsPath) {
  auto document = sample_json();
  document["operations"][0]["inputs"][0]["configuration"]["joints"][2] = "@";
  EXPECT_EQ(refusal_of_text(with_raw(document, "1e999")),
            "$.operations[0].inputs[0].configuration.joints[2]: number 1e999 is out of range of a "
            "double");
  document = sample_json();
  document["operations"][1]["inputs"][1]["configuration"]["gripper_opening"] = "@";
  EXPECT_EQ(
      refusal_of_text(with_raw(document, "-1e999")),
      "$.operations[1].inputs[1].configuration.gripper_opening: number -1e999 is out of range "
      "of a double");
  document = sample_json();
  document["trace"][0]["t"] = "@";
  EXPECT_EQ(refusal_of_text(with_raw(document, "1e400")),
            "$.trace[0].t: number 1e400 is out of range of a double");
}

TEST(PlanJson, RefusesFieldsTheFormatDoesNotDefine) {
  auto document = sample_json();
  document["operations"][0]["inputs"][0]["grasp"]["width"] = 0.02;
  EXPECT_EQ(refusal(document), "$.operations[0].inputs[0].grasp: unknown field 'width'");
  document = sample_json();
  document["regrasp"] = 0;
  EXPECT_EQ(refusal(document), "$: unknown field 'regrasp'");
  document = sample_json();
  document["operations"][0]["inputs"][0]["configuration"]["base"]["z"] = 0.0;
  EXPECT_EQ(refusal(document), "$.operations[0].inputs[0].configuration.base: unknown field 'z'");
  document = sample_json();
  document["sequential_pairs"][1]["via_input"] = "seat";
  EXPECT_EQ(refusal(document),
            "$.sequential_pairs[1].via_input: a regrasp keeps no grasp: via_input "
            "belongs to a transfer only");
  document = sample_json();
  document["stopped_by"] = "bored";
  EXPECT_EQ(refusal(document), "$.stopped_by: unknown reason \"bored\"");
}

// The JSON parser keeps the last of two equal keys; the reader must not let either pass.
TEST(PlanJson, RefusesAFieldGivenTwiceInOneObject) {
  auto document = sample_json();
  document["problem"]["@"] = 0;  // the key "@" becomes a second "name"
  std::string text = document.dump();
  text.replace(text.find("\"@\""), 3, "\"name\"");
  EXPECT_EQ(refusal_of_text(text), "$.problem.name: the field appears twice in one object");
}

TEST(PlanJson, RefusesDuplicatedOperationsInputsAndPairs) {
  auto document = sample_json();
  document["operations"][1]["name"] = "pick_leg";
  EXPECT_EQ(refusal(document),
            "$.operations[1].name: operation 'pick_leg' appears twice, first at "
            "$.operations[0].name");
  document = sample_json();
  document["operations"][1]["inputs"][1]["assembly"] = "leg";
  EXPECT_EQ(refusal(document),
            "$.operations[1].inputs[1].assembly: input 'leg' appears twice, first "
            "at $.operations[1].inputs[0].assembly");
  document = sample_json();
  document["sequential_pairs"].push_back(document["sequential_pairs"][0]);
  document["sequential_pairs"][2]["kind"] = "regrasp";
  document["sequential_pairs"][2].erase("via_input");
  EXPECT_EQ(refusal(document),
            "$.sequential_pairs[2]: the pair 'pick_leg' -> 'attach' appears twice, "
            "first at $.sequential_pairs[0]");
}

TEST(PlanJson, RefusesTextThatIsNotJson) {
  EXPECT_THROW(parse_plan("{\"format\": \"tenon-plan\",", "bad.json"), InputError);
}

TEST(PlanJson, RefusesANumberNoDoubleHolds) {
  std::string text = to_json(sample_plan());
  const std::size_t seconds = text.find("\"seconds\": ");
  ASSERT_NE(seconds, std::string::npos);
  text.insert(seconds + 11, "1e999, \"ignored\": ");
  try {
    (void)parse_plan(text, "bad.json");
    FAIL() << "expected an input error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(e.message().find("out of range"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("1e999"), std::string::npos) << e.message();
  }
}

TEST(PlanFile, ReadsAFileAndNamesAMissingOne) {
  TempFolder folder;
  const std::string path = folder.file("plan.json");
  std::ofstream(path) << to_json(sample_plan());
  EXPECT_EQ(read_plan_file(path).operations.size(), 2u);
  try {
    read_plan_file(folder.file("missing.json"));
    ADD_FAILURE() << "a missing plan file was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, folder.file("missing.json"));
  }
}

}  // namespace
}  // namespace tenon::plan
