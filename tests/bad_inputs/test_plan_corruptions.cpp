// Plan corruptions generated from a fresh valid plan: every field of the plan file, mutated in
// type, range and meaning, must be refused by `tenon validate` as tests/data/bad/plan_fields.tsv
// says. The table has a row for every field a plan holds, so a field added to the format without
// a row fails here until someone decides what a corruption of it must do.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/run_tenon.h"

namespace {

using nlohmann::json;
using tenon::testing::run_tenon;
using tenon::testing::slurp;
using tenon::testing::TempFolder;

const std::string kProblem = std::string(TENON_SOURCE_DIR) + "/tests/data/small_pair.yaml";
const std::string kTable = std::string(TENON_SOURCE_DIR) + "/tests/data/bad/plan_fields.tsv";

// One row of the table: what a field may be missing, and what its range and meaning corruptions
// must give.
struct FieldRule {
  std::string presence;  // required, optional, or map (an object of free keys)
  std::string range;     // a JSON value out of the field's range, or "-"
  int range_exit = 2;
  std::string meaning;  // add:X, set:JSON, reverse (a list), swap (first with last), or "-"
  int meaning_exit = 4;
  std::string meaning_fragment;  // expected in the output, or "-"
};

std::map<std::string, FieldRule> read_table() {
  std::ifstream in(kTable);
  std::map<std::string, FieldRule> rules;
  std::string row;
  while (std::getline(in, row)) {
    if (row.empty() || row[0] == '#') continue;
    std::istringstream fields(row);
    std::string path, range_exit, meaning_exit;
    FieldRule rule;
    std::getline(fields, path, '\t');
    std::getline(fields, rule.presence, '\t');
    std::getline(fields, rule.range, '\t');
    std::getline(fields, range_exit, '\t');
    std::getline(fields, rule.meaning, '\t');
    std::getline(fields, meaning_exit, '\t');
    std::getline(fields, rule.meaning_fragment);
    rule.range_exit = range_exit == "-" ? 0 : std::stoi(range_exit);
    rule.meaning_exit = meaning_exit == "-" ? 0 : std::stoi(meaning_exit);
    rules.emplace(path, rule);
  }
  return rules;
}

// "operations[].inputs[].grasp.index" for /operations/2/inputs/0/grasp/index.
std::string field_name(const json::json_pointer& at) {
  std::string name;
  std::istringstream tokens(at.empty() ? "" : at.to_string().substr(1));
  std::string token;
  while (std::getline(tokens, token, '/')) {
    const bool index = !token.empty() && token.find_first_not_of("0123456789") == std::string::npos;
    if (index) {
      name += "[]";
    } else {
      name += (name.empty() ? "" : ".") + token;
    }
  }
  return name;
}

// "$.operations[2].inputs[0].grasp.index": the path the plan reader names in its messages.
std::string reader_path(const json::json_pointer& at) {
  std::string path = "$";
  std::istringstream tokens(at.empty() ? "" : at.to_string().substr(1));
  std::string token;
  while (std::getline(tokens, token, '/')) {
    const bool index = !token.empty() && token.find_first_not_of("0123456789") == std::string::npos;
    path += index ? "[" + token + "]" : "." + token;
  }
  return path;
}

// Every value of the document below the root, in document order.
void collect(const json& value, const json::json_pointer& at,
             std::vector<json::json_pointer>& all) {
  if (!at.empty()) all.push_back(at);
  if (value.is_object()) {
    for (const auto& [key, member] : value.items()) collect(member, at / key, all);
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) collect(value[i], at / i, all);
  }
}

// Values of every JSON type but the given value's own (an integer and a float count as one
// type: mixing them is a range question).
std::vector<json> other_types(const json& value) {
  std::vector<json> others;
  for (const json& candidate :
       {json(nullptr), json(true), json(7), json("text"), json::array(), json::object()}) {
    const bool same =
        candidate.type() == value.type() || (candidate.is_number() && value.is_number());
    if (!same) others.push_back(candidate);
  }
  return others;
}

