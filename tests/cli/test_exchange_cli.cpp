// tenon export and tenon import-solution as a user runs them, and the resolution overrides.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli/run_tenon.h"
#include "exchange/toulbar2_run.h"

namespace tenon::testing {
namespace {

const std::string kSource = TENON_SOURCE_DIR;
const std::string kSmallTight = kSource + "/tests/data/small_tight.yaml";
const std::string kSmallPair = kSource + "/tests/data/small_pair.yaml";

std::size_t total_values(const std::vector<std::string>& extra) {
  std::vector<std::string> args{"domains", kSmallPair, "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto result = run_tenon(args);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return nlohmann::json::parse(result.out).at("total_values").get<std::size_t>();
}

TEST(Resolution, OverridesMakeTheDomainsCoarserAndBadStepsAreInvalidInput) {
  const std::size_t file = total_values({});
  // The file says 0.08 m and 60 degrees.
  EXPECT_GT(total_values({"--base-distance-step", "0.04", "--base-yaw-step-deg", "30"}), file);
  EXPECT_LT(total_values({"--base-yaw-step-deg", "120"}), file);
  EXPECT_EQ(total_values({"--base-distance-step", "off"}), file);
  for (const std::string flag : {"--base-distance-step", "--base-yaw-step-deg", "--grasp-step"}) {
    const auto result = run_tenon({"domains", kSmallPair, flag, "0"});
    EXPECT_EQ(result.exit_code, 2) << flag;
    EXPECT_NE(result.err.find("must be more than zero"), std::string::npos) << result.err;
  }
}

TEST(Resolution, APlanRecordsTheDiscretizationItUsed) {
  TempFolder folder;
  const std::string out = folder.file("plan.json");
  ASSERT_EQ(
      run_tenon({"plan", kSmallPair, "--quiet", "--out", out, "--grasp-step", "0.03"}).exit_code,
      0);
  const auto plan = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(plan.at("planner").at("options").at("grasp_step"), "0.030000");
  // Its grasps are those generated at that step: the validator generates them the same way.
  EXPECT_EQ(run_tenon({"validate", kSmallPair, out, "--grasp-step", "0.03"}).exit_code, 0);
  // At the file's own step the grasp indices name other grasps: invalid, and the report ends
  // with the flag that checks the plan at its own step.
  const auto at_file_steps = run_tenon({"validate", kSmallPair, out});
  EXPECT_EQ(at_file_steps.exit_code, 4);
  EXPECT_NE(at_file_steps.out.find("Check it again with: --grasp-step 0.03\n"), std::string::npos)
      << at_file_steps.out;
  const auto at_its_steps = run_tenon({"validate", kSmallPair, out, "--grasp-step", "0.03"});
  EXPECT_EQ(at_its_steps.out.find("Check it again"), std::string::npos) << at_its_steps.out;
}

TEST(Export, WritesTheNetworkAndTheMapBesideIt) {
  TempFolder folder;
  const std::string out = folder.file("tight.wcsp");
  const auto result = run_tenon({"export", kSmallTight, "--out", out});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(slurp(out).rfind("small_tight 9 ", 0), 0u) << slurp(out).substr(0, 40);
  const auto map = nlohmann::json::parse(slurp(out + ".map.json"));
  EXPECT_EQ(map.at("format"), "tenon value map");
  EXPECT_EQ(map.at("variables").size(), 9u);
}

// The pairs an export checks: for every two variables of an operation, the product of their
// domain sizes, from `tenon domains --json`.
double configuration_pairs(const std::string& problem) {
  const auto result = run_tenon({"domains", problem, "--json"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  const auto report = nlohmann::json::parse(result.out);
  double pairs = 0;
  for (const auto& operation : report.at("operations")) {
    const auto& variables = operation.at("variables");
    for (std::size_t i = 0; i < variables.size(); ++i) {
      for (std::size_t j = i + 1; j < variables.size(); ++j) {
        pairs += variables[i].at("values").get<double>() * variables[j].at("values").get<double>();
      }
    }
  }
  return pairs;
}

TEST(Export, RefusesMorePairsThanMaxPairsBeforeWritingAnything) {
  TempFolder folder;
  const std::string out = folder.file("net.wcsp");
  const double pairs = configuration_pairs(kSmallPair);
  ASSERT_GT(pairs, 1000);
  const auto refused =
      run_tenon({"export", kSmallPair, "--out", out, "--max-pairs", std::to_string(pairs - 1)});
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("configuration pairs (operation 'join'"), std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find("--base-distance-step"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".map.json"));
  // At exactly the count it checks them and says how many.
  const auto done =
      run_tenon({"export", kSmallPair, "--out", out, "--max-pairs", std::to_string(pairs)});
  EXPECT_EQ(done.exit_code, 0) << done.err;
  char count[64];
  std::snprintf(count, sizeof count, "checking %.3g configuration pairs", pairs);
  EXPECT_NE(done.err.find(count), std::string::npos) << done.err;
  EXPECT_TRUE(std::filesystem::exists(out));
  EXPECT_EQ(run_tenon({"export", kSmallPair, "--out", out, "--max-pairs", "0"}).exit_code, 2);
}

TEST(Export, RefusesAnUnknownFormat) {
  TempFolder folder;
  const auto result =
      run_tenon({"export", kSmallTight, "--format", "xml", "--out", folder.file("x")});
  EXPECT_EQ(result.exit_code, 2);
}

// Exports, solves with toulbar2, imports, validates: the whole way a user goes.
TEST(Export, Toulbar2sSolutionImportsAsAValidPlan) {
  TENON_SKIP_WITHOUT_TOULBAR2();
  TempFolder folder;
  const std::string network = folder.file("tight.cfn"), map = folder.file("tight.map.json");
  const std::string solution = folder.file("tight.sol"), plan = folder.file("plan.json");
  ASSERT_EQ(run_tenon({"export", kSmallTight, "--format", "cfn", "--out", network, "--map", map})
                .exit_code,
            0);
  const auto outcome = run_toulbar2(network, solution, folder);
  ASSERT_TRUE(outcome.optimum) << outcome.output;
  const auto imported =
      run_tenon({"import-solution", kSmallTight, solution, "--map", map, "--out", plan});
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(plan)).at("regrasps"), *outcome.optimum);
  const auto valid = run_tenon({"validate", kSmallTight, plan});
  EXPECT_EQ(valid.exit_code, 0) << valid.out << valid.err;
}

TEST(ImportSolution, RefusesABadSolutionAMapOfAnotherProblemAndAFileThatIsNoMap) {
  TempFolder folder;
  const std::string network = folder.file("tight.wcsp"), map = network + ".map.json";
  ASSERT_EQ(run_tenon({"export", kSmallTight, "--out", network}).exit_code, 0);
  const std::string bad = folder.file("bad.sol"), plan = folder.file("plan.json");
  std::ofstream(bad) << "1 2 x\n";
  auto result = run_tenon({"import-solution", kSmallTight, bad, "--map", map, "--out", plan});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("bad.sol"), std::string::npos) << result.err;
  std::ofstream(bad) << "";
  result = run_tenon({"import-solution", kSmallTight, bad, "--map", map, "--out", plan});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("toulbar2 found no solution"), std::string::npos) << result.err;
  std::ofstream(bad) << "0 0 0 0 0 0 0 0 0\n";
  result = run_tenon({"import-solution", kSmallPair, bad, "--map", map, "--out", plan});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("exported from problem 'small_tight', not from 'small_pair'"),
            std::string::npos)
      << result.err;
  // The same problem edited after the export: the map no longer fits its file.
  const std::string edited = folder.file("small_tight_edited.yaml");
  {
    std::ifstream original(kSmallTight);
    std::ofstream copy(edited);
    copy << original.rdbuf() << "\n# edited after the export\n";
  }
  result = run_tenon({"import-solution", edited, bad, "--map", map, "--out", plan});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("another version"), std::string::npos) << result.err;
  result = run_tenon({"import-solution", kSmallTight, bad, "--map", network, "--out", plan});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(plan));
}

}  // namespace
}  // namespace tenon::testing
