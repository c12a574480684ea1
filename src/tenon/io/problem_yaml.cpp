#include "tenon/io/problem_yaml.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "tenon/core/text.h"
#include "tenon/geometry/mesh.h"
#include "tenon/io/problem_text.h"
#include "tenon/scene/problem_builder.h"

namespace tenon::io {
namespace {

namespace fs = std::filesystem;

using problem_text::kFormatVersion;
constexpr double kUnitQuaternionTolerance = 1e-6;
// Input-size guards, so that a huge file is refused before the parser spends minutes and
// gigabytes on it (yaml-cpp takes about 0.7 s and 160 MB per MiB of a list of numbers). The
// examples are below 20 KiB and list fewer than 1000 entries.
constexpr std::size_t kMaxProblemBytes = 2u << 20;  // 2 MiB
constexpr std::size_t kMaxListEntries = 100000;

// What a YAML node holds, for "expected ...; got ..." messages.
std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Null:
      return "nothing";
    default:
      return "an undefined value";
  }
}

// Where the input is, and how to complain about it.
class Source {
 public:
  Source(std::string file, fs::path base_dir)
      : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] SourceLocation where(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();  // 0-based; -1 when unknown
    return {file_, mark.line + 1, mark.column + 1};
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const {
    throw InputError(where(node), message);
  }
  [[nodiscard]] fs::path resolve(const std::string& path) const {
    const fs::path given(path);
    return given.is_absolute() ? given : base_dir_ / given;
  }
  // A mesh file read once per problem file and scale: parts and obstacles drawn from one file
  // share its triangles, and so its collision geometry.
  [[nodiscard]] geometry::Shape mesh(const fs::path& path, double scale) const {
    auto& loaded = meshes_[{path.lexically_normal().string(), scale}];
    if (!loaded) loaded = geometry::load_mesh(path.string(), scale);
    return loaded;
  }

 private:
  std::string file_;
  fs::path base_dir_;
  mutable std::map<std::pair<std::string, double>, std::shared_ptr<const geometry::TriangleMesh>>
      meshes_;
};

void require_map(const Source& source, const YAML::Node& node, const std::string& what) {
  if (!node.IsMap()) source.fail(node, "expected a map for " + what + ", got " + describe(node));
}

// A YAML map whose keys were checked against the allowed ones.
class MapView {
 public:
  MapView(const Source& source, const YAML::Node& node, std::string what,
          std::initializer_list<const char*> allowed)
      : MapView(source, node, std::move(what),
                std::vector<std::string>(allowed.begin(), allowed.end())) {}

  MapView(const Source& source, const YAML::Node& node, std::string what,
          const std::vector<std::string>& allowed_names)
      : source_(source), node_(node), what_(std::move(what)) {
    require_map(source, node, what_);
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) {
        source.fail(key, "expected a key name in " + what_ + ", got " + describe(key));
      }
      const std::string& name = key.Scalar();
      if (std::find(allowed_names.begin(), allowed_names.end(), name) == allowed_names.end()) {
        source.fail(key, "unknown key " + in_quotes(name) + " in " + what_ +
                             "; allowed keys: " + join(allowed_names));
      }
      if (fields_.count(name) != 0) {
        source.fail(key, "duplicate key " + in_quotes(name) + " in " + what_);
      }
      fields_.emplace(name, it->second);
    }
  }

  [[nodiscard]] std::optional<YAML::Node> get(const std::string& key) const {
    const auto found = fields_.find(key);
    if (found == fields_.end()) return std::nullopt;
    return found->second;
  }
  [[nodiscard]] YAML::Node require(const std::string& key) const {
    const auto found = fields_.find(key);
    if (found == fields_.end()) {
      source_.fail(node_, "missing required field " + in_quotes(key) + " in " + what_);
    }
    return found->second;
  }
  [[nodiscard]] bool has(const std::string& key) const { return fields_.count(key) != 0; }
  [[nodiscard]] const YAML::Node& node() const { return node_; }
  [[nodiscard]] const std::string& what() const { return what_; }

 private:
  const Source& source_;
  YAML::Node node_;
  std::string what_;
  std::map<std::string, YAML::Node> fields_;
};

// Quoted YAML scalars are text, even when they spell a number.
bool is_plain_scalar(const YAML::Node& node) {
  return node.IsScalar() && node.Tag() != "!";
}

double read_number(const Source& source, const YAML::Node& node, const std::string& what) {
  double value = 0.0;
  if (!is_plain_scalar(node) || !YAML::convert<double>::decode(node, value) ||
      !std::isfinite(value)) {
    source.fail(node, "expected a number for " + what + ", got " + describe(node));
  }
  return value;
}

