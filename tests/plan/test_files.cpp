// Atomic writes and file hashes, as plan files use them.

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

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
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder.path()),
                          std::filesystem::directory_iterator()),
            1)
      << "a temporary was left";
}

// Streamed contents: written whole, or, when the writer throws half way, not at all, and no
// temporary is left beside the old file.
TEST(WriteFileAtomically, StreamedContentsAreWholeOrNotWrittenAtAll) {
  TempFolder folder;
  const std::string path = folder.file("network.wcsp");
  write_file_atomically(path, [](std::ostream& out) {
    for (int i = 0; i < 100000; ++i) out << i << '\n';
  });
  const std::string whole = slurp(path);
  EXPECT_EQ(std::count(whole.begin(), whole.end(), '\n'), 100000);
  EXPECT_EQ(whole.substr(whole.size() - 6), "99999\n");
  EXPECT_THROW(write_file_atomically(path,
                                     [](std::ostream& out) {
                                       out << "half a network";
                                       throw Error("the writer failed");
                                     }),
               Error);
  EXPECT_EQ(slurp(path), whole);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder.path()),
                          std::filesystem::directory_iterator()),
            1)
      << "a temporary was left";
  EXPECT_THROW(write_file_atomically(folder.file("missing/network.wcsp"),
                                     [](std::ostream& out) { out << "text"; }),
               Error);
}

TEST(WriteFileAtomically, AFolderThatDoesNotExistIsAnErrorAndWritesNothing) {
  TempFolder folder;
  const std::string path = folder.file("missing/plan.json");
  EXPECT_THROW(write_file_atomically(path, "text"), Error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

// Another run writing the same target owns its own temporary: this write neither truncates it nor
// renames it away.
TEST(WriteFileAtomically, LeavesAnotherWritersTemporaryAlone) {
  TempFolder folder;
  const std::string path = folder.file("plan.json");
  std::ofstream(path + ".partial") << "another run's plan, half written";
  write_file_atomically(path, "this run's plan\n");
  EXPECT_EQ(slurp(path), "this run's plan\n");
  EXPECT_EQ(slurp(path + ".partial"), "another run's plan, half written");
}

TEST(WriteFileAtomically, ConcurrentWritersEachLeaveAWholeFile) {
  TempFolder folder;
  const std::string path = folder.file("plan.json");
  std::vector<std::string> contents;
  for (int w = 0; w < 8; ++w)
    contents.push_back(std::string(100000 + w, static_cast<char>('a' + w)));
  std::vector<std::thread> writers;
  std::atomic<int> failures{0};
  for (int w = 0; w < 8; ++w) {
    writers.emplace_back([&, w] {
      for (int i = 0; i < 20; ++i) {
        try {
          write_file_atomically(path, contents[static_cast<std::size_t>(w)]);
        } catch (const Error&) {
          ++failures;
        }
      }
    });
  }
  for (auto& writer : writers) writer.join();
  EXPECT_EQ(failures.load(), 0);
  const std::string result = slurp(path);
  EXPECT_NE(std::find(contents.begin(), contents.end(), result), contents.end()) << "a mixed file";
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder.path()),
                          std::filesystem::directory_iterator()),
            1);
}

TEST(WriteFileAtomically, ANewFileGetsThePermissionsOfAPlainNewFile) {
  TempFolder folder;
  const std::string path = folder.file("plan.json");
  const mode_t previous = umask(022);
  write_file_atomically(path, "text");
  umask(previous);
  EXPECT_EQ(std::filesystem::status(path).permissions(),
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
                std::filesystem::perms::group_read | std::filesystem::perms::others_read);
}

// Renaming over a FIFO (or /dev/stdout) would replace the device with a file.
TEST(WriteFileAtomically, WritesAFifoInPlace) {
  TempFolder folder;
  const std::string fifo = folder.file("pipe");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  write_file_atomically(fifo, "through the pipe\n");
  reader.join();
  EXPECT_EQ(received, "through the pipe\n");
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
}

