#include "tenon/viewer/browser.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "tenon/core/error.h"

extern char** environ;

namespace tenon::viewer {
namespace {

namespace fs = std::filesystem;

// A browser that has not written its picture by then is stuck (a full page takes seconds).
constexpr auto kBrowserTimeLimit = std::chrono::seconds(120);

bool is_executable(const fs::path& path) {
  return fs::is_regular_file(path) && access(path.c_str(), X_OK) == 0;
}

// A private folder for the browser's profile and output, removed with this object.
class ScratchFolder {
 public:
  ScratchFolder() {
    std::string pattern = (fs::temp_directory_path() / "tenon-render-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw IoError("cannot create a temporary folder for the browser");
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::vector<std::string> browser_arguments(const std::string& chromium, const Screenshot& shot,
                                           const fs::path& profile) {
  return {chromium, "--headless",
          // The sandbox cannot start as root or in most containers; the page is our own file and
          // makes no request.
          "--no-sandbox",
          // Software WebGL, so that the picture is the same with or without a GPU.
          "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--hide-scrollbars",
          "--mute-audio", "--no-first-run", "--disable-extensions", "--force-device-scale-factor=1",
          "--user-data-dir=" + profile.string(),
          "--window-size=" + std::to_string(shot.width) + "," + std::to_string(shot.height),
          "--screenshot=" + fs::absolute(shot.png).string(),
          file_url(shot.page) + "#" + shot.fragment};
}

std::string last_lines(const fs::path& log, std::size_t count) {
  std::ifstream in(log);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string tail;
  for (std::size_t i = lines.size() > count ? lines.size() - count : 0; i < lines.size(); ++i) {
    tail += "\n  " + lines[i];
  }
  return tail;
}

// Runs the browser with its output in `log`; returns its exit code (-1 when it was killed).
int run_browser(std::vector<std::string> arguments, const fs::path& log) {
  std::vector<char*> argv;
  for (auto& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw IoError("cannot start the browser '" + arguments[0] + "'");
  const auto deadline = std::chrono::steady_clock::now() + kBrowserTimeLimit;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::optional<std::string> find_chromium() {
  if (const char* chosen = std::getenv("TENON_CHROMIUM"); chosen && *chosen) {
    if (is_executable(chosen)) return std::string(chosen);
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  for (const char* name :
       {"chromium", "chromium-browser", "google-chrome", "google-chrome-stable"}) {
    std::istringstream folders(path);
    for (std::string folder; std::getline(folders, folder, ':');) {
      if (folder.empty()) continue;
      const fs::path candidate = fs::path(folder) / name;
      if (is_executable(candidate)) return candidate.string();
    }
  }
  return std::nullopt;
}

std::string percent_encoded(const std::string& text, bool keep_slashes) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string encoded;
  for (const unsigned char c : text) {
    const bool plain = std::isalnum(c) || c == '.' || c == '_' || c == '~' || c == '-' ||
                       (keep_slashes && c == '/');
    if (plain) {
      encoded += static_cast<char>(c);
    } else {
      encoded += '%';
      encoded += kHex[c >> 4];
      encoded += kHex[c & 15];
    }
  }
  return encoded;
}

std::string file_url(const std::string& path) {
  return "file://" + percent_encoded(fs::absolute(path).lexically_normal().string(), true);
}

void take_screenshot(const std::string& chromium, const Screenshot& shot) {
  const ScratchFolder scratch;
  const fs::path log = scratch.path() / "browser.log";
  std::error_code ignored;
  fs::remove(shot.png, ignored);
  const int code = run_browser(browser_arguments(chromium, shot, scratch.path() / "profile"), log);
  const bool written = fs::exists(shot.png) && fs::file_size(shot.png) > 0;
  if (code != 0 || !written) {
    const std::string why =
        code == -1 ? "was stopped after " + std::to_string(kBrowserTimeLimit.count()) + " s"
                   : "exited with code " + std::to_string(code);
    throw IoError("the browser '" + chromium + "' " + why + " and wrote no picture '" + shot.png +
                  "'; its last output:" + last_lines(log, 8));
  }
}

}  // namespace tenon::viewer
