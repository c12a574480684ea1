// The bad-input suite: every row of tests/data/bad/cases.tsv is a problem file that a tenon
// command (`tenon domains` unless the row says another) must refuse with the row's exit code,
// naming the row's line and message fragments, and printing nothing on standard output.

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
  std::vector<std::string> fragments;
  std::vector<std::string> command;  // {file} stands for the file; default: domains {file}
};

std::vector<std::string> split(const std::string& text, const std::string& separator) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (auto at = text.find(separator); at != std::string::npos; at = text.find(separator, from)) {
    parts.push_back(text.substr(from, at - from));
    from = at + separator.size();
  }
  parts.push_back(text.substr(from));
  return parts;
}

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
    std::string fragments, command;
    std::getline(fields, fragments, '\t');
    std::getline(fields, command);
    input.fragments = split(fragments, " | ");
    input.command = split(command.empty() ? "domains {file}" : command, " ");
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
  EXPECT_GE(read_cases().size(), 60u);
}

class BadInputFile : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputFile, TheCommandRefusesItAsTheTableSays) {
  const BadInput& input = GetParam();
  const std::string path = kBadFolder + input.file;
  std::vector<std::string> args;
  for (const std::string& word : input.command) {
    if (word == "{file}") {
      args.push_back(path);
    } else if (word.rfind("{folder}", 0) == 0) {
      args.push_back(kBadFolder + word.substr(8));
    } else {
      args.push_back(word);
    }
  }
  const auto run = run_tenon(args);
  EXPECT_EQ(run.exit_code, input.exit_code) << run.err;
  for (const std::string& fragment : input.fragments) {
    EXPECT_NE(run.err.find(fragment), std::string::npos) << "expected '" << fragment << "' in:\n"
                                                         << run.err;
  }
  if (input.line != "-") {
    EXPECT_NE(run.err.find(path + ":" + input.line + ":"), std::string::npos)
        << "expected " << path << ":" << input.line << ": in:\n"
        << run.err;
  }
  EXPECT_TRUE(run.out.empty()) << run.out;
}

INSTANTIATE_TEST_SUITE_P(Table, BadInputFile, ::testing::ValuesIn(read_cases()),
                         [](const auto& info) {
                           return test_name(info.param.command[0] + "_" + info.param.file);
                         });

}  // namespace
