#include "tenon/robot/urdf.h"

#include <console_bridge/console.h>

#include <urdf_parser/urdf_parser.h>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "tenon/core/error.h"
#include "tenon/core/text.h"
#include "tenon/geometry/mesh.h"

namespace tenon::robot {
namespace {

// Where a URDF element is: the first line naming it, since urdfdom reports no lines.
class UrdfText {
 public:
  UrdfText(const std::string& xml, std::string source) : xml_(xml), source_(std::move(source)) {}

  [[nodiscard]] SourceLocation where(const std::string& name) const {
    const std::size_t at = name.empty() ? std::string::npos : xml_.find("\"" + name + "\"");
    if (at == std::string::npos) return {source_, 0, 0};
    const int line = 1 + static_cast<int>(std::count(xml_.begin(), xml_.begin() + at, '\n'));
    return {source_, line, 0};
  }
  [[nodiscard]] InputError error(const std::string& name, const std::string& message) const {
    return InputError(where(name), "URDF: " + message);
  }
  [[nodiscard]] const std::string& source() const { return source_; }

 private:
  const std::string& xml_;
  std::string source_;
};

// Collects urdfdom's messages while it parses, so that the error can say what it found.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

urdf::ModelInterfaceSharedPtr parse_model(const std::string& xml, const UrdfText& text) {
  // console_bridge's handler is process-wide.
  static std::mutex mutex;
  const std::lock_guard lock(mutex);
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  if (model == nullptr) {
    std::string reason =
        handler.messages.empty() ? "not a valid URDF document" : join(handler.messages);
    throw InputError({text.source(), 0, 0},
                     "URDF: cannot parse (" + reason +
                         "); urdfdom gives no line numbers; check the element it names");
  }
  return model;
}

Pose to_pose(const urdf::Pose& pose) {
  const Quat rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return make_pose(Vec3(pose.position.x, pose.position.y, pose.position.z),
                   rotation.normalized().toRotationMatrix());
}

// A closed, outward-oriented polyhedron around a sphere of the given radius: an octahedron
// subdivided twice, scaled so that every face plane is at least `radius` from the centre.
std::shared_ptr<const geometry::TriangleMesh> sphere_mesh(double radius, const std::string& name) {
  auto mesh = std::make_shared<geometry::TriangleMesh>();
  mesh->vertices = {Vec3::UnitX(),  -Vec3::UnitX(), Vec3::UnitY(),
                    -Vec3::UnitY(), Vec3::UnitZ(),  -Vec3::UnitZ()};
  std::vector<Eigen::Vector3i> faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                        {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int level = 0; level < 2; ++level) {
    std::map<std::pair<int, int>, int> midpoints;
    const auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      if (const auto it = midpoints.find(key); it != midpoints.end()) return it->second;
      mesh->vertices.push_back((mesh->vertices[static_cast<std::size_t>(a)] +
                                mesh->vertices[static_cast<std::size_t>(b)])
                                   .normalized());
      return midpoints[key] = static_cast<int>(mesh->vertices.size() - 1);
    };
    std::vector<Eigen::Vector3i> finer;
    for (const Eigen::Vector3i& f : faces) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      finer.insert(finer.end(), {{f[0], ab, ca}, {ab, f[1], bc}, {ca, bc, f[2]}, {ab, bc, ca}});
    }
    faces = std::move(finer);
  }
  double nearest_plane = 1.0;
  for (const Eigen::Vector3i& f : faces) {
    const Vec3& a = mesh->vertices[static_cast<std::size_t>(f[0])];
    const Vec3 normal = (mesh->vertices[static_cast<std::size_t>(f[1])] - a)
                            .cross(mesh->vertices[static_cast<std::size_t>(f[2])] - a)
                            .normalized();
    nearest_plane = std::min(nearest_plane, normal.dot(a));
  }
  for (Vec3& v : mesh->vertices) v *= radius / nearest_plane;
  mesh->triangles = std::move(faces);
  mesh->source = name;
  return mesh;
}

std::string mesh_path(const std::string& filename, const std::string& folder, const UrdfText& text,
                      const std::string& link) {
  if (filename.rfind("package://", 0) == 0) {
    throw text.error(link, "link " + in_quotes(link) + ": mesh " + in_quotes(filename) +
                               " uses package://, which tenon cannot resolve; give a path "
                               "relative to the URDF file or file:///absolute/path");
  }
  const std::string plain = filename.rfind("file://", 0) == 0 ? filename.substr(7) : filename;
  const std::filesystem::path path(plain);
  return path.is_absolute() ? plain : (std::filesystem::path(folder) / path).string();
}

