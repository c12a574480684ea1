#pragma once

#include <string>

#include "tenon/scene/problem.h"

namespace tenon::io {

struct ProblemWriterOptions {
  // A comment block written before everything else, each line as "# line" ("#" when empty): what
  // the problem is and how it was made. Empty: none.
  std::string header;
};

// The problem as problem file text (docs/problem-format.md) that load_problem_from_string reads
// back into an equal problem: the same parts, shapes, explicit grasps, obstacles, operations in
// the same order, robot team with its options as given, floor and discretization.
//   - Every operation is written in the problem's order, which already has inputs first, so
//     reading keeps it.
//   - Explicit grasps are written; generated ones are not (reading generates them again).
//   - A mesh is written by the file it was read from (Part::mesh_files, relative as given: write
//     the text next to the file it came from) and its scale; a mesh without one throws Error.
//   - Numbers are written in the shortest form that reads back to the same double.
//   - A rotation is written as rpy_deg, rpy or quaternion, whichever first reads back to the same
//     matrix bit for bit. One is found for every rotation read from rpy_deg text (any angles, up
//     to 12 decimals), from rpy text with |pitch| <= pi/2, and for rot_x/y/z of any angle. Other
//     rotations (some quaternions, products of rotations made in code) may have no exact text;
//     the closest is written, within 1e-15 in every matrix entry.
std::string to_yaml(const scene::Problem& problem, const ProblemWriterOptions& options = {});

}  // namespace tenon::io
