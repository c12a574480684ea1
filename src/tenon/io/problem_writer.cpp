#include "tenon/io/problem_writer.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <system_error>

#include "tenon/core/error.h"
#include "tenon/io/problem_text.h"

namespace tenon::io {
namespace {

// ---- Scalars

// The shortest text that reads back to the same double.
std::string number(double value) {
  std::array<char, 32> text{};
  const auto [end, error] = std::to_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc()) throw Error("cannot write the number " + std::to_string(value));
  return std::string(text.data(), end);
}

double parse_number(const std::string& text) {
  double value = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), value);
  return value;
}

// value rounded to `decimals` places, as a reader would get it back from that text.
double rounded(double value, int decimals) {
  std::array<char, 400> text{};
  std::snprintf(text.data(), text.size(), "%.*f", decimals, value);
  return parse_number(text.data());
}

bool is_plain_char(char c, bool first) {
  const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  const bool digit = c >= '0' && c <= '9';
  return first ? letter || c == '.' || c == '/'
               : letter || digit || c == '.' || c == '-' || c == '/';
}

// Words a YAML reader could take for something other than text.
bool is_special_word(const std::string& text) {
  static const char* const kWords[] = {
      "y",    "Y",    "yes",   "Yes",   "YES",   "n",    "N",    "no",   "No",   "NO",  "true",
      "True", "TRUE", "false", "False", "FALSE", "on",   "On",   "ON",   "off",  "Off", "OFF",
      "null", "Null", "NULL",  ".inf",  ".Inf",  ".INF", ".nan", ".NaN", ".NAN", "."};
  for (const char* word : kWords) {
    if (text == word) return true;
  }
  return false;
}

// A name or a path: plain when it cannot be mistaken for anything else, else double-quoted.
std::string text(const std::string& value) {
  bool plain = !value.empty() && !is_special_word(value);
  for (std::size_t i = 0; i < value.size() && plain; ++i) plain = is_plain_char(value[i], i == 0);
  if (plain) return value;
  std::string quoted = "\"";
  for (const char c : value) {
    if (c == '"' || c == '\\') {
      quoted += '\\';
      quoted += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\x%02x", static_cast<unsigned>(c));
      quoted += escape;
    } else {
      quoted += c;
    }
  }
  return quoted + "\"";
}

template <typename Vector>
std::string list(const Vector& values, int count) {
  std::string written = "[";
  for (int i = 0; i < count; ++i) written += (i == 0 ? "" : ", ") + number(values[i]);
  return written + "]";
}

// ---- Rotations: the first text that reads back to the same matrix

using Angles = std::array<double, 3>;  // roll, pitch, yaw
using Wxyz = std::array<double, 4>;    // a quaternion as the file writes it

Mat3 from_rpy(const Angles& rpy) {
  return problem_text::rotation_from_rpy(Vec3(rpy[0], rpy[1], rpy[2]));
}

Mat3 from_rpy_deg(const Angles& rpy_deg) {
  return problem_text::rotation_from_rpy_deg(Vec3(rpy_deg[0], rpy_deg[1], rpy_deg[2]));
}

Mat3 from_wxyz(const Wxyz& c) {
  const Quat q(c[0], c[1], c[2], c[3]);
  if (std::abs(q.norm() - 1.0) > 1e-6) return Mat3::Constant(std::nan(""));  // a reader refuses it
  return problem_text::rotation_from_quaternion(q);
}

// Both roll-pitch-yaw triples of R = Rz(yaw) Ry(pitch) Rx(roll): the one with |pitch| <= pi/2
// and (roll + pi, pi - pitch, yaw + pi). At pitch +-pi/2 exactly the yaw is taken as 0. Adding
// 0.0 turns -0 into 0, which reads better and gives the same matrix.
std::array<Angles, 2> rpy_branches(const Mat3& R) {
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cos_pitch) + 0.0;
  const bool upright = cos_pitch == 0.0;
  const double roll =
      (upright ? std::atan2(-R(1, 2), R(1, 1)) : std::atan2(R(2, 1), R(2, 2))) + 0.0;
  const double yaw = upright ? 0.0 : std::atan2(R(1, 0), R(0, 0)) + 0.0;
  // One subtraction each (no wrapping afterwards), so the second branch loses no more precision.
  const auto half_turn = [](double angle) { return angle > 0.0 ? angle - kPi : angle + kPi; };
  return {Angles{roll, pitch, yaw},
          Angles{half_turn(roll), (pitch > 0.0 ? kPi : -kPi) - pitch, half_turn(yaw)}};
}

