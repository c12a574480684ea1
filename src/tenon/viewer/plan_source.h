#pragma once

// The viewer's only door to the plan document: every other viewer file names the plan through
// these aliases, so that moving the plan document to another module changes this file alone.

#include <string>

#include "tenon/io/plan_file.h"

namespace tenon::viewer {

using PlanDocument = io::PlanDocument;
using PlannedOperation = io::PlannedOperation;
using PlannedInput = io::PlannedInput;
using PlannedPair = io::PlannedPair;

// Reads a plan file; throws InputError naming the file and the entry at fault.
inline PlanDocument read_plan(const std::string& path) { return io::read_plan_file(path); }

// SHA-256 of a file's bytes, lowercase hex: how a plan names the exact problem file it was made for.
inline std::string file_sha256(const std::string& path) { return io::sha256_of_file(path); }

// Writes a file through a temporary beside it, so that an interrupted write leaves no half page.
inline void write_file(const std::string& path, const std::string& contents) {
  io::write_file_atomically(path, contents);
}

}  // namespace tenon::viewer