class PlanCorruptions : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new TempFolder();
    const std::string fresh = folder_->file("fresh.json");
    const auto planned = run_tenon(
        {"plan", kProblem, "--planner", "exact", "--seed", "1", "--out", fresh, "--quiet"});
    ASSERT_EQ(planned.exit_code, 0) << planned.err;
    plan_ = new json(json::parse(slurp(fresh)));
    collect(*plan_, json::json_pointer(), *fields_);
  }
  static void TearDownTestSuite() {
    delete plan_;
    delete folder_;
    fields_->clear();
  }

  // Runs `tenon validate` on the plan with the given change; counts the run.
  tenon::testing::ProcessResult validate(const json& corrupted) {
    const std::string file = folder_->file("corrupted.json");
    std::ofstream(file, std::ios::trunc) << corrupted.dump(2);
    ++runs_;
    return run_tenon({"validate", kProblem, file});
  }

  void expect_refused_at(const json& corrupted, const json::json_pointer& at,
                         const std::string& what) {
    SCOPED_TRACE(what + " at " + reader_path(at));
    const auto run = validate(corrupted);
    EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
    EXPECT_NE(run.err.find(reader_path(at)), std::string::npos) << run.err;
    EXPECT_TRUE(run.out.empty()) << run.out;
  }

  // The first and the last instance of each field name, in document order.
  static std::vector<json::json_pointer> first_and_last_of_each_field() {
    std::map<std::string, std::pair<json::json_pointer, json::json_pointer>> ends;
    std::vector<std::string> order;
    for (const auto& at : *fields_) {
      const std::string name = field_name(at);
      if (!ends.contains(name)) order.push_back(name), ends[name].first = at;
      ends[name].second = at;
    }
    std::vector<json::json_pointer> chosen;
    for (const auto& name : order) {
      chosen.push_back(ends[name].first);
      if (ends[name].second != ends[name].first) chosen.push_back(ends[name].second);
    }
    return chosen;
  }

  static inline TempFolder* folder_ = nullptr;
  static inline json* plan_ = nullptr;
  static inline std::vector<json::json_pointer>* fields_ = new std::vector<json::json_pointer>();
  static inline const std::map<std::string, FieldRule> rules_ = read_table();
  static inline int runs_ = 0;
};

TEST_F(PlanCorruptions, TheFreshPlanIsValid) {
  const auto run = validate(*plan_);
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
}

TEST_F(PlanCorruptions, TheTableHasARowForEveryFieldOfThePlanAndNoOther) {
  std::set<std::string> in_plan;
  for (const auto& at : *fields_) {
    const std::string name = field_name(at);
    in_plan.insert(name);
    // Entries of a map are its own business: the row of the map covers them.
    const auto parent = at.parent_pointer();
    if (!parent.empty() && rules_.contains(field_name(parent)) &&
        rules_.at(field_name(parent)).presence == "map") {
      continue;
    }
    EXPECT_TRUE(rules_.contains(name)) << "no row in plan_fields.tsv for " << name;
  }
  for (const auto& [name, rule] : rules_) {
    EXPECT_TRUE(in_plan.contains(name))
        << "plan_fields.tsv has a row for " << name << ", which a fresh plan does not hold";
  }
}

TEST_F(PlanCorruptions, AValueOfAnotherTypeIsRefusedAtItsPath) {
  for (const auto& at : first_and_last_of_each_field()) {
    for (const json& other : other_types(plan_->at(at))) {
      json corrupted = *plan_;
      corrupted[at] = other;
      expect_refused_at(corrupted, at, "type " + other.dump());
    }
  }
  std::cout << "type corruptions: " << runs_ << " runs of tenon validate\n";
}

TEST_F(PlanCorruptions, AMissingRequiredFieldIsRefusedNamingIt) {
  for (const auto& at : first_and_last_of_each_field()) {
    const auto parent = at.parent_pointer();
    const std::string name = field_name(at);
    if (!plan_->at(parent).is_object() || !rules_.contains(name)) continue;
    json corrupted = *plan_;
    corrupted[parent].erase(at.back());
    SCOPED_TRACE("without " + reader_path(at));
    const auto run = validate(corrupted);
    if (rules_.at(name).presence == "required") {
      EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
      EXPECT_NE(run.err.find("missing field '" + at.back() + "'"), std::string::npos) << run.err;
    } else {
      EXPECT_EQ(run.exit_code, 0) << "an optional field: " << run.out << run.err;
    }
  }
}

TEST_F(PlanCorruptions, AnUnknownFieldIsRefusedInEveryObject) {
  std::vector<json::json_pointer> objects{json::json_pointer()};
  for (const auto& at : first_and_last_of_each_field()) {
    const bool map = rules_.contains(field_name(at)) && rules_.at(field_name(at)).presence == "map";
    if (plan_->at(at).is_object() && !map) objects.push_back(at);
  }
  for (const auto& at : objects) {
    json corrupted = *plan_;
    corrupted[at]["unexpected"] = 1;
    SCOPED_TRACE("an unknown field in " + reader_path(at));
    const auto run = validate(corrupted);
    EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
    EXPECT_NE(run.err.find(reader_path(at) + ": unknown field 'unexpected'"), std::string::npos)
        << run.err;
  }
}

