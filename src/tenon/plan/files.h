#pragma once

#include <string>

namespace tenon::plan {

// Writes a file atomically: to a temporary beside it, then renamed over the target, so an
// interrupted write never leaves a half-written file.
void write_file_atomically(const std::string& path, const std::string& contents);

// SHA-256 of a file's bytes, as lowercase hex. A plan records its problem file's, so that a plan
// checked against a changed problem is caught.
std::string sha256_of_file(const std::string& path);

}  // namespace tenon::plan
