// Atomic writes and file hashes, as plan files use them.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli/run_tenon.h"
#include "tenon/core/error.h"
#include "tenon/plan/files.h"

namespace tenon::plan {
namespace {

using tenon::testing::slurp;
using tenon::testing::TempFolder;

TEST(WriteFileAtomically, WritesAndReplacesLeavingNoTemporary) {
  TempFolder folder;
  const std::string path = folder.file("plan.json");
  write_file_atomically(path, "first\n");
  EXPECT_EQ(slurp(path), "first\n");
  write_file_atomically(path, "second, longer\n");
  EXPECT_EQ(slurp(path), "second, longer\n");
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

TEST(WriteFileAtomically, AFolderThatDoesNotExistIsAnErrorAndWritesNothing) {
  TempFolder folder;
  const std::string path = folder.file("missing/plan.json");
  EXPECT_THROW(write_file_atomically(path, "text"), Error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Sha256OfFile, MatchesTheStandardTestVectors) {
  TempFolder folder;
  const std::string empty = folder.file("empty");
  std::ofstream(empty).close();
  EXPECT_EQ(sha256_of_file(empty), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  const std::string abc = folder.file("abc");
  std::ofstream(abc) << "abc";
  EXPECT_EQ(sha256_of_file(abc), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256OfFile, HashesMoreThanOneReadBuffer) {
  // 200000 bytes take several reads of the 64 KiB buffer; the digest is of the whole file.
  TempFolder folder;
  const std::string path = folder.file("long");
  std::ofstream(path) << std::string(200000, 'a');
  EXPECT_EQ(sha256_of_file(path), "2287d207f24a941ff3b56c04c8a25ad56b63e3023207b3bb5b4ac0c9869d74be");
}

TEST(Sha256OfFile, AMissingFileIsAnError) {
  TempFolder folder;
  EXPECT_THROW(sha256_of_file(folder.file("missing")), Error);
}

}  // namespace
}  // namespace tenon::plan