double read_positive(const Source& source, const YAML::Node& node, const std::string& what) {
  const double value = read_number(source, node, what);
  if (!(value > 0.0)) {
    source.fail(node, what + " must be positive, got " + number_text(value));
  }
  return value;
}

int read_positive_integer(const Source& source, const YAML::Node& node, const std::string& what) {
  long long value = 0;
  if (!is_plain_scalar(node) || !YAML::convert<long long>::decode(node, value)) {
    source.fail(node, "expected a whole number for " + what + ", got " + describe(node));
  }
  if (value <= 0 || value > 1000000) {
    source.fail(node, what + " must be a positive whole number, got " + std::to_string(value));
  }
  return static_cast<int>(value);
}

bool read_bool(const Source& source, const YAML::Node& node, const std::string& what) {
  bool value = false;
  if (!is_plain_scalar(node) || !YAML::convert<bool>::decode(node, value)) {
    source.fail(node, "expected true or false for " + what + ", got " + describe(node));
  }
  return value;
}

// Well-formed UTF-8: no stray continuation byte, overlong form, surrogate or code point above
// U+10FFFF. Plans and reports are JSON, which holds UTF-8 only.
bool is_utf8(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto byte = static_cast<unsigned char>(text[i]);
    const int length = byte < 0x80                   ? 1
                       : byte >= 0xC2 && byte < 0xE0 ? 2
                       : byte >= 0xE0 && byte < 0xF0 ? 3
                       : byte >= 0xF0 && byte < 0xF5 ? 4
                                                     : 0;
    if (length == 0 || i + static_cast<std::size_t>(length) > text.size()) return false;
    unsigned code = length == 1 ? byte : byte & (0x7Fu >> length);
    for (int k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
      if ((next & 0xC0) != 0x80) return false;
      code = (code << 6) | (next & 0x3Fu);
    }
    const unsigned smallest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < smallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) {
      return false;
    }
    i += static_cast<std::size_t>(length);
  }
  return true;
}

std::string read_text(const Source& source, const YAML::Node& node, const std::string& what) {
  if (!node.IsScalar() || node.Scalar().empty()) {
    source.fail(node, "expected a non-empty text for " + what + ", got " + describe(node));
  }
  if (!is_utf8(node.Scalar())) {
    source.fail(node, what + " is not valid UTF-8 text; save the file as UTF-8");
  }
  return node.Scalar();
}

Vec3 read_vec3(const Source& source, const YAML::Node& node, const std::string& what) {
  if (!node.IsSequence() || node.size() != 3) {
    source.fail(node, "expected a list of 3 numbers for " + what + ", got " + describe(node) +
                          (node.IsSequence() ? " of " + std::to_string(node.size()) : ""));
  }
  return {read_number(source, node[0], what + "[0]"), read_number(source, node[1], what + "[1]"),
          read_number(source, node[2], what + "[2]")};
}

const YAML::Node& require_list(const Source& source, const YAML::Node& node,
                               const std::string& what) {
  if (!node.IsSequence()) {
    source.fail(node, "expected a list for " + what + ", got " + describe(node));
  }
  if (node.size() > kMaxListEntries) {
    source.fail(node, what + " lists " + std::to_string(node.size()) + " entries; at most " +
                          std::to_string(kMaxListEntries) + " are accepted");
  }
  return node;
}

const YAML::Node& require_nonempty_list(const Source& source, const YAML::Node& node,
                                        const std::string& what) {
  require_list(source, node, what);
  if (node.size() == 0) source.fail(node, what + " must list at least one entry");
  return node;
}

Mat3 read_quaternion(const Source& source, const YAML::Node& node, const std::string& what) {
  const std::string field = "quaternion of " + what;
  if (!node.IsSequence() || node.size() != 4) {
    source.fail(
        node, "expected a list of 4 numbers [w, x, y, z] for " + field + ", got " + describe(node));
  }
  const Quat q(
      read_number(source, node[0], field + "[0]"), read_number(source, node[1], field + "[1]"),
      read_number(source, node[2], field + "[2]"), read_number(source, node[3], field + "[3]"));
  if (std::abs(q.norm() - 1.0) > kUnitQuaternionTolerance) {
    source.fail(node, field + " has norm " + number_text(q.norm()) +
                          "; expected a unit quaternion [w, x, y, z] (norm 1 within 1e-6)");
  }
  return problem_text::rotation_from_quaternion(q);
}

