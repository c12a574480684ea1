#pragma once

#include <string>

#include "tenon/scene/problem.h"

namespace tenon::io {

// The problem file format (version 1) is specified in docs/problem-format.md.

// Reads a problem file. Mesh files are resolved relative to the problem file's folder. Throws
// tenon::InputError (exit code kInvalidInput) with the file, line and column of the offending
// entry for anything that does not make sense; nothing is written.
scene::Problem load_problem(const std::string& path);

// The same for problem text held in memory; `name` stands for the file in messages and in
// Problem::source_file, and mesh paths are resolved relative to its folder (the current folder
// when it has none).
scene::Problem load_problem_from_string(const std::string& text, const std::string& name);

}  // namespace tenon::io
