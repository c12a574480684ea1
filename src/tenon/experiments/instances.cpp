#include "tenon/experiments/instances.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "tenon/core/error.h"
#include "tenon/io/problem_text.h"
#include "tenon/io/problem_writer.h"
#include "tenon/robot/registry.h"
#include "tenon/scene/problem_builder.h"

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

constexpr double kMaxGripperOpening = 0.023;  // m, the youBot's standard fingers

// A length rounded to 6 decimals (1 µm), as a reader gets it back from that text: the files stay
// short, and the instances are the ones their files have always described.
double rounded(double value) {
  if (std::abs(value) < 5e-7) return 0.0;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6f", value);
  return std::strtod(buffer, nullptr);
}

Pose placed_at(const Vec3& position, const Vec3& rpy_deg = Vec3::Zero()) {
  const Vec3 xyz(rounded(position.x()), rounded(position.y()), rounded(position.z()));
  const Mat3 rotation =
      rpy_deg == Vec3::Zero() ? Mat3::Identity() : io::problem_text::rotation_from_rpy_deg(rpy_deg);
  return make_pose(xyz, rotation);
}

// A panel standing in a plane, by its thin axis: flat (thin along z) needs no rotation; thin along
// x is the flat panel turned 90 degrees about y.
const Vec3 kFlat(0, 0, 0);
const Vec3 kThinAlongX(0, 90, 0);

struct PlacedPanel {
  std::string name;
  Vec3 position;  // in the structure's frame
  Vec3 rpy_deg;
};

// One assembly operation: the structure so far (unless first) and the new panels, with the
// output frame placed so that `anchor` (a point in the structure frame) lands at `work` in the
// world.
struct Step {
  std::string name;
  std::string output;
  std::string previous;  // empty for the first
  std::vector<PlacedPanel> panels;
  Vec3 anchor;
  Vec3 work;
};

// Builds the parts, the pick stands and the pick operations shared by both families, then the
// assembly operations, in the order of the problem files: picks first, then the steps.
class PanelProblem {
 public:
  PanelProblem(const std::string& name, int robots, const scene::Discretization& discretization)
      : builder_(name) {
    const robot::RobotModelOptions options{
        {.name = "max_gripper_opening", .value = kMaxGripperOpening}};
    builder_.set_team({.model = robot::default_robot_registry().make("youbot", options),
                       .model_name = "youbot",
                       .count = robots,
                       .options = options});
    builder_.set_discretization(discretization);
  }

  void add_part(const std::string& name) { parts_.push_back(name); }
  void add_step(Step step) { steps_.push_back(std::move(step)); }

  scene::Problem build() {
    const geometry::Primitive square{
        geometry::Box{Vec3(rounded(kSide), rounded(kSide), rounded(kThickness))}, Pose::Identity(),
        ""};
    for (const std::string& part : parts_) builder_.add_part({.name = part, .shape = {{square}}});
    add_stands();
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      const Vec3 at = station(i);
      builder_.add_pick({.name = "pick_" + parts_[i],
                         .part = parts_[i],
                         .X_WP = placed_at({at.x(), at.y(), kStandHeight + kThickness / 2})});
    }
    for (const Step& step : steps_) add_assembly_operation(step);
    return builder_.build();
  }

 private:
  // One obstacle per row of stations: the posts the panels lie on.
  void add_stands() {
    const std::size_t rows = (parts_.size() + kStationsPerRow - 1) / kStationsPerRow;
    const geometry::Box post{Vec3(rounded(kStandSide), rounded(kStandSide), rounded(kStandHeight))};
    for (std::size_t row = 0; row < rows; ++row) {
      scene::ObstacleSpec stands{.name = "stands_" + std::to_string(row)};
      const std::size_t end = std::min(parts_.size(), (row + 1) * kStationsPerRow);
      for (std::size_t i = row * kStationsPerRow; i < end; ++i) {
        const Vec3 at = station(i);
        stands.shape.primitives.push_back(
            {post, placed_at({at.x(), at.y(), kStandHeight / 2}), ""});
      }
      builder_.add_obstacle(std::move(stands));
    }
  }

  void add_assembly_operation(const Step& step) {
    scene::AssemblyOperationSpec op{
        .name = step.name, .output = step.output, .X_WO = placed_at(step.work - step.anchor)};
    if (!step.previous.empty()) op.inputs.push_back({.assembly = step.previous});
    for (const PlacedPanel& panel : step.panels) {
      op.inputs.push_back(
          {.assembly = panel.name, .X_OI = placed_at(panel.position, panel.rpy_deg)});
    }
    builder_.add_assembly_operation(std::move(op));
  }

  static Vec3 station(std::size_t index) {
    const auto column = static_cast<double>(index % kStationsPerRow);
    const auto row = static_cast<double>(index / kStationsPerRow);
    return {kStationSpacing * (column + 1), kFirstStationY - kStationSpacing * row, 0};
  }

  scene::ProblemBuilder builder_;
  std::vector<std::string> parts_;
  std::vector<Step> steps_;
};