// A reader by name would take one of two entries and silently ignore the other.
TEST_F(PlanCorruptions, AnEntryListedTwiceIsRefused) {
  for (const std::string list : {"/operations", "/operations/0/inputs", "/sequential_pairs"}) {
    const json::json_pointer at(list);
    json corrupted = *plan_;
    corrupted[at].push_back(plan_->at(at).front());
    SCOPED_TRACE("a second copy of the first entry of " + reader_path(at));
    const auto run = validate(corrupted);
    EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
    EXPECT_NE(run.err.find("appears twice"), std::string::npos) << run.err;
  }
}

TEST_F(PlanCorruptions, AWholeNumberOutOfRangeOrNotWholeIsRefusedAtItsPath) {
  for (const auto& at : first_and_last_of_each_field()) {
    const json& value = plan_->at(at);
    // The seed is a 64-bit number: its own row gives one beyond that range.
    if (!value.is_number_integer() || field_name(at) == "planner.seed") continue;
    const auto plus_2_32 = value.get<std::int64_t>() + (std::int64_t{1} << 32);
    for (const json& bad : {json(-1), json(plus_2_32), json(value.get<double>() + 0.5)}) {
      json corrupted = *plan_;
      corrupted[at] = bad;
      expect_refused_at(corrupted, at, "whole number " + bad.dump());
    }
  }
}

TEST_F(PlanCorruptions, ANumberNoDoubleHoldsIsRefusedAtItsPath) {
  for (const auto& at : first_and_last_of_each_field()) {
    if (!plan_->at(at).is_number()) continue;
    std::string text = plan_->dump(2);
    json marked = *plan_;
    marked[at] = "MARK";
    text = marked.dump(2);
    text.replace(text.find("\"MARK\""), 6, "1e999");
    const std::string file = folder_->file("overflow.json");
    std::ofstream(file, std::ios::trunc) << text;
    SCOPED_TRACE("1e999 at " + reader_path(at));
    const auto run = run_tenon({"validate", kProblem, file});
    ++runs_;
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_NE(run.err.find(reader_path(at) + ": number 1e999 is out of range"), std::string::npos)
        << run.err;
  }
}

TEST_F(PlanCorruptions, AValueOutOfItsFieldsRangeIsRefusedAsTheTableSays) {
  for (const auto& at : first_and_last_of_each_field()) {
    const auto rule = rules_.find(field_name(at));
    if (rule == rules_.end() || rule->second.range == "-") continue;
    json corrupted = *plan_;
    corrupted[at] = json::parse(rule->second.range);
    SCOPED_TRACE("range " + rule->second.range + " at " + reader_path(at));
    const auto run = validate(corrupted);
    EXPECT_EQ(run.exit_code, rule->second.range_exit) << run.out << run.err;
    // A value that makes its whole unfit (a quaternion that is no longer unit) is named with it.
    if (rule->second.range_exit == 2) {
      const bool named = run.err.find(reader_path(at) + ":") != std::string::npos ||
                         run.err.find(reader_path(at.parent_pointer()) + ":") != std::string::npos;
      EXPECT_TRUE(named) << run.err;
    }
  }
}

json changed_meaning(const json& plan, const json::json_pointer& at, const std::string& how,
                     const json::json_pointer& last) {
  json corrupted = plan;
  if (how.rfind("add:", 0) == 0) {
    if (plan.at(at).is_number_integer()) {
      corrupted[at] = plan.at(at).get<std::int64_t>() + std::stoll(how.substr(4));
    } else {
      corrupted[at] = plan.at(at).get<double>() + std::stod(how.substr(4));
    }
  } else if (how.rfind("set:", 0) == 0) {
    corrupted[at] = json::parse(how.substr(4));
  } else if (how == "reverse") {
    std::reverse(corrupted[at].begin(), corrupted[at].end());
  } else if (how == "swap") {
    corrupted[at] = plan.at(last);
    corrupted[last] = plan.at(at);
  }
  return corrupted;
}

TEST_F(PlanCorruptions, AChangeOfMeaningIsCaughtOrIsARecordAsTheTableSays) {
  std::map<std::string, json::json_pointer> first, last;
  for (const auto& at : *fields_) {
    first.try_emplace(field_name(at), at);
    last[field_name(at)] = at;
  }
  for (const auto& [name, rule] : rules_) {
    if (rule.meaning == "-" || !first.contains(name)) continue;
    const json corrupted = changed_meaning(*plan_, first[name], rule.meaning, last[name]);
    if (corrupted == *plan_) {
      ADD_FAILURE() << name << ": the change " << rule.meaning << " changes nothing";
      continue;
    }
    SCOPED_TRACE(rule.meaning + " at " + reader_path(first[name]));
    const auto run = validate(corrupted);
    EXPECT_EQ(run.exit_code, rule.meaning_exit) << run.out << run.err;
    if (rule.meaning_fragment != "-") {
      EXPECT_NE((run.out + run.err).find(rule.meaning_fragment), std::string::npos)
          << run.out << run.err;
    }
  }
  std::cout << "all corruptions so far: " << runs_ << " runs of tenon validate\n";
}