geometry::Shape to_shape(const urdf::Geometry& geometry, const std::string& folder,
                         const UrdfText& text, const std::string& link) {
  const std::string where = "link " + in_quotes(link) + ": collision ";
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      return geometry::Box{Vec3(box.dim.x, box.dim.y, box.dim.z)};
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      return geometry::Cylinder{cylinder.radius, cylinder.length};
    }
    case urdf::Geometry::SPHERE:
      return sphere_mesh(static_cast<const urdf::Sphere&>(geometry).radius, link + " sphere");
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      if (mesh.scale.x != mesh.scale.y || mesh.scale.x != mesh.scale.z) {
        throw text.error(link, where + "mesh " + in_quotes(mesh.filename) +
                                   " has a non-uniform scale; tenon takes one scale factor");
      }
      try {
        return geometry::load_mesh(mesh_path(mesh.filename, folder, text, link), mesh.scale.x);
      } catch (const Error& e) {
        throw text.error(link, where + e.what());
      }
    }
  }
  throw text.error(link, where + "of an unknown geometry type");
}

ChainJoint to_joint(const urdf::Joint& joint, const UrdfText& text) {
  ChainJoint out;
  out.name = joint.name;
  out.X_PJ = to_pose(joint.parent_to_joint_origin_transform);
  const Vec3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
  const std::string what = "joint " + in_quotes(joint.name) + ": ";
  switch (joint.type) {
    case urdf::Joint::FIXED:
      return out;
    case urdf::Joint::CONTINUOUS:
      out.type = JointType::kRevolute;
      out.lower = -2 * kPi;
      out.upper = 2 * kPi;
      if (joint.limits != nullptr) out.velocity = joint.limits->velocity;
      break;
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::PRISMATIC:
      out.type = joint.type == urdf::Joint::REVOLUTE ? JointType::kRevolute : JointType::kPrismatic;
      if (joint.limits == nullptr) throw text.error(joint.name, what + "has no <limit>");
      out.lower = joint.limits->lower;
      out.upper = joint.limits->upper;
      out.velocity = joint.limits->velocity;
      if (!(out.lower <= out.upper)) {
        throw text.error(joint.name, what + "lower limit " + number_text(out.lower) +
                                         " is above upper limit " + number_text(out.upper));
      }
      break;
    default:
      throw text.error(joint.name, what +
                                       "floating and planar joints are not supported; model "
                                       "a mobile base with `base: mobile` instead");
  }
  if (!(axis.norm() > 1e-12)) throw text.error(joint.name, what + "has a zero axis");
  out.axis = axis.normalized();
  return out;
}

class ChainBuilder {
 public:
  ChainBuilder(const urdf::ModelInterface& model, const UrdfText& text, std::string folder)
      : model_(model), text_(text), folder_(std::move(folder)) {}

  KinematicChain build(const UrdfReadOptions& options) {
    chain_.source = text_.source();
    const urdf::Link& base = require_link(options.base_link, "base_link");
    const urdf::Link& tool = require_link(options.tool_link, "tool_link");
    chain_.X_RootBase = root_to_base(base);
    add_subtree(base, -1);
    chain_.tool_link = chain_.find_link(tool.name);
    if (chain_.tool_link < 0) {
      throw text_.error(tool.name, "tool_link " + in_quotes(tool.name) +
                                       " does not hang below base_link " + in_quotes(base.name));
    }
    collect_arm();
    return std::move(chain_);
  }

 private:
  const urdf::Link& require_link(const std::string& name, const std::string& key) const {
    const urdf::LinkConstSharedPtr link = model_.getLink(name);
    if (name.empty() || link == nullptr) {
      std::vector<std::string> names;
      for (const auto& [link_name, unused] : model_.links_) names.push_back(link_name);
      throw InputError({text_.source(), 0, 0}, "URDF: no link " + in_quotes(name) + " for " + key +
                                                   "; the links are " + join(names));
    }
    return *link;
  }