// The branch in degrees rounded to the fewest decimals (up to 12) that still gives R, each angle
// also tried a turn up or down (a file may say 270 where the branch says -90).
std::optional<Angles> exact_degrees(const Angles& rpy, const Mat3& R) {
  constexpr std::array<double, 3> kTurns{0.0, 360.0, -360.0};
  for (int decimals = 0; decimals <= 12; ++decimals) {
    for (int combo = 0; combo < 27; ++combo) {
      const std::array<double, 3> turns{kTurns[combo % 3], kTurns[combo / 3 % 3],
                                        kTurns[combo / 9]};
      Angles candidate;
      for (int i = 0; i < 3; ++i)
        candidate[i] = rounded(rpy[i] * (180.0 / kPi) + turns[i], decimals);
      if (from_rpy_deg(candidate) == R) return candidate;
    }
  }
  return std::nullopt;
}

// The value `steps` units in the last place away.
double ulps_away(double value, int steps) {
  for (int s = 0; s < std::abs(steps); ++s)
    value = std::nextafter(value, steps > 0 ? 1e300 : -1e300);
  return value;
}

// The components themselves, or the closest combination of neighbours up to `reach` units in the
// last place away, that gives R.
template <std::size_t N, typename Rotation>
std::optional<std::array<double, N>> nearest_exact(const std::array<double, N>& base, int reach,
                                                   const Mat3& R, Rotation rotation) {
  const int width = 2 * reach + 1;
  int combos = 1;
  for (std::size_t i = 0; i < N; ++i) combos *= width;
  for (int combo = 0; combo < combos; ++combo) {
    std::array<double, N> candidate = base;
    int rest = combo;
    for (std::size_t i = 0; i < N; ++i, rest /= width) {
      const int digit = rest % width;  // 0, 1, 2, 3, 4 -> 0, +1, -1, +2, -2 units
      candidate[i] = ulps_away(base[i], (digit + 1) / 2 * (digit % 2 == 1 ? 1 : -1));
    }
    if (rotation(candidate) == R) return candidate;
  }
  return std::nullopt;
}

std::optional<Wxyz> exact_quaternion(const Mat3& R) {
  const Quat q(R);
  const Wxyz wxyz{q.w(), q.x(), q.y(), q.z()};
  for (int decimals = 0; decimals <= 12; ++decimals) {
    Wxyz candidate;
    for (int i = 0; i < 4; ++i) candidate[i] = rounded(wxyz[i], decimals);
    if (from_wxyz(candidate) == R) return candidate;
  }
  return nearest_exact(wxyz, 2, R, from_wxyz);
}

// No text reads back exactly: the one of the two branches and the quaternion that comes closest.
std::string closest_rotation_text(const Mat3& R, const std::array<Angles, 2>& branches) {
  const auto error = [&](const Mat3& candidate) { return (candidate - R).cwiseAbs().maxCoeff(); };
  const Quat q(R);
  const Wxyz wxyz{q.w(), q.x(), q.y(), q.z()};
  const double quaternion_error = error(from_wxyz(wxyz));
  const Angles& rpy =
      error(from_rpy(branches[0])) <= error(from_rpy(branches[1])) ? branches[0] : branches[1];
  if (quaternion_error < error(from_rpy(rpy))) return "quaternion: " + list(wxyz, 4);
  return "rpy: " + list(rpy, 3);
}

std::string rotation_text(const Mat3& R) {
  if (R == Mat3::Identity()) return "";
  const std::array<Angles, 2> branches = rpy_branches(R);
  for (const Angles& rpy : branches) {
    if (auto degrees = exact_degrees(rpy, R)) return "rpy_deg: " + list(*degrees, 3);
  }
  for (const Angles& rpy : branches) {
    if (auto radians = nearest_exact(rpy, 2, R, from_rpy)) return "rpy: " + list(*radians, 3);
  }
  if (auto quaternion = exact_quaternion(R)) return "quaternion: " + list(*quaternion, 4);
  return closest_rotation_text(R, branches);
}