// Fixed-base arms: a fresh exact plan of two arms joining two bars (tests/data/small_arms.yaml),
// corrupted in the arm it names, the arms of one operation and the arm of a transfer. Each must
// give exit 4 with the validator's violation.
class ArmPlanCorruptions : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new TempFolder();
    const std::string fresh = folder_->file("arms.json");
    const auto planned = run_tenon(
        {"plan", kArmsProblem, "--planner", "exact", "--seed", "1", "--out", fresh, "--quiet"});
    ASSERT_EQ(planned.exit_code, 0) << planned.err;
    plan_ = new json(json::parse(slurp(fresh)));
  }
  static void TearDownTestSuite() {
    delete plan_;
    delete folder_;
  }

  // The input `assembly` of operation `operation` in the plan, as a JSON pointer.
  static json::json_pointer input(const std::string& operation, const std::string& assembly) {
    const json& operations = plan_->at("operations");
    for (std::size_t o = 0; o < operations.size(); ++o) {
      if (operations[o].at("name") != operation) continue;
      const json& inputs = operations[o].at("inputs");
      for (std::size_t i = 0; i < inputs.size(); ++i) {
        if (inputs[i].at("assembly") == assembly) {
          return json::json_pointer("/operations/" + std::to_string(o) + "/inputs/" +
                                    std::to_string(i));
        }
      }
    }
    ADD_FAILURE() << "no input " << assembly << " of " << operation << " in the plan";
    return json::json_pointer("/none");
  }

  static void expect_violation(const json& corrupted, const std::string& kind,
                               const std::string& message) {
    ASSERT_NE(corrupted, *plan_);
    const std::string file = folder_->file("corrupted_arms.json");
    std::ofstream(file, std::ios::trunc) << corrupted.dump(2);
    const auto run = run_tenon({"validate", kArmsProblem, file});
    EXPECT_EQ(run.exit_code, 4) << run.out << run.err;
    EXPECT_NE(run.out.find("[" + kind + "]"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find(message), std::string::npos) << run.out;
  }

  static inline const std::string kArmsProblem =
      std::string(TENON_SOURCE_DIR) + "/tests/data/small_arms.yaml";
  static inline TempFolder* folder_ = nullptr;
  static inline json* plan_ = nullptr;
};

TEST_F(ArmPlanCorruptions, TheFreshPlanIsValidAndNamesTheArms) {
  const json::json_pointer long_a = input("pick_long_a", "long_a");
  const json::json_pointer short_a = input("pick_short_a", "short_a");
  EXPECT_EQ(plan_->at(long_a / "arm"), 1);
  EXPECT_EQ(plan_->at(short_a / "arm"), 2);
  const std::string file = folder_->file("fresh_arms.json");
  std::ofstream(file, std::ios::trunc) << plan_->dump(2);
  const auto run = run_tenon({"validate", kArmsProblem, file});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
}

TEST_F(ArmPlanCorruptions, AWrongArmIsRefused) {
  json corrupted = *plan_;
  corrupted[input("pick_long_a", "long_a") / "arm"] = 2;
  expect_violation(corrupted, "structure",
                   "the plan names arm 2 for 'long_a', but its base pose is the mount of arm 1");
}

TEST_F(ArmPlanCorruptions, AnArmHoldingTwoInputsIsRefused) {
  json corrupted = *plan_;
  const json::json_pointer long_a = input("corner_a", "long_a");
  const json::json_pointer short_a = input("corner_a", "short_a");
  corrupted[short_a / "configuration"] = plan_->at(long_a / "configuration");
  corrupted[short_a / "arm"] = plan_->at(long_a / "arm");
  expect_violation(corrupted, "robot_robot", "arm 1 holds both 'long_a' and 'short_a'");
}

TEST_F(ArmPlanCorruptions, ATransferThatChangesTheArmIsRefused) {
  json corrupted = *plan_;
  const json::json_pointer picked = input("pick_short_a", "short_a");
  const json::json_pointer other = input("pick_long_a", "long_a");
  corrupted[picked / "configuration" / "base"] = plan_->at(other / "configuration" / "base");
  corrupted[picked / "arm"] = plan_->at(other / "arm");
  expect_violation(corrupted, "transfer",
                   "claimed transfer from 'pick_short_a' via 'short_a' changes the arm: arm 1 "
                   "becomes arm 2");
}

}  // namespace