  Pose root_to_base(const urdf::Link& base) const {
    Pose X_RootBase = Pose::Identity();
    for (urdf::LinkConstSharedPtr link = model_.getLink(base.name); link->parent_joint != nullptr;
         link = model_.getLink(link->parent_joint->parent_link_name)) {
      if (link->parent_joint->type != urdf::Joint::FIXED) {
        throw text_.error(link->parent_joint->name,
                          "joint " + in_quotes(link->parent_joint->name) + " above base_link " +
                              in_quotes(base.name) + " moves; base_link must be fixed to the root");
      }
      X_RootBase = to_pose(link->parent_joint->parent_to_joint_origin_transform) * X_RootBase;
    }
    return X_RootBase;
  }

  void add_subtree(const urdf::Link& link, int parent_joint) {
    ChainLink out{link.name, parent_joint, {}};
    for (const urdf::CollisionSharedPtr& collision : link.collision_array) {
      if (collision->geometry == nullptr) continue;
      geometry::Shape shape = to_shape(*collision->geometry, folder_, text_, link.name);
      if (!geometry::has_positive_size(shape)) {
        throw text_.error(link.name, "link " + in_quotes(link.name) + ": collision " +
                                         geometry::describe(shape) + " has a zero size");
      }
      const std::string name = collision->name.empty() ? link.name : collision->name;
      out.collision.push_back({std::move(shape), to_pose(collision->origin), name});
    }
    chain_.links.push_back(std::move(out));
    const int link_index = static_cast<int>(chain_.links.size() - 1);
    for (const urdf::JointSharedPtr& joint : link.child_joints) {
      ChainJoint chain_joint = to_joint(*joint, text_);
      chain_joint.parent_link = link_index;
      chain_.joints.push_back(std::move(chain_joint));
      const int joint_index = static_cast<int>(chain_.joints.size() - 1);
      const urdf::Link& child = *model_.getLink(joint->child_link_name);
      chain_.joints[static_cast<std::size_t>(joint_index)].child_link =
          static_cast<int>(chain_.links.size());
      add_subtree(child, joint_index);
    }
  }

  void collect_arm() {
    for (int link = chain_.tool_link; link != 0;) {
      const int j = chain_.links[static_cast<std::size_t>(link)].parent_joint;
      const ChainJoint& joint = chain_.joints[static_cast<std::size_t>(j)];
      if (joint.type != JointType::kFixed) chain_.arm_joints.insert(chain_.arm_joints.begin(), j);
      link = joint.parent_link;
    }
    if (chain_.arm_joints.empty() || chain_.arm_joints.size() > kMaxArmJoints) {
      throw text_.error(chain_.links[static_cast<std::size_t>(chain_.tool_link)].name,
                        "the arm from base_link to tool_link has " +
                            std::to_string(chain_.arm_joints.size()) +
                            " moving joints; tenon takes 1 to " + std::to_string(kMaxArmJoints));
    }
  }

  const urdf::ModelInterface& model_;
  const UrdfText& text_;
  std::string folder_;
  KinematicChain chain_;
};

}  // namespace

KinematicChain parse_urdf(const std::string& xml, const std::string& source,
                          const std::string& mesh_folder, const UrdfReadOptions& options) {
  const UrdfText text(xml, source);
  const urdf::ModelInterfaceSharedPtr model = parse_model(xml, text);
  return ChainBuilder(*model, text, mesh_folder).build(options);
}

namespace {

// A robot description is text of some hundred kilobytes. A device (reading /dev/zero would never
// end), a folder, or a file far larger than any description is refused before it is read.
constexpr std::uintmax_t kMaxUrdfBytes = std::uintmax_t{64} << 20;

void check_urdf_file(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) return;  // reported when it cannot be opened
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError({path, 0, 0},
                     "the URDF path is not a regular file (a folder or a device); give the URDF "
                     "file itself");
  }
  const std::uintmax_t bytes = std::filesystem::file_size(path, error);
  if (!error && bytes > kMaxUrdfBytes) {
    throw InputError({path, 0, 0}, "the URDF file holds " + std::to_string(bytes) +
                                       " bytes, more than the 64 MiB a robot description "
                                       "needs; check that the path names the URDF");
  }
}

}  // namespace

KinematicChain read_urdf(const std::string& path, const UrdfReadOptions& options) {
  check_urdf_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError({path, 0, 0},
                     "cannot read the URDF file: check the path (relative paths "
                     "are taken from the problem file's folder)");
  }
  std::ostringstream xml;
  xml << in.rdbuf();
  return parse_urdf(xml.str(), path, std::filesystem::path(path).parent_path().string(), options);
}

}  // namespace tenon::robot