TEST(WriteFileAtomically, ASymbolicLinkStaysALinkToTheNewFile) {
  TempFolder folder;
  const std::string file = folder.file("plan.json"), link = folder.file("latest.json");
  std::ofstream(file) << "old";
  std::filesystem::create_symlink(file, link);
  write_file_atomically(link, "new");
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(slurp(file), "new");
}

// The message of the Error that check_output_file throws, or "" if it accepts the path.
std::string output_refusal(const std::string& path, const std::vector<std::string>& inputs = {}) {
  try {
    check_output_file(path, inputs);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    return e.what();
  }
  return "";
}

TEST(CheckOutputFile, RefusesAMissingFolderAFolderAndAnUnwritableFolder) {
  TempFolder folder;
  const std::string missing = folder.file("missing/plan.json");
  EXPECT_EQ(output_refusal(missing), "cannot write '" + missing + "': the folder '" +
                                         folder.file("missing") + "' does not exist");
  EXPECT_EQ(output_refusal(folder.path().string()),
            "cannot write '" + folder.path().string() + "': it is a folder; give a file name");
  // sysfs refuses new files even to root, unlike a folder without write permission.
  EXPECT_NE(output_refusal("/sys/tenon-plan.json").find("is not writable"), std::string::npos);
  EXPECT_EQ(output_refusal(folder.file("plan.json")), "");
  EXPECT_EQ(output_refusal("/dev/null"), "");
  EXPECT_TRUE(std::filesystem::is_empty(folder.path())) << "the check left a file behind";
}

TEST(CheckOutputFile, RefusesAnInputFileAlsoByAnotherPath) {
  TempFolder folder;
  const std::string problem = folder.file("problem.yaml");
  std::ofstream(problem) << "tenon: 1\n";
  std::filesystem::create_directory(folder.file("sub"));
  const std::string other_path = folder.file("sub/../problem.yaml");
  EXPECT_NE(output_refusal(other_path, {problem}).find("it is the input file '" + problem + "'"),
            std::string::npos);
  std::filesystem::create_hard_link(problem, folder.file("hard.yaml"));
  EXPECT_NE(output_refusal(folder.file("hard.yaml"), {"", problem}).find("input file"),
            std::string::npos);
  EXPECT_EQ(output_refusal(folder.file("plan.json"), {problem}), "");
}

TEST(CheckOutputFolder, RefusesAFileAndCreatesAMissingFolder) {
  TempFolder folder;
  const std::string file = folder.file("results");
  std::ofstream(file) << "not a folder";
  EXPECT_THROW(check_output_folder(file), Error);
  const std::string missing = folder.file("bench/results");
  check_output_folder(missing);
  EXPECT_TRUE(std::filesystem::is_directory(missing));
  EXPECT_TRUE(std::filesystem::is_empty(missing));
}

TEST(Sha256OfFile, MatchesTheStandardTestVectors) {
  TempFolder folder;
  const std::string empty = folder.file("empty");
  std::ofstream(empty).close();
  EXPECT_EQ(sha256_of_file(empty),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  const std::string abc = folder.file("abc");
  std::ofstream(abc) << "abc";
  EXPECT_EQ(sha256_of_file(abc),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256OfFile, HashesMoreThanOneReadBuffer) {
  // 200000 bytes take several reads of the 64 KiB buffer; the digest is of the whole file.
  TempFolder folder;
  const std::string path = folder.file("long");
  std::ofstream(path) << std::string(200000, 'a');
  EXPECT_EQ(sha256_of_file(path),
            "2287d207f24a941ff3b56c04c8a25ad56b63e3023207b3bb5b4ac0c9869d74be");
}

TEST(Sha256OfFile, AMissingFileIsAnError) {
  TempFolder folder;
  EXPECT_THROW(sha256_of_file(folder.file("missing")), Error);
}

}  // namespace
}  // namespace tenon::plan
