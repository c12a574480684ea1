// The bad-input suite: every row of tests/data/bad/cases.tsv is a problem file that `tenon domains`
// must refuse with the row's exit code, naming the row's line and message fragment.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/run_tenon.h"

namespace {

using tenon::testing::run_tenon;

const std::string kBadFolder = std::string(TENON_SOURCE_DIR) + "/tests/data/bad/";

struct BadInput {
  std::string file;
  int exit_code = 0;
  std::string line;  // "-" when not checked
  std::string fragment;
};

std::vector<BadInput> read_cases() {
  std::ifstream in(kBadFolder + "cases.tsv");
  std::vector<BadInput> cases;
  std::string row;
  while (std::getline(in, row)) {
    if (row.empty() || row[0] == '#') continue;
    std::istringstream fields(row);
    BadInput input;
    std::string exit_code;
    std::getline(fields, input.file, '\t');
    std::getline(fields, exit_code, '\t');
    std::getline(fields, input.line, '\t');
    std::getline(fields, input.fragment);
    input.exit_code = std::stoi(exit_code);
    cases.push_back(std::move(input));
  }
  return cases;
}

// A test name from the file name: letters and digits only.
std::string test_name(const std::string& file) {
  std::string name;
  for (const char c : file) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

TEST(BadInputs, TheTableListsCases) {
  EXPECT_GE(read_cases().size(), 16u);
}

class BadInputFile : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputFile, DomainsRefusesItAsTheTableSays) {
  const BadInput& input = GetParam();
  const std::string path = kBadFolder + input.file;
  const auto run = run_tenon({"domains", path});
  EXPECT_EQ(run.exit_code, input.exit_code) << run.err;
  EXPECT_NE(run.err.find(input.fragment), std::string::npos)
      << "expected '" << input.fragment << "' in:\n"
      << run.err;
  if (input.line != "-") {
    EXPECT_NE(run.err.find(path + ":" + input.line + ":"), std::string::npos)
        << "expected " << path << ":" << input.line << ": in:\n"
        << run.err;
  }
  EXPECT_TRUE(run.out.empty()) << run.out;
}

INSTANTIATE_TEST_SUITE_P(Table, BadInputFile, ::testing::ValuesIn(read_cases()),
                         [](const auto& info) { return test_name(info.param.file); });

}  // namespace
