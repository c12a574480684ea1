#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tenon/scene/problem.h"

namespace tenon::experiments {

// The scalability instances of Section V-B (Dogar et al., ICRA 2015), at KUKA youBot scale, built
// with scene::ProblemBuilder and written as problem files (docs/problem-format.md) by
// io::to_yaml. Both are built from one kind of part: a square panel 0.20 x 0.20 x 0.015 m whose
// 15 mm thickness the gripper (23 mm) closes on. Every part is first grasped where it lies on a
// pick stand (a pick operation, as in the chair), then held in the assembly operations. The
// structure and its counts are described in docs/results.md. Lengths are rounded to 1 µm, so the
// written files stay short and read back to the same numbers.

// A generated problem and the comment its problem file opens with (what it is, how it was made).
struct Instance {
  scene::Problem problem;
  std::string header;
};

struct InstanceShape {
  int assembly_operations = 0;
  int parts = 0;
  int potential_transfers = 0;  // sequential pairs: one per part pick, one per structure hand-on
};

// Stairs-N (Fig. 8): a staircase of N steps built top-down. Step k is a riser and the tread it
// stands on. The first assembly operation joins the top landing tread with the first step's riser
// and tread; each later one joins the staircase so far with the next riser and tread: three
// robots per operation, 3N potential transfers.
Instance stairs_instance(int steps);
InstanceShape stairs_shape(int steps);

// Grid-NxN (Fig. 7): an N x N grid of cells in a vertical plane, like a rack of pigeonholes. A cell
// is a square tube of four panels in a pinwheel; neighbouring cells stand 40 mm apart (the joint),
// which leaves room for fingers between them. The first operation joins the first cell's four
// walls with an anchor plate on its back; each later one joins the grid so far with the four walls
// of the next cell: five robots per operation, 5N^2 potential transfers. Rows are built top-down
// and each row in the opposite direction of the last, so every new cell is at the bottom of the
// structure and next to the cell built before it.
Instance grid_instance(int n);
InstanceShape grid_shape(int n);

// "stairs" or "grid" with its size; throws Error (invalid input) naming the choices otherwise.
Instance make_instance(const std::string& kind, int size);

// The problem file of an instance: its header as comment lines, then the problem.
std::string instance_yaml(const Instance& instance);

// make_instance written as a problem file: what `tenon generate` prints and examples/ holds.
std::string generate_problem(const std::string& kind, int size);

// The instance name used in file names and tables: "stairs-4", "grid-2x2".
std::string instance_name(const std::string& kind, int size);

// The Table I instances, in the paper's order, as (kind, size).
std::vector<std::pair<std::string, int>> table_one_instances();

}  // namespace tenon::experiments