// xyz (m) plus at most one of rpy (rad), rpy_deg (degrees), quaternion [w, x, y, z].
Pose read_pose(const Source& source, const YAML::Node& node, const std::string& what) {
  const MapView map(source, node, what, {"xyz", "rpy", "rpy_deg", "quaternion"});
  Vec3 xyz = Vec3::Zero();
  if (auto value = map.get("xyz")) xyz = read_vec3(source, *value, "xyz of " + what);

  int rotations = 0;
  for (const char* key : {"rpy", "rpy_deg", "quaternion"}) rotations += map.has(key) ? 1 : 0;
  if (rotations > 1) {
    source.fail(node, what +
                          " gives more than one rotation; use only one of rpy (rad), rpy_deg "
                          "(degrees) or quaternion [w, x, y, z]");
  }
  Mat3 rotation = Mat3::Identity();
  if (auto value = map.get("rpy")) {
    rotation = problem_text::rotation_from_rpy(read_vec3(source, *value, "rpy of " + what));
  } else if (auto value = map.get("rpy_deg")) {
    rotation = problem_text::rotation_from_rpy_deg(read_vec3(source, *value, "rpy_deg of " + what));
  } else if (auto value = map.get("quaternion")) {
    rotation = read_quaternion(source, *value, what);
  }
  return make_pose(xyz, rotation);
}

Pose read_optional_pose(const Source& source, const MapView& map, const std::string& what) {
  if (auto value = map.get("pose")) return read_pose(source, *value, what);
  return Pose::Identity();
}

geometry::Shape read_box(const Source& source, const YAML::Node& node, const std::string& what) {
  const Vec3 size = read_vec3(source, node, "box size of " + what);
  if ((size.array() <= 0.0).any()) {
    source.fail(node, "box size of " + what + " must be positive along x, y and z, got [" +
                          number_text(size.x()) + ", " + number_text(size.y()) + ", " +
                          number_text(size.z()) + "] (m)");
  }
  return geometry::Box{size};
}

geometry::Shape read_cylinder(const Source& source, const YAML::Node& node,
                              const std::string& what) {
  const MapView fields(source, node, "cylinder of " + what, {"radius", "length"});
  return geometry::Cylinder{
      .radius = read_positive(source, fields.require("radius"), "cylinder radius of " + what),
      .length = read_positive(source, fields.require("length"), "cylinder length of " + what)};
}

geometry::Shape read_sphere(const Source& source, const YAML::Node& node, const std::string& what) {
  const MapView fields(source, node, "sphere of " + what, {"radius"});
  return geometry::Sphere{
      .radius = read_positive(source, fields.require("radius"), "sphere radius of " + what)};
}

// A mesh primitive and the file it came from, as written.
struct ReadMesh {
  geometry::Shape shape;
  scene::MeshFile file;
};

ReadMesh read_mesh(const Source& source, const YAML::Node& node, const std::string& what) {
  const MapView fields(source, node, "mesh of " + what, {"file", "scale"});
  const YAML::Node file_node = fields.require("file");
  ReadMesh mesh;
  mesh.file.path = read_text(source, file_node, "mesh file of " + what);
  if (auto value = fields.get("scale")) {
    mesh.file.scale = read_positive(source, *value, "mesh scale of " + what);
  }
  const fs::path path = source.resolve(mesh.file.path);
  std::error_code error;
  if (!fs::exists(path, error)) {
    source.fail(file_node, "mesh file " + in_quotes(mesh.file.path) + " of " + what +
                               " not found (looked for " + path.string() +
                               "); mesh paths are relative to the problem file");
  }
  if (!fs::is_regular_file(path, error)) {
    source.fail(file_node, "mesh file " + in_quotes(mesh.file.path) + " of " + what + " (" +
                               path.string() + ") is not a regular file (a folder or a device)");
  }
  try {
    mesh.shape = source.mesh(path, mesh.file.scale);
  } catch (const Error& e) {
    source.fail(file_node, std::string(e.what()) + " (mesh of " + what + ")");
  }
  return mesh;
}

// The primitives of a part or an obstacle, with the files its meshes came from.
struct ReadShapes {
  geometry::CompositeShape shape;
  scene::MeshFiles mesh_files;  // one per primitive
};

void read_primitive(const Source& source, const YAML::Node& node, const std::string& what,
                    ReadShapes& shapes) {
  const MapView map(source, node, what, {"box", "cylinder", "sphere", "mesh", "pose", "name"});
  int kinds = 0;
  for (const char* key : {"box", "cylinder", "sphere", "mesh"}) kinds += map.has(key) ? 1 : 0;
  if (kinds != 1) {
    source.fail(node, what + " must have exactly one of box, cylinder, sphere or mesh, got " +
                          std::to_string(kinds));
  }
  geometry::Primitive primitive;
  primitive.X_FS = read_optional_pose(source, map, "pose of " + what);
  if (auto name = map.get("name")) primitive.name = read_text(source, *name, "name of " + what);
  std::optional<scene::MeshFile> mesh_file;
  if (auto box = map.get("box")) {
    primitive.shape = read_box(source, *box, what);
  } else if (auto cylinder = map.get("cylinder")) {
    primitive.shape = read_cylinder(source, *cylinder, what);
  } else if (auto sphere = map.get("sphere")) {
    primitive.shape = read_sphere(source, *sphere, what);
  } else {
    ReadMesh mesh = read_mesh(source, *map.get("mesh"), what);
    primitive.shape = std::move(mesh.shape);
    mesh_file = std::move(mesh.file);
  }
  shapes.shape.primitives.push_back(std::move(primitive));
  shapes.mesh_files.push_back(std::move(mesh_file));
}