void require_size(int size, int low, int high, const std::string& what) {
  if (size < low || size > high) {
    throw Error(what + " must be between " + std::to_string(low) + " and " + std::to_string(high) +
                    ", not " + std::to_string(size),
                ErrorKind::kInput);
  }
}

}  // namespace

InstanceShape stairs_shape(int steps) {
  return {steps, 2 * steps + 1, 3 * steps};
}

InstanceShape grid_shape(int n) {
  return {n * n, 4 * n * n + 1, 5 * n * n};
}

namespace {

std::string stairs_header(int steps) {
  std::ostringstream header;
  header
      << "Stairs-" << steps << " (Dogar et al., ICRA 2015, Section V-B and Fig. 8), generated by\n"
      << "`tenon generate stairs " << steps << "`; do not edit by hand.\n"
      << "\n"
      << "A staircase of " << steps
      << " steps of square panels (0.20 x 0.20 x 0.015 m), built top-down:\n"
      << "step k is riser_k standing on tread_k, below and in front of tread_(k-1). Each panel is\n"
      << "first grasped where it lies, flat on its stand (pick_*). Each assembly operation holds\n"
      << "three inputs (the staircase so far and the next riser and tread, or for the first one\n"
      << "the landing tread_0 and step 1) with the newest tread at the assembly station, the "
         "older\n"
      << "steps rising away at 45 degrees. " << stairs_shape(steps).parts << " picks and " << steps
      << " assembly operations; " << stairs_shape(steps).potential_transfers
      << " potential transfers;\nthree robots.\n"
      << "\n"
      << "Staircase frame S: x along the run (down the stairs), z up, tread_0 centred on the "
         "origin;\n"
      << "tread_k is centred at (0.2 k, 0, -0.2 k).\n";
  return header.str();
}

std::string grid_header(int n) {
  std::ostringstream header;
  header
      << "Grid-" << n << "x" << n
      << " (Dogar et al., ICRA 2015, Section V-B and Fig. 7), generated by\n"
      << "`tenon generate grid " << n << "`; do not edit by hand.\n"
      << "\n"
      << "A " << n << " x " << n
      << " grid of cells in the vertical x-z plane, like a rack of pigeonholes\n"
      << "open toward -y and +y. A cell is a square tube of four square panels (0.20 x 0.20 x "
         "0.015 m)\n"
      << "in a pinwheel, 0.215 m on the outside; neighbouring cells are 0.04 m apart. Each panel "
         "is\n"
      << "first grasped where it lies, flat on its stand (pick_*). The first assembly operation\n"
      << "joins cell (0,0)'s walls with an anchor plate on its back that sticks out past the "
         "grid's\n"
      << "corner; every later one joins the grid so far with the four walls of the next cell: "
         "five\n"
      << "robots per operation. Rows are built top-down, alternating direction, and every "
         "operation\n"
      << "holds its new cell at the assembly station with the rest of the grid above or beside "
         "it.\n"
      << grid_shape(n).parts << " picks and " << n * n << " assembly operations; "
      << grid_shape(n).potential_transfers << " potential transfers; five robots.\n"
      << "\n"
      << "Grid frame G: x along a row, z up; cell (r, c) is centred at (0.255 c, 0, -0.255 r).\n";
  return header.str();
}

PlacedPanel tread(int k) {
  return {"tread_" + std::to_string(k), Vec3(kSide * k, 0, -kSide * k), kFlat};
}

// Riser k stands on the back of tread k, its face against the front edge of tread k-1 and its top
// flush with that tread's top face.
PlacedPanel riser(int k) {
  const double s = kSide;
  const double t = kThickness;
  return {"riser_" + std::to_string(k),
          Vec3(s * (k - 1) + s / 2 + t / 2, 0, -s * k + t / 2 + s / 2), kThinAlongX};
}

// Grid cells: a pinwheel tube of four squares is (s + t) on the outside.
constexpr double kCellOutside = kSide + kThickness;
constexpr double kCellPitch = kCellOutside + kGridJoint;

std::string cell_name(int row, int column) {
  return std::to_string(row) + std::to_string(column);
}

Vec3 cell_centre(int row, int column) {
  return Vec3(kCellPitch * column, 0, -kCellPitch * row);
}

// Each wall covers one corner of the tube and butts against the next one's inner face.
std::vector<PlacedPanel> cell_walls(int row, int column) {
  const Vec3 c = cell_centre(row, column);
  const std::string id = cell_name(row, column);
  const double t = kThickness;
  const double outer = kCellOutside;
  return {
      {"top_" + id, Vec3(c.x() - t / 2, 0, c.z() + outer / 2 - t / 2), kFlat},
      {"right_" + id, Vec3(c.x() + outer / 2 - t / 2, 0, c.z() + t / 2), kThinAlongX},
      {"bottom_" + id, Vec3(c.x() + t / 2, 0, c.z() - outer / 2 + t / 2), kFlat},
      {"left_" + id, Vec3(c.x() - outer / 2 + t / 2, 0, c.z() - t / 2), kThinAlongX},
  };
}

// Build order: row by row from the top, each row in the opposite direction of the last.
std::vector<std::pair<int, int>> cell_order(int n) {
  std::vector<std::pair<int, int>> order;
  for (int row = 0; row < n; ++row) {
    for (int i = 0; i < n; ++i) order.emplace_back(row, row % 2 == 0 ? i : n - 1 - i);
  }
  return order;
}

}  // namespace