// "{xyz: [...], rpy_deg: [...]}", or empty for the identity.
std::string pose_text(const Pose& pose) {
  const Vec3 xyz = pose.translation();
  const std::string rotation = rotation_text(pose.linear());
  const bool at_origin = xyz == Vec3::Zero() && !std::signbit(xyz.x()) && !std::signbit(xyz.y()) &&
                         !std::signbit(xyz.z());
  if (at_origin && rotation.empty()) return "";
  std::string written = "{xyz: " + list(xyz, 3);
  if (!rotation.empty()) written += ", " + rotation;
  return written + "}";
}

// ", pose: {...}" when the pose is not the identity.
std::string pose_field(const Pose& pose) {
  const std::string written = pose_text(pose);
  return written.empty() ? "" : ", pose: " + written;
}

// ---- Shapes

std::string shape_kind(const geometry::Shape& shape, const std::optional<scene::MeshFile>& file,
                       const std::string& what) {
  if (const auto* box = std::get_if<geometry::Box>(&shape)) return "box: " + list(box->size, 3);
  if (const auto* cylinder = std::get_if<geometry::Cylinder>(&shape)) {
    return "cylinder: {radius: " + number(cylinder->radius) +
           ", length: " + number(cylinder->length) + "}";
  }
  if (const auto* sphere = std::get_if<geometry::Sphere>(&shape)) {
    return "sphere: {radius: " + number(sphere->radius) + "}";
  }
  if (!file) {
    throw Error("cannot write " + what + ": a mesh made in code has no file to refer to");
  }
  return "mesh: {file: " + text(file->path) +
         (file->scale == 1.0 ? "" : ", scale: " + number(file->scale)) + "}";
}

// "{name: rail, box: [...], pose: {...}}"
std::string shape_text(const geometry::Primitive& primitive,
                       const std::optional<scene::MeshFile>& file, const std::string& what) {
  std::string written = "{";
  if (!primitive.name.empty()) written += "name: " + text(primitive.name) + ", ";
  written += shape_kind(primitive.shape, file, what);
  written += pose_field(primitive.X_FS);
  return written + "}";
}

std::vector<std::string> shape_texts(const std::vector<geometry::Primitive>& primitives,
                                     const scene::MeshFiles& mesh_files, const std::string& owner) {
  std::vector<std::string> written;
  for (std::size_t index = 0; index < primitives.size(); ++index) {
    written.push_back(shape_text(primitives[index],
                                 index < mesh_files.size() ? mesh_files[index] : std::nullopt,
                                 "shape " + std::to_string(index + 1) + " of " + owner));
  }
  return written;
}

void write_shape_block(const std::vector<std::string>& shapes, std::ostringstream& out) {
  out << "    shapes:\n";
  for (const std::string& shape : shapes) out << "      - " << shape << "\n";
}

// ---- Sections

std::string option_value(const robot::OptionValue& value) {
  if (const double* number_value = std::get_if<double>(&value)) return number(*number_value);
  if (const bool* flag = std::get_if<bool>(&value)) return *flag ? "true" : "false";
  if (const auto* rows = std::get_if<robot::OptionRows>(&value)) {
    std::string written = "[";
    for (std::size_t r = 0; r < rows->size(); ++r) {
      written += r == 0 ? "[" : ", [";
      for (std::size_t k = 0; k < (*rows)[r].size(); ++k) {
        written += (k == 0 ? "" : ", ") + number((*rows)[r][k]);
      }
      written += "]";
    }
    return written + "]";
  }
  return text(std::get<std::string>(value));
}

// base_yaw_step in degrees when some short degree text reads back to it exactly.
std::string yaw_step_field(double radians) {
  const double degrees = radians * 180.0 / kPi;
  for (int decimals = 0; decimals <= 12; ++decimals) {
    const double candidate = rounded(degrees, decimals);
    if (problem_text::radians_from_degrees(candidate) == radians) {
      return "base_yaw_step_deg: " + number(candidate);
    }
  }
  return "base_yaw_step: " + number(radians);
}

void write_header(const std::string& header, std::ostringstream& out) {
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);)
    out << (line.empty() ? "#" : "# " + line) << "\n";
}

