#include "tenon/experiments/instances.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "tenon/core/error.h"

namespace tenon::experiments {
namespace {

// The one part of both problem families.
constexpr double kSide = 0.20;        // m, edge of the square
constexpr double kThickness = 0.015;  // m, what the gripper closes on

// Pick stands: a small post under the panel's centre, so every edge overhangs by 60 mm and both
// fingers fit around it. Stations are 1.5 m apart, ten to a row, far from the assembly station.
constexpr double kStandSide = 0.08;
constexpr double kStandHeight = 0.16;
constexpr double kStationSpacing = 1.5;
constexpr int kStationsPerRow = 10;
constexpr double kFirstStationY = -3.0;

// Where the newest part of the structure is held during an assembly operation (world z of its
// centre). The older part of the structure rises away from it, above the robots.
constexpr double kStairsWorkHeight = 0.25;
constexpr double kGridWorkHeight = 0.33;
// Space between neighbouring grid cells, wide enough for a finger and its clearance.
constexpr double kGridJoint = 0.04;
constexpr const char* kGridDiscretization =
    "{base_distance_step: 0.06, base_yaw_step_deg: 30, grasp_step: 0.03}";

// Fixed-point text for a length or angle: at most 6 decimals, no trailing zeros, no "-0". The
// same number always prints the same, so generation is byte-for-byte deterministic.
std::string number(double value) {
  if (std::abs(value) < 5e-7) return "0";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6f", value);
  std::string text = buffer;
  while (!text.empty() && text.back() == '0') text.pop_back();
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

std::string xyz(const Vec3& v) {
  std::ostringstream text;
  text << '[' << number(v.x) << ", " << number(v.y) << ", " << number(v.z) << ']';
  return text.str();
}

// A pose map, with the rotation only when there is one.
std::string pose(const Vec3& v, const Vec3& rpy_deg = {}) {
  std::ostringstream text;
  text << "{xyz: " << xyz(v);
  if (rpy_deg.x != 0 || rpy_deg.y != 0 || rpy_deg.z != 0) text << ", rpy_deg: " << xyz(rpy_deg);
  text << '}';
  return text.str();
}

// A panel standing in a plane, by its thin axis: flat (thin along z) needs no rotation; thin along
// x is the flat panel turned 90 degrees about y.
const Vec3 kFlat{0, 0, 0};
const Vec3 kThinAlongX{0, 90, 0};

struct PlacedPanel {
  std::string name;
  Vec3 position;  // in the structure's frame
  Vec3 rpy_deg;
};

// Writes the parts, the pick stands and the pick operations shared by both families.
class ProblemWriter {
 public:
  ProblemWriter(const std::string& name, const std::string& header, int robots,
                const std::string& discretization) {
    out_ << header;
    out_ << "tenon: 1\n";
    out_ << "name: " << name << "\n";
    out_ << "robots: {model: youbot, count: " << robots << ", max_gripper_opening: 0.023}\n";
    out_ << "floor: {height: 0.0}\n";
    if (!discretization.empty()) out_ << "discretization: " << discretization << "\n";
  }

  void add_part(const std::string& name) { parts_.push_back(name); }

  std::string finish(const std::string& assembly_operations) {
    std::ostringstream text;
    text << out_.str() << "\nparts:\n";
    text << "  - name: " << parts_.front() << "\n";
    text << "    shapes: &square\n";
    text << "      - {box: " << xyz({kSide, kSide, kThickness}) << "}\n";
    for (std::size_t i = 1; i < parts_.size(); ++i) {
      text << "  - {name: " << parts_[i] << ", shapes: *square}\n";
    }

    // One obstacle per row of stations: the posts the panels lie on.
    text << "\nobstacles:\n";
    const std::size_t rows = (parts_.size() + kStationsPerRow - 1) / kStationsPerRow;
    for (std::size_t row = 0; row < rows; ++row) {
      text << "  - name: stands_" << row << "\n    shapes:\n";
      for (std::size_t i = row * kStationsPerRow; i < std::min(parts_.size(), (row + 1) * kStationsPerRow); ++i) {
        const Vec3 at = station(i);
        text << "      - {box: " << xyz({kStandSide, kStandSide, kStandHeight})
             << ", pose: " << pose({at.x, at.y, kStandHeight / 2}) << "}\n";
      }
    }

    text << "\noperations:\n";
    text << "  # Each panel grasped where it lies, flat on its stand.\n";
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      const Vec3 at = station(i);
      text << "  - {name: pick_" << parts_[i] << ", pick: " << parts_[i]
           << ", pose: " << pose({at.x, at.y, kStandHeight + kThickness / 2}) << "}\n";
    }
    text << assembly_operations;
    return text.str();
  }

 private:
  static Vec3 station(std::size_t index) {
    const auto column = static_cast<double>(index % kStationsPerRow);
    const auto row = static_cast<double>(index / kStationsPerRow);
    return {kStationSpacing * (column + 1), kFirstStationY - kStationSpacing * row, 0};
  }

  std::ostringstream out_;
  std::vector<std::string> parts_;
};

// One assembly operation: the structure so far (unless first) and the new panels, with the
// output frame placed so that `anchor` (a point in the structure frame) lands at `work` in the
// world.
std::string assembly_operation(const std::string& name, const std::string& output,
                               const std::string& previous, const std::vector<PlacedPanel>& panels,
                               const Vec3& anchor, const Vec3& work) {
  std::ostringstream text;
  text << "  - name: " << name << "\n";
  text << "    output: " << output << "\n";
  text << "    pose: " << pose({work.x - anchor.x, work.y - anchor.y, work.z - anchor.z}) << "\n";
  text << "    inputs:\n";
  if (!previous.empty()) text << "      - {assembly: " << previous << "}\n";
  for (const auto& panel : panels) {
    text << "      - {assembly: " << panel.name << ", pose: " << pose(panel.position, panel.rpy_deg)
         << "}\n";
  }
  return text.str();
}

void require_size(int size, int low, int high, const std::string& what) {
  if (size < low || size > high) {
    throw Error(what + " must be between " + std::to_string(low) + " and " + std::to_string(high) +
                    ", not " + std::to_string(size),
                ExitCode::kInvalidInput);
  }
}

}  // namespace

InstanceShape stairs_shape(int steps) {
  return {steps, 2 * steps + 1, 3 * steps};
}

InstanceShape grid_shape(int n) {
  return {n * n, 4 * n * n + 1, 5 * n * n};
}

std::string stairs_problem(int steps) {
  require_size(steps, 1, 40, "the number of steps");
  const std::string name = instance_name("stairs", steps);
  std::ostringstream header;
  header << "# Stairs-" << steps << " (Dogar et al., ICRA 2015, Section V-B and Fig. 8), generated by\n"
         << "# `tenon generate stairs " << steps << "`; do not edit by hand.\n"
         << "#\n"
         << "# A staircase of " << steps << " steps of square panels (0.20 x 0.20 x 0.015 m), built top-down:\n"
         << "# step k is riser_k standing on tread_k, below and in front of tread_(k-1). Each assembly\n"
         << "# operation holds three inputs (the staircase so far and the next riser and tread, or for\n"
         << "# the first one the landing tread_0 and step 1) with the newest tread at the assembly\n"
         << "# station, the older steps rising away at 45 degrees. " << stairs_shape(steps).parts
         << " picks and " << steps << " assembly operations;\n"
         << "# " << stairs_shape(steps).potential_transfers << " potential transfers; three robots.\n"
         << "#\n"
         << "# Staircase frame S: x along the run (down the stairs), z up, tread_0 centred on the origin;\n"
         << "# tread_k is centred at (0.2 k, 0, -0.2 k).\n";
  ProblemWriter writer(name, header.str(), 3, "");

  const double s = kSide;
  const double t = kThickness;
  auto tread = [&](int k) {
    return PlacedPanel{"tread_" + std::to_string(k), {s * k, 0, -s * k}, kFlat};
  };
  // Riser k stands on the back of tread k, its face against the front edge of tread k-1 and its
  // top flush with that tread's top face.
  auto riser = [&](int k) {
    return PlacedPanel{"riser_" + std::to_string(k),
                       {s * (k - 1) + s / 2 + t / 2, 0, -s * k + t / 2 + s / 2},
                       kThinAlongX};
  };

  writer.add_part("tread_0");
  for (int k = 1; k <= steps; ++k) {
    writer.add_part("riser_" + std::to_string(k));
    writer.add_part("tread_" + std::to_string(k));
  }

  std::ostringstream operations;
  operations << "\n  # Step k: the staircase so far + riser_k + tread_k, tread_k at the assembly station.\n";
  const Vec3 work{0, 0, kStairsWorkHeight};
  for (int k = 1; k <= steps; ++k) {
    std::vector<PlacedPanel> panels;
    if (k == 1) panels.push_back(tread(0));
    panels.push_back(riser(k));
    panels.push_back(tread(k));
    const std::string previous = k == 1 ? "" : "stairs_" + std::to_string(k - 1);
    operations << assembly_operation("step_" + std::to_string(k), "stairs_" + std::to_string(k),
                                     previous, panels, tread(k).position, work);
  }
  return writer.finish(operations.str());
}

std::string grid_problem(int n) {
  require_size(n, 1, 6, "the grid size");
  const std::string name = instance_name("grid", n);
  const double s = kSide;
  const double t = kThickness;
  const double outer = s + t;  // a pinwheel tube of four squares is (s + t) on the outside
  const double pitch = outer + kGridJoint;

  std::ostringstream header;
  header << "# Grid-" << n << "x" << n << " (Dogar et al., ICRA 2015, Section V-B and Fig. 7), generated by\n"
         << "# `tenon generate grid " << n << "`; do not edit by hand.\n"
         << "#\n"
         << "# An " << n << " x " << n << " grid of cells in the vertical x-z plane, like a rack of pigeonholes\n"
         << "# open toward -y and +y. A cell is a square tube of four square panels (0.20 x 0.20 x 0.015 m)\n"
         << "# in a pinwheel, 0.215 m on the outside; neighbouring cells are 0.04 m apart. The first\n"
         << "# operation joins cell (0,0)'s walls with an anchor plate on its back that sticks out past\n"
         << "# the grid's corner; every later one joins the grid so far with the four walls of the next\n"
         << "# cell: five robots per operation. Rows are built top-down, alternating direction, and every\n"
         << "# operation holds its new cell at the assembly station with the rest of the grid above or\n"
         << "# beside it. " << grid_shape(n).parts << " picks and " << n * n << " assembly operations; "
         << grid_shape(n).potential_transfers << " potential transfers; five robots.\n"
         << "#\n"
         << "# Grid frame G: x along a row, z up; cell (r, c) is centred at (0.255 c, 0, -0.255 r).\n";
  // Five robots per operation make backtracking on the all-regrasps plan the bottleneck; a coarser
  // sampling than the default keeps each cell's search to seconds (docs/results.md).
  ProblemWriter writer(name, header.str(), 5, kGridDiscretization);

  // Build order: row by row from the top, each row in the opposite direction of the last.
  std::vector<std::pair<int, int>> order;
  for (int row = 0; row < n; ++row) {
    for (int i = 0; i < n; ++i) order.emplace_back(row, row % 2 == 0 ? i : n - 1 - i);
  }
  auto cell_name = [](int row, int column) {
    return std::to_string(row) + std::to_string(column);
  };
  auto centre = [&](int row, int column) { return Vec3{pitch * column, 0, -pitch * row}; };
  auto walls = [&](int row, int column) {
    const Vec3 c = centre(row, column);
    const std::string id = cell_name(row, column);
    // Each wall covers one corner of the tube and butts against the next one's inner face.
    return std::vector<PlacedPanel>{
        {"top_" + id, {c.x - t / 2, 0, c.z + outer / 2 - t / 2}, kFlat},
        {"right_" + id, {c.x + outer / 2 - t / 2, 0, c.z + t / 2}, kThinAlongX},
        {"bottom_" + id, {c.x + t / 2, 0, c.z - outer / 2 + t / 2}, kFlat},
        {"left_" + id, {c.x - outer / 2 + t / 2, 0, c.z - t / 2}, kThinAlongX},
    };
  };
  // The anchor plate: on the back of cell (0,0), shifted up and outward by half a square so two of
  // its edges stand free of the grid.
  const PlacedPanel anchor{"anchor", {-s / 2, s / 2 + t / 2, s / 2}, Vec3{90, 0, 0}};

  writer.add_part(anchor.name);
  for (const auto& [row, column] : order) {
    for (const auto& wall : walls(row, column)) writer.add_part(wall.name);
  }

  std::ostringstream operations;
  operations << "\n  # Cell (r, c): the grid so far + the cell's four walls, the new cell at the assembly station.\n";
  const Vec3 work{0, 0, kGridWorkHeight};
  std::string previous;
  for (const auto& [row, column] : order) {
    std::vector<PlacedPanel> panels = walls(row, column);
    if (previous.empty()) panels.insert(panels.begin(), anchor);
    const std::string output = "grid_" + cell_name(row, column);
    operations << assembly_operation("cell_" + cell_name(row, column), output, previous, panels,
                                     centre(row, column), work);
    previous = output;
  }
  return writer.finish(operations.str());
}

std::string generate_problem(const std::string& kind, int size) {
  if (kind == "stairs") return stairs_problem(size);
  if (kind == "grid") return grid_problem(size);
  throw Error("the instance kind must be stairs or grid, not '" + kind + "'", ExitCode::kInvalidInput);
}

std::string instance_name(const std::string& kind, int size) {
  if (kind == "grid") return "grid-" + std::to_string(size) + "x" + std::to_string(size);
  return kind + "-" + std::to_string(size);
}

std::vector<std::pair<std::string, int>> table_one_instances() {
  return {{"stairs", 4}, {"stairs", 9}, {"stairs", 16}, {"stairs", 25}, {"grid", 2}, {"grid", 3}};
}

}  // namespace tenon::experiments
