#include "tenon/plan/files.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "tenon/core/error.h"

namespace tenon::plan {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void refuse_output(const std::string& path, const std::string& why) {
  throw Error("cannot write '" + path + "': " + why, ErrorKind::kInput);
}

// The folder a file path lies in: "." for a bare name.
fs::path folder_of(const fs::path& path) {
  return path.has_parent_path() ? path.parent_path() : fs::path(".");
}

// Whether a file can be created in `folder`, found by creating one and removing it again: the
// permission bits alone say nothing of read-only mounts, ACLs or a process running as root.
bool can_create_in(const fs::path& folder) {
  std::string probe = (folder / ".tenon-write-check-XXXXXX").string();
  const int fd = mkstemp(probe.data());
  if (fd < 0) return false;
  close(fd);
  unlink(probe.c_str());
  return true;
}

// The file a rename must replace: the target itself, or the file a symbolic link points to, so
// that the link stays a link.
fs::path rename_target(const fs::path& target) {
  std::error_code error;
  if (!fs::is_symlink(fs::symlink_status(target, error))) return target;
  const fs::path resolved = fs::weakly_canonical(target, error);
  return error ? target : resolved;
}

// Devices, FIFOs and sockets (/dev/stdout, a named pipe) cannot be renamed over: they are written
// in place.
bool is_special_file(const fs::path& target) {
  std::error_code error;
  const auto status = fs::status(target, error);
  return !error && fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status);
}

// A new temporary beside `target`, with a name no other run shares, and the permissions a plain
// new file gets (mkstemp makes it readable by its owner only).
int create_temporary(const fs::path& target, std::string& name) {
  name = target.string() + ".partial-XXXXXX";
  const int fd = mkstemp(name.data());
  if (fd < 0) {
    throw IoError("cannot write a temporary beside '" + target.string() +
                  "': check that the folder exists and is writable");
  }
  const mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  return fd;
}

}  // namespace

void check_output_file(const std::string& path, const std::vector<std::string>& inputs) {
  const fs::path target(path);
  std::error_code error;
  if (fs::is_directory(target, error)) refuse_output(path, "it is a folder; give a file name");
  for (const auto& input : inputs) {
    if (!input.empty() && fs::exists(target, error) && fs::equivalent(target, input, error)) {
      refuse_output(path, "it is the input file '" + input + "'; write to another file");
    }
  }
  if (is_special_file(target)) return;
  const fs::path folder = folder_of(rename_target(target));
  if (!fs::is_directory(folder, error))
    refuse_output(path, "the folder '" + folder.string() + "' does not exist");
  if (!can_create_in(folder))
    refuse_output(path, "the folder '" + folder.string() + "' is not writable");
}

void check_output_folder(const std::string& path) {
  const fs::path folder(path);
  std::error_code error;
  if (fs::exists(folder, error) && !fs::is_directory(folder, error)) {
    refuse_output(path, "it is a file, not a folder");
  }
  fs::create_directories(folder, error);
  if (error) refuse_output(path, "the folder cannot be created (" + error.message() + ")");
  if (!can_create_in(folder)) refuse_output(path, "the folder is not writable");
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
  if (is_special_file(path)) {
    std::ofstream out(path, std::ios::binary);
    write(out);
    out.flush();
    if (!out) throw IoError("writing '" + path + "' failed");
    return;
  }
  const fs::path target = rename_target(path);
  std::string temporary;
  close(create_temporary(target, temporary));
  bool written = false;
  try {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    write(out);
    out.close();
    written = !out.fail();
  } catch (...) {
    unlink(temporary.c_str());
    throw;
  }
  if (written) {
    // On disk before the rename: a crash after it must not leave an empty file behind.
    const int fd = open(temporary.c_str(), O_WRONLY);
    written = fd >= 0 && fsync(fd) == 0;
    if (fd >= 0) close(fd);
  }
  if (!written) {
    unlink(temporary.c_str());
    throw IoError("writing '" + temporary + "' failed");
  }
  std::error_code error;
  fs::rename(temporary, target, error);
  if (error) {
    unlink(temporary.c_str());
    throw IoError("cannot replace '" + path + "': " + error.message());
  }
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  write_file_atomically(path, [&contents](std::ostream& out) { out << contents; });
}

std::string sha256_of_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read '" + path + "' to hash it");
  EVP_MD_CTX* context = EVP_MD_CTX_new();
  EVP_DigestInit_ex(context, EVP_sha256(), nullptr);
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    EVP_DigestUpdate(context, buffer, static_cast<std::size_t>(in.gcount()));
  }
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_DigestFinal_ex(context, digest, &length);
  EVP_MD_CTX_free(context);
  std::ostringstream hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(digest[i]);
  }
  return hex.str();
}

}  // namespace tenon::plan
