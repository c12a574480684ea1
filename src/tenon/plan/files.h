#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace tenon::plan {

// Writes a file atomically: to a temporary beside it with a name of its own (FILE.partial-XXXXXX,
// so that concurrent runs never share one), then renamed over the target, so an interrupted write
// never leaves a half-written file. A symbolic link stays a link: the file it points to is
// replaced. A device, FIFO or socket (/dev/stdout) is written in place. Throws IoError.
void write_file_atomically(const std::string& path, const std::string& contents);
// The same for contents too large to hold as one string: `write` streams them into the temporary.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write);

// Checks, before any work, that write_file_atomically(path) can succeed: the path is no folder,
// its folder exists and a file can be created there, and it is not the same file as one of
// `inputs` (compared with std::filesystem::equivalent, so another path to the same file is
// caught). Throws an Error of kind kInput naming the path.
void check_output_file(const std::string& path, const std::vector<std::string>& inputs = {});

// The same for an output folder: refused when it is a file, created when missing, then probed.
void check_output_folder(const std::string& path);

// SHA-256 of a file's bytes, as lowercase hex. A plan records its problem file's, so that a plan
// checked against a changed problem is caught.
std::string sha256_of_file(const std::string& path);

}  // namespace tenon::plan