ReadShapes read_shapes(const Source& source, const YAML::Node& node, const std::string& owner) {
  require_nonempty_list(source, node, "shapes of " + owner);
  ReadShapes shapes;
  for (std::size_t index = 0; index < node.size(); ++index) {
    read_primitive(source, node[index], "shape " + std::to_string(index + 1) + " of " + owner,
                   shapes);
  }
  return shapes;
}

// A rows option as text, the form older files use: rows separated by ';', the numbers of a row by
// spaces ("-0.5 0.3 45; 0.5 0.3 135"). A row that is not its fields' numbers is refused at the
// option's line, quoting the row.
robot::OptionRows read_rows_text(const Source& source, const YAML::Node& node,
                                 const robot::RobotOptionSpec& spec) {
  robot::OptionRows rows;
  std::istringstream list(node.Scalar());
  for (std::string item; std::getline(list, item, ';');) {
    const std::size_t first = item.find_first_not_of(" \t\n");
    if (first == std::string::npos) continue;
    item = item.substr(first, item.find_last_not_of(" \t\n") + 1 - first);
    std::istringstream in(item);
    std::vector<double> row;
    std::string word;
    bool numbers = true;
    while (in >> word) {
      char* end = nullptr;
      const double value = std::strtod(word.c_str(), &end);
      numbers = numbers && end == word.c_str() + word.size() && std::isfinite(value);
      row.push_back(value);
    }
    if (!numbers || row.size() != spec.row_fields.size()) {
      source.fail(node, spec.name + ": expected '" + join(spec.row_fields) +
                            "' per row (as numbers separated by spaces, rows by ';'), got " +
                            in_quotes(item) + "; or write a list of [" + join(spec.row_fields) +
                            "]");
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// A rows option as a list: each item a list [a, b, c] or a map {a:, b:, c:} of the option's row
// fields, refused at the item's own line.
robot::OptionRows read_rows(const Source& source, const YAML::Node& node,
                            const robot::RobotOptionSpec& spec) {
  if (node.IsScalar()) return read_rows_text(source, node, spec);
  require_list(source, node, spec.label());
  const std::vector<std::string>& fields = spec.row_fields;
  robot::OptionRows rows;
  for (std::size_t r = 0; r < node.size(); ++r) {
    const YAML::Node item = node[r];
    const std::string what = "item " + std::to_string(r + 1) + " of " + spec.label();
    std::vector<double> row;
    if (item.IsSequence()) {
      if (item.size() != fields.size()) {
        source.fail(item, what + " lists " + std::to_string(item.size()) + " numbers; expected " +
                              std::to_string(fields.size()) + ": [" + join(fields) + "]");
      }
      for (std::size_t k = 0; k < fields.size(); ++k) {
        row.push_back(read_number(source, item[k], fields[k] + " of " + what));
      }
    } else if (item.IsMap()) {
      const MapView map(source, item, what, fields);
      for (const std::string& field : fields) {
        row.push_back(read_number(source, map.require(field), field + " of " + what));
      }
    } else {
      source.fail(item, "expected [" + join(fields) + "] or {" + join(fields) + "} for " + what +
                            ", got " + describe(item));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// The value of a robot model option, read as the model declares it; its bound is the registry's
// to check.
robot::OptionValue read_robot_option(const Source& source, const YAML::Node& node,
                                     const robot::RobotOptionSpec& spec) {
  switch (spec.kind) {
    case robot::OptionKind::kNumber:
      return read_number(source, node, spec.label());
    case robot::OptionKind::kFlag:
      return read_bool(source, node, spec.label());
    case robot::OptionKind::kText:
      return read_text(source, node, spec.label());
    case robot::OptionKind::kRows:
      return read_rows(source, node, spec);
  }
  source.fail(node, "option " + in_quotes(spec.name) + " has a kind this reader does not know");
}

// Reads a problem file into a scene::ProblemBuilder, passing the location of every entity and
// field; the builder does the modelling and its errors point at those locations.
class ProblemLoader {
 public:
  ProblemLoader(const Source& source, const robot::RobotRegistry& robots,
                const scene::ResolutionOverride& resolution)
      : source_(source), robots_(robots), resolution_(resolution) {}

  scene::Problem load(const std::string& text) {
    const YAML::Node root = parse_one_document(text);
    if (root.IsNull()) {
      source_.fail(root, "the problem file is empty; it must be a map starting with 'tenon: " +
                             std::to_string(kFormatVersion) + "'");
    }
    try {
      return load_root(root);
    } catch (const YAML::Exception& e) {
      // Anything yaml-cpp still objects to is malformed input at its mark.
      throw InputError({source_.file(), e.mark.line + 1, e.mark.column + 1}, e.msg);
    }
  }

 private:
  // The file's one YAML document; a second one (after `---`, or after a `%` directive line) is an
  // error, not ignored. yaml-cpp's LoadAll is not used: on some malformed input (a `%` line inside
  // a document) it returns empty documents forever, so the file is parsed for its first document
  // and then asked once whether another follows.
  YAML::Node parse_one_document(const std::string& text) const {
    YAML::Node document;
    bool another_follows = false;
    try {
      document = YAML::Load(text);
      std::istringstream stream(text);
      YAML::Parser parser(stream);
      DocumentSkipper skipper;
      if (parser.HandleNextDocument(skipper)) another_follows = parser.HandleNextDocument(skipper);
    } catch (const YAML::DeepRecursion& e) {
      throw InputError({source_.file(), e.mark.line + 1, e.mark.column + 1},
                       "the YAML nests " + std::to_string(e.depth()) +
                           " levels deep, more than the parser accepts; a problem file needs a "
                           "handful");
    } catch (const YAML::Exception& e) {
      throw InputError({source_.file(), e.mark.line + 1, e.mark.column + 1},
                       "YAML syntax error: " + e.msg);
    }
    if (another_follows) {
      throw InputError({source_.file(), second_document_line(text), 1},
                       "the problem file holds more than one YAML document (a second one starts "
                       "after '---', or with a line beginning with '%', a YAML directive); give "
                       "one problem per file");
    }
    return document;
  }

  // Reads a document's events and keeps none of them: all the second parse needs to know is
  // whether a document is there.
  class DocumentSkipper final : public YAML::EventHandler {
   public:
    void OnDocumentStart(const YAML::Mark&) override {}
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                         YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                    YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  };

  // The line of the second document start marker (or of the first when the file does not begin
  // with one), or of a directive line after content; 0 when there is none (a document ended with
  // '...' and another begun without '---').
  static int second_document_line(const std::string& text) {
    std::istringstream lines(text);
    std::string line;
    int number = 0, markers = 0;
    bool content_seen = false;
    while (std::getline(lines, line)) {
      ++number;
      const bool marker = line.rfind("---", 0) == 0 && (line.size() == 3 || line[3] == ' ' ||
                                                        line[3] == '\t' || line[3] == '\r');
      if (marker && (++markers == 2 || content_seen)) return number;
      if (content_seen && line.rfind('%', 0) == 0) return number;
      const auto first = line.find_first_not_of(" \t\r");
      if (!marker && first != std::string::npos && line[first] != '#') content_seen = true;
    }
    return 0;
  }

  scene::Problem load_root(const YAML::Node& root) const {
    const MapView top(source_, root, "the problem file",
                      {"tenon", "name", "robots", "floor", "discretization", "grasp_generation",
                       "parts", "obstacles", "operations"});
    check_format_version(top.require("tenon"));
    scene::ProblemBuilder builder(problem_name(top));
    builder.set_source_file(source_.file());
    read_robots(top.require("robots"), builder);
    if (auto floor = top.get("floor")) read_floor(*floor, builder);
    if (auto discretization = top.get("discretization")) {
      read_discretization(*discretization, builder);
    }
    if (auto grasping = top.get("grasp_generation")) read_grasp_generation(*grasping, builder);
    read_parts(top.require("parts"), builder);
    if (auto obstacles = top.get("obstacles"); obstacles && !obstacles->IsNull()) {
      read_obstacles(*obstacles, builder);
    }
    read_operations(top.require("operations"), builder);
    builder.override_resolution(resolution_);
    return builder.build();
  }

  void check_format_version(const YAML::Node& version) const {
    if (read_positive_integer(source_, version, "format version 'tenon'") != kFormatVersion) {
      source_.fail(version, "unsupported format version " + version.Scalar() +
                                "; this build reads 'tenon: " + std::to_string(kFormatVersion) +
                                "'");
    }
  }

  // The `name` field, or the file name without folder and extension.
  std::string problem_name(const MapView& top) const {
    if (auto name = top.get("name")) return read_text(source_, *name, "problem name");
    return fs::path(source_.file()).stem().string();
  }

  // The model comes first: it decides which other keys `robots` may hold.
  const robot::RobotModelType& robot_model(const YAML::Node& node) const {
    require_map(source_, node, "robots");
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == "model") {
        const YAML::Node value = it->second;
        return robots_.require(read_text(source_, value, "robot model"), source_.where(value));
      }
    }
    return robots_.require(problem_text::kDefaultRobotModel, source_.where(node));
  }

  void read_robots(const YAML::Node& node, scene::ProblemBuilder& builder) const {
    const robot::RobotModelType& type = robot_model(node);
    std::vector<std::string> keys{"model", "count"};
    for (const std::string& option : type.option_names()) keys.push_back(option);
    keys.push_back("start");
    const MapView map(source_, node, "robots", keys);

    scene::RobotTeam team;
    team.model_name = type.name;
    team.count = read_positive_integer(source_, map.require("count"), "robot count");
    for (auto it = node.begin(); it != node.end(); ++it) {  // in file order, as given
      if (const robot::RobotOptionSpec* spec = type.find_option(it->first.Scalar())) {
        team.options.set(spec->name, read_robot_option(source_, it->second, *spec),
                         source_.where(it->second));
      }
    }
    if (auto start = map.get("start")) team.start = read_start_poses(*start, team.count);
    team.model = robots_.make(type.name, team.options);
    // Fixed-base arms: the team is the arms on their mounts, one robot per mount.
    const auto mounts = team.model->fixed_mounts().size();
    if (mounts > 0 && static_cast<std::size_t>(team.count) != mounts) {
      throw InputError(source_.where(map.require("count")),
                       "robot count " + std::to_string(team.count) + " but " +
                           std::to_string(mounts) +
                           " mounts: fixed-base arms need one mount each (option mounts)");
    }
    if (mounts > 0 && !team.start.empty()) {
      throw InputError(source_.where(*map.get("start")),
                       "robots.start gives start poses, but fixed-base arms start on their "
                       "mounts (option mounts) in their rest configuration; remove robots.start");
    }
    builder.set_team(std::move(team), source_.where(node));
  }

  // One planar pose per robot: {x, y (m), and yaw (rad) or yaw_deg}.
  std::vector<PlanarPose> read_start_poses(const YAML::Node& node, int count) const {
    require_list(source_, node, "robots start");
    if (static_cast<int>(node.size()) != count) {
      source_.fail(node, "robots start lists " + std::to_string(node.size()) +
                             " poses for a team of " + std::to_string(count) +
                             " robots; give one {x, y, yaw} per robot, or leave start out for "
                             "the default parking row");
    }
    std::vector<PlanarPose> poses;
    for (std::size_t r = 0; r < node.size(); ++r) {
      const std::string what = "start pose of robot " + std::to_string(r);
      const MapView map(source_, node[r], what, {"x", "y", "yaw", "yaw_deg"});
      if (map.has("yaw") && map.has("yaw_deg")) {
        source_.fail(node[r], what + " gives both yaw (rad) and yaw_deg; use only one");
      }
      PlanarPose pose;
      pose.x = read_number(source_, map.require("x"), "x of " + what);
      pose.y = read_number(source_, map.require("y"), "y of " + what);
      if (auto yaw = map.get("yaw")) pose.yaw = read_number(source_, *yaw, "yaw of " + what);
      if (auto yaw = map.get("yaw_deg")) {
        pose.yaw =
            problem_text::radians_from_degrees(read_number(source_, *yaw, "yaw_deg of " + what));
      }
      poses.push_back(pose);
    }
    return poses;
  }

  void read_floor(const YAML::Node& node, scene::ProblemBuilder& builder) const {
    const MapView map(source_, node, "floor", {"height"});
    if (auto height = map.get("height")) {
      builder.set_floor_height(read_number(source_, *height, "floor height"),
                               source_.where(*height));
    }
  }

  // The builder checks the value, at the location given here.
  void read_grasp_generation(const YAML::Node& node, scene::ProblemBuilder& builder) const {
    const MapView map(source_, node, "grasp_generation", {"friction"});
    if (auto value = map.get("friction")) {
      builder.set_grasp_friction(read_number(source_, *value, "grasp_generation friction"),
                                 source_.where(*value));
    }
  }

  void read_discretization(const YAML::Node& node, scene::ProblemBuilder& builder) const {
    const MapView map(source_, node, "discretization",
                      {"base_distance_step", "base_yaw_step", "base_yaw_step_deg", "grasp_step",
                       "max_candidates"});
    scene::Discretization discretization;
    scene::DiscretizationWhere fields;
    if (auto value = map.get("base_distance_step")) {
      discretization.base_distance_step = read_positive(source_, *value, "base_distance_step (m)");
      fields.base_distance_step = source_.where(*value);
    }
    if (map.has("base_yaw_step") && map.has("base_yaw_step_deg")) {
      source_.fail(node,
                   "discretization gives both base_yaw_step (rad) and base_yaw_step_deg; "
                   "use only one");
    }
    if (auto value = map.get("base_yaw_step")) {
      discretization.base_yaw_step = read_positive(source_, *value, "base_yaw_step (rad)");
      fields.base_yaw_step = source_.where(*value);
    }
    if (auto value = map.get("base_yaw_step_deg")) {
      discretization.base_yaw_step = problem_text::radians_from_degrees(
          read_positive(source_, *value, "base_yaw_step_deg (degrees)"));
      fields.base_yaw_step = source_.where(*value);
    }
    if (auto value = map.get("grasp_step")) {
      discretization.grasp_step = read_positive(source_, *value, "grasp_step (m)");
      fields.grasp_step = source_.where(*value);
    }
    if (auto value = map.get("max_candidates")) {
      discretization.max_candidates = read_positive(source_, *value, "max_candidates");
      fields.max_candidates = source_.where(*value);
    }
    builder.set_discretization(discretization, source_.where(node), fields);
  }

  void read_parts(const YAML::Node& node, scene::ProblemBuilder& builder) const {
    require_nonempty_list(source_, node, "parts");
    for (std::size_t index = 0; index < node.size(); ++index) {
      builder.add_part(read_part(node[index], index));
    }
  }

  scene::PartSpec read_part(const YAML::Node& entry, std::size_t index) const {
    const MapView map(source_, entry, "part " + std::to_string(index + 1),
                      {"name", "shapes", "grasps"});
    scene::PartSpec part;
    part.where = source_.where(entry);
    const YAML::Node name_node = map.require("name");
    part.name = read_text(source_, name_node, "part name");
    part.name_where = source_.where(name_node);
    const std::string what = "part " + in_quotes(part.name);
    ReadShapes shapes = read_shapes(source_, map.require("shapes"), what);
    part.shape = std::move(shapes.shape);
    part.mesh_files = std::move(shapes.mesh_files);
    if (auto grasps = map.get("grasps")) read_grasps(*grasps, what, part);
    return part;
  }

  // `generated`, or a non-empty list of explicit grasps {pose: X_PG}.
  void read_grasps(const YAML::Node& node, const std::string& what, scene::PartSpec& part) const {
    if (node.IsScalar()) {
      if (node.Scalar() != "generated") {
        source_.fail(node, "grasps of " + what +
                               " must be 'generated' or a list of explicit "
                               "grasps [{pose: ...}], got " +
                               describe(node));
      }
      return;
    }
    require_nonempty_list(source_, node, "grasps of " + what);
    for (std::size_t g = 0; g < node.size(); ++g) {
      const YAML::Node grasp = node[g];
      const std::string grasp_what = "grasp " + std::to_string(g + 1) + " of " + what;
      const MapView grasp_map(source_, grasp, grasp_what, {"pose"});
      part.grasps.push_back(read_pose(source_, grasp_map.require("pose"), "pose of " + grasp_what));
      part.grasp_where.push_back(source_.where(grasp));
    }
  }

  void read_obstacles(const YAML::Node& node, scene::ProblemBuilder& builder) const {
    require_list(source_, node, "obstacles");
    for (std::size_t index = 0; index < node.size(); ++index) {
      const YAML::Node entry = node[index];
      const MapView map(source_, entry, "obstacle " + std::to_string(index + 1),
                        {"name", "shapes", "pose"});
      scene::ObstacleSpec obstacle;
      obstacle.where = source_.where(entry);
      const YAML::Node name_node = map.require("name");
      obstacle.name = read_text(source_, name_node, "obstacle name");
      obstacle.name_where = source_.where(name_node);
      const std::string what = "obstacle " + in_quotes(obstacle.name);
      ReadShapes shapes = read_shapes(source_, map.require("shapes"), what);
      obstacle.shape = std::move(shapes.shape);
      obstacle.mesh_files = std::move(shapes.mesh_files);
      obstacle.X_WB = read_optional_pose(source_, map, "pose of " + what);
      builder.add_obstacle(std::move(obstacle));
    }
  }

  void read_operations(const YAML::Node& node, scene::ProblemBuilder& builder) const {
    require_nonempty_list(source_, node, "operations");
    for (std::size_t index = 0; index < node.size(); ++index) {
      read_operation(node[index], index, builder);
    }
  }

  // A pick names one part; an assembly operation lists its inputs and its output.
  void read_operation(const YAML::Node& entry, std::size_t index,
                      scene::ProblemBuilder& builder) const {
    const MapView map(source_, entry, "operation " + std::to_string(index + 1),
                      {"name", "pick", "output", "inputs", "pose"});
    const YAML::Node name_node = map.require("name");
    const std::string name = read_text(source_, name_node, "operation name");
    const std::string what = "operation " + in_quotes(name);
    const Pose X_WO = read_optional_pose(source_, map, "pose of " + what);
    if (auto pick = map.get("pick")) {
      if (map.has("inputs") || map.has("output")) {
        source_.fail(entry, what +
                                " has 'pick' together with 'inputs'/'output'; a pick "
                                "operation names one part, an assembly operation lists its "
                                "inputs and its output");
      }
      builder.add_pick({.name = name,
                        .part = read_text(source_, *pick, "part picked by " + what),
                        .X_WP = X_WO,
                        .where = source_.where(entry),
                        .name_where = source_.where(name_node),
                        .part_where = source_.where(*pick)});
      return;
    }
    if (!map.has("inputs")) {
      source_.fail(entry, what +
                              " has neither 'pick' (a part grasped where it lies) nor "
                              "'inputs' (assemblies joined into 'output')");
    }
    scene::AssemblyOperationSpec op;
    op.name = name;
    op.X_WO = X_WO;
    op.where = source_.where(entry);
    op.name_where = source_.where(name_node);
    read_output_and_inputs(map, what, op);
    builder.add_assembly_operation(std::move(op));
  }

  void read_output_and_inputs(const MapView& map, const std::string& what,
                              scene::AssemblyOperationSpec& op) const {
    const YAML::Node output_node = map.require("output");
    op.output = read_text(source_, output_node, "output of " + what);
    op.output_where = source_.where(output_node);
    const YAML::Node inputs = map.get("inputs").value();
    require_nonempty_list(source_, inputs, "inputs of " + what);
    op.inputs_where = source_.where(inputs);
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      const std::string input_what = "input " + std::to_string(k + 1) + " of " + what;
      const MapView input_map(source_, inputs[k], input_what, {"assembly", "pose", "regrasp_cost"});
      const YAML::Node assembly_node = input_map.require("assembly");
      op.inputs.push_back(
          {.assembly = read_text(source_, assembly_node, "assembly of " + input_what),
           .X_OI = read_optional_pose(source_, input_map, "pose of " + input_what),
           .assembly_where = source_.where(assembly_node)});
      if (auto cost = input_map.get("regrasp_cost")) {
        op.inputs.back().regrasp_cost =
            read_number(source_, *cost, "regrasp_cost of " + input_what);
        op.inputs.back().regrasp_cost_where = source_.where(*cost);
      }
    }
  }

  const Source& source_;
  const robot::RobotRegistry& robots_;
  scene::ResolutionOverride resolution_{};
};

scene::Problem load_with_source(const std::string& text, const std::string& file,
                                const robot::RobotRegistry& robots,
                                const scene::ResolutionOverride& resolution = {}) {
  const fs::path parent = fs::path(file).parent_path();
  const Source source(file, parent.empty() ? fs::path(".") : parent);
  return ProblemLoader(source, robots, resolution).load(text);
}

void check_size(std::size_t bytes, const std::string& file) {
  if (bytes > kMaxProblemBytes) {
    throw InputError({file, 0, 0}, "the problem file is larger than " +
                                       std::to_string(kMaxProblemBytes >> 20) +
                                       " MiB; a problem file needs far less (meshes go in their "
                                       "own files)");
  }
}

}  // namespace

scene::Problem load_problem(const std::string& path, const robot::RobotRegistry& robots) {
  return load_problem(path, scene::ResolutionOverride{}, robots);
}

scene::Problem load_problem(const std::string& path, const scene::ResolutionOverride& resolution,
                            const robot::RobotRegistry& robots) {
  std::ifstream in(path, std::ios::binary);
  std::error_code error;
  if (!in || fs::is_directory(path, error)) {
    throw InputError({path, 0, 0}, "cannot read the problem file " + in_quotes(path) +
                                       ": it does not exist or is not a readable file");
  }
  // Read at most one byte past the limit, so that a device or pipe that never ends is refused too.
  std::string text;
  std::array<char, 1 << 16> buffer{};
  while (text.size() <= kMaxProblemBytes &&
         (in.read(buffer.data(), buffer.size()) || in.gcount() > 0)) {
    text.append(buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  check_size(text.size(), path);
  return load_with_source(text, path, robots, resolution);
}

scene::Problem load_problem_from_string(const std::string& text, const std::string& name,
                                        const robot::RobotRegistry& robots) {
  check_size(text.size(), name);
  return load_with_source(text, name, robots);
}

}  // namespace tenon::io