void write_settings(const scene::Problem& problem, std::ostringstream& out) {
  out << "tenon: " << problem_text::kFormatVersion << "\n";
  out << "name: " << text(problem.name) << "\n";
  out << "robots: {model: " << text(problem.team.model_name) << ", count: " << problem.team.count;
  for (const robot::RobotOption& option : problem.team.options.given()) {
    out << ", " << text(option.name) << ": " << option_value(option.value);
  }
  if (!problem.team.start.empty()) {
    out << ", start: [";
    for (std::size_t r = 0; r < problem.team.start.size(); ++r) {
      const PlanarPose& pose = problem.team.start[r];
      out << (r == 0 ? "" : ", ") << "{x: " << number(pose.x) << ", y: " << number(pose.y)
          << ", yaw: " << number(pose.yaw) << "}";
    }
    out << "]";
  }
  out << "}\n";
  out << "floor: {height: " << number(problem.floor_height) << "}\n";
  const scene::Discretization& d = problem.discretization;
  out << "discretization: {base_distance_step: " << number(d.base_distance_step) << ", "
      << yaw_step_field(d.base_yaw_step) << ", grasp_step: " << number(d.grasp_step);
  if (d.max_candidates != scene::Discretization{}.max_candidates) {
    out << ", max_candidates: " << number(d.max_candidates);
  }
  out << "}\n";
  if (problem.grasp_friction != scene::kDefaultGraspFriction) {
    out << "grasp_generation: {friction: " << number(problem.grasp_friction) << "}\n";
  }
}

void write_part(const scene::Part& part, std::ostringstream& out) {
  const std::string what = "part '" + part.name + "'";
  const bool explicit_grasps = !part.grasps.empty() && part.grasps.front().explicit_grasp;
  const std::vector<std::string> shapes = shape_texts(part.shape.primitives, part.mesh_files, what);
  if (shapes.size() == 1 && !explicit_grasps) {
    out << "  - {name: " << text(part.name) << ", shapes: [" << shapes[0] << "]}\n";
    return;
  }
  out << "  - name: " << text(part.name) << "\n";
  write_shape_block(shapes, out);
  if (!explicit_grasps) return;
  out << "    grasps:\n";
  for (const scene::Grasp& grasp : part.grasps) {
    const std::string pose = pose_text(grasp.X_PG);
    out << "      - {pose: " << (pose.empty() ? "{}" : pose) << "}\n";
  }
}

void write_obstacle(const scene::Obstacle& obstacle, std::ostringstream& out) {
  const std::string what = "obstacle '" + obstacle.name + "'";
  const std::vector<std::string> shapes =
      shape_texts(obstacle.body.primitives(), obstacle.mesh_files, what);
  if (shapes.size() == 1) {
    out << "  - {name: " << text(obstacle.name) << ", shapes: [" << shapes[0] << "]"
        << pose_field(obstacle.X_WB) << "}\n";
    return;
  }
  out << "  - name: " << text(obstacle.name) << "\n";
  if (const std::string pose = pose_text(obstacle.X_WB); !pose.empty()) {
    out << "    pose: " << pose << "\n";
  }
  write_shape_block(shapes, out);
}

void write_operation(const scene::Problem& problem, const scene::Operation& op,
                     std::ostringstream& out) {
  const bool is_pick = op.inputs.size() == 1 && op.inputs[0].assembly == op.output;
  if (is_pick) {
    out << "  - {name: " << text(op.name) << ", pick: " << text(problem.assembly(op.output).name)
        << pose_field(op.X_WO) << "}\n";
    return;
  }
  out << "  - name: " << text(op.name) << "\n";
  out << "    output: " << text(problem.assembly(op.output).name) << "\n";
  if (const std::string pose = pose_text(op.X_WO); !pose.empty())
    out << "    pose: " << pose << "\n";
  out << "    inputs:\n";
  for (const scene::OperationInput& input : op.inputs) {
    out << "      - {assembly: " << text(problem.assembly(input.assembly).name)
        << pose_field(input.X_OI);
    if (input.regrasp_cost) out << ", regrasp_cost: " << number(*input.regrasp_cost);
    out << "}\n";
  }
}

}  // namespace

std::string to_yaml(const scene::Problem& problem, const ProblemWriterOptions& options) {
  std::ostringstream out;
  write_header(options.header, out);
  write_settings(problem, out);
  out << "\nparts:\n";
  for (const scene::Part& part : problem.parts) write_part(part, out);
  if (!problem.obstacles.empty()) {
    out << "\nobstacles:\n";
    for (const scene::Obstacle& obstacle : problem.obstacles) write_obstacle(obstacle, out);
  }
  out << "\noperations:\n";
  for (const scene::Operation& op : problem.operations) write_operation(problem, op, out);
  return out.str();
}

}  // namespace tenon::io
