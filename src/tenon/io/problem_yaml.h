#pragma once

#include <string>

#include "tenon/robot/registry.h"
#include "tenon/scene/problem.h"

namespace tenon::io {

// The problem file format (version 1) is specified in docs/problem-format.md.

// Reads a problem file. Mesh files are resolved relative to the problem file's folder; the robot
// model is made by `robots` from its name and options. The reader only parses: the modelling
// (order, links, grasps, invariants) is scene::ProblemBuilder's, whose errors point at the file's
// entries. Throws tenon::InputError (exit code kInvalidInput) with the file, line and column of
// the offending entry for anything that does not make sense, including a file above 2 MiB (refused
// before parsing), a second YAML document and text that is not UTF-8; nothing is written.
scene::Problem load_problem(const std::string& path,
                            const robot::RobotRegistry& robots = robot::default_robot_registry());
// The same with some steps of the file's discretization replaced (before grasps are generated).
scene::Problem load_problem(const std::string& path, const scene::ResolutionOverride& resolution,
                            const robot::RobotRegistry& robots = robot::default_robot_registry());

// The same for problem text held in memory; `name` stands for the file in messages and in
// Problem::source_file, and mesh paths are resolved relative to its folder (the current folder
// when it has none).
scene::Problem load_problem_from_string(
    const std::string& text, const std::string& name,
    const robot::RobotRegistry& robots = robot::default_robot_registry());

}  // namespace tenon::io