Instance stairs_instance(int steps) {
  require_size(steps, 1, 60, "the number of steps");
  PanelProblem problem(instance_name("stairs", steps), 3, scene::Discretization{});
  problem.add_part("tread_0");
  for (int k = 1; k <= steps; ++k) {
    problem.add_part("riser_" + std::to_string(k));
    problem.add_part("tread_" + std::to_string(k));
  }
  // Step k: the staircase so far + riser_k + tread_k, tread_k at the assembly station.
  for (int k = 1; k <= steps; ++k) {
    Step step{.name = "step_" + std::to_string(k),
              .output = "stairs_" + std::to_string(k),
              .previous = k == 1 ? "" : "stairs_" + std::to_string(k - 1),
              .panels = {},
              .anchor = tread(k).position,
              .work = Vec3(0, 0, kStairsWorkHeight)};
    if (k == 1) step.panels.push_back(tread(0));
    step.panels.push_back(riser(k));
    step.panels.push_back(tread(k));
    problem.add_step(std::move(step));
  }
  return {problem.build(), stairs_header(steps)};
}

Instance grid_instance(int n) {
  require_size(n, 1, 6, "the grid size");
  // Five robots per operation make backtracking on the all-regrasps plan the bottleneck; a coarser
  // sampling than the default keeps each cell's search to seconds (docs/results.md).
  const scene::Discretization coarse{.base_distance_step = 0.06,
                                     .base_yaw_step = io::problem_text::radians_from_degrees(30),
                                     .grasp_step = 0.03};
  PanelProblem problem(instance_name("grid", n), 5, coarse);
  // The anchor plate: on the back of cell (0,0), shifted up and outward by half a square so two of
  // its edges stand free of the grid.
  const double s = kSide;
  const PlacedPanel anchor{"anchor", Vec3(-s / 2, s / 2 + kThickness / 2, s / 2), Vec3(90, 0, 0)};
  problem.add_part(anchor.name);
  for (const auto& [row, column] : cell_order(n)) {
    for (const PlacedPanel& wall : cell_walls(row, column)) problem.add_part(wall.name);
  }
  // Cell (r, c): the grid so far + the cell's four walls, the new cell at the assembly station.
  std::string previous;
  for (const auto& [row, column] : cell_order(n)) {
    Step step{.name = "cell_" + cell_name(row, column),
              .output = "grid_" + cell_name(row, column),
              .previous = previous,
              .panels = cell_walls(row, column),
              .anchor = cell_centre(row, column),
              .work = Vec3(0, 0, kGridWorkHeight)};
    if (previous.empty()) step.panels.insert(step.panels.begin(), anchor);
    previous = step.output;
    problem.add_step(std::move(step));
  }
  return {problem.build(), grid_header(n)};
}

Instance make_instance(const std::string& kind, int size) {
  if (kind == "stairs") return stairs_instance(size);
  if (kind == "grid") return grid_instance(size);
  throw Error("the instance kind must be stairs or grid, not '" + kind + "'", ErrorKind::kInput);
}

std::string instance_yaml(const Instance& instance) {
  return io::to_yaml(instance.problem, {.header = instance.header});
}

std::string generate_problem(const std::string& kind, int size) {
  return instance_yaml(make_instance(kind, size));
}

std::string instance_name(const std::string& kind, int size) {
  if (kind == "grid") return "grid-" + std::to_string(size) + "x" + std::to_string(size);
  return kind + "-" + std::to_string(size);
}

std::vector<std::pair<std::string, int>> table_one_instances() {
  return {{"stairs", 4}, {"stairs", 9}, {"stairs", 16}, {"stairs", 25}, {"grid", 2}, {"grid", 3}};
}

}  // namespace tenon::experiments
