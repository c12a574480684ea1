#include "tenon/robot/urdf.h"

#include <console_bridge/console.h>

#include <urdf_parser/urdf_parser.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "tenon/core/error.h"
#include "tenon/core/text.h"
#include "tenon/geometry/convex_hull.h"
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
                         const UrdfText& text, const std::string& link, MeshCollision meshes) {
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
      return geometry::Sphere{static_cast<const urdf::Sphere&>(geometry).radius};
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      if (mesh.scale.x != mesh.scale.y || mesh.scale.x != mesh.scale.z) {
        throw text.error(link, where + "mesh " + in_quotes(mesh.filename) +
                                   " has a non-uniform scale; tenon takes one scale factor");
      }
      try {
        auto loaded =
            geometry::load_mesh(mesh_path(mesh.filename, folder, text, link), mesh.scale.x);
        if (meshes == MeshCollision::kConvexHull) return geometry::convex_hull(*loaded);
        return loaded;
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

  UrdfRobot build(const UrdfReadOptions& options) {
    chain_.source = text_.source();
    mesh_collision_ = options.mesh_collision;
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
    UrdfRobot robot;
    if (!options.finger_joints.empty()) robot.gripper = fingers(options);
    robot.chain = std::move(chain_);
    return robot;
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
      geometry::Shape shape =
          to_shape(*collision->geometry, folder_, text_, link.name, mesh_collision_);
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

  // One finger as the URDF has it: its prismatic joint, the joint's axis in G, and the bounding
  // box in G of the finger link and what is fixed below it, at the joint's rest value.
  struct Finger {
    const ChainJoint* joint = nullptr;
    Vec3 axis_G = Vec3::Zero();
    geometry::Aabb box_G;
    std::vector<int> links;  // the finger link and the links fixed below it
    double rest = 0.0;
  };

  Finger finger(const std::string& name, const std::vector<Pose>& X_BL, const Pose& X_GB) const {
    const auto found = std::find_if(chain_.joints.begin(), chain_.joints.end(),
                                    [&](const ChainJoint& j) { return j.name == name; });
    if (found == chain_.joints.end()) {
      std::vector<std::string> candidates;
      for (const ChainJoint& j : chain_.joints) {
        if (j.type == JointType::kPrismatic) candidates.push_back(j.name);
      }
      throw InputError({text_.source(), 0, 0},
                       "URDF: finger_joints names joint " + in_quotes(name) +
                           ", which is not below base_link; its prismatic joints are " +
                           join(candidates));
    }
    const ChainJoint& joint = *found;
    const std::string what = "finger joint " + in_quotes(name) + ": ";
    if (joint.type != JointType::kPrismatic) {
      throw text_.error(name, what +
                                  "is not prismatic; tenon's parallel gripper has two fingers "
                                  "sliding on prismatic joints");
    }
    if (!fixed_below(joint.parent_link, chain_.tool_link)) {
      throw text_.error(
          name, what + "does not hang from tool_link " +
                    in_quotes(chain_.links[static_cast<std::size_t>(chain_.tool_link)].name) +
                    " through fixed joints");
    }
    Finger out;
    out.joint = &joint;
    out.rest = std::clamp(0.0, joint.lower, joint.upper);
    out.axis_G = X_GB.linear() * X_BL[static_cast<std::size_t>(joint.parent_link)].linear() *
                 joint.X_PJ.linear() * joint.axis;
    for (std::size_t l = 0; l < chain_.links.size(); ++l) {
      if (fixed_below(static_cast<int>(l), joint.child_link))
        out.links.push_back(static_cast<int>(l));
    }
    for (const int l : out.links) {
      for (const geometry::Primitive& p : chain_.links[static_cast<std::size_t>(l)].collision) {
        out.box_G.extend(geometry::local_aabb(p.shape).transformed(
            X_GB * X_BL[static_cast<std::size_t>(l)] * p.X_FS));
      }
    }
    if (out.box_G.empty()) {
      const std::string& link = chain_.links[static_cast<std::size_t>(joint.child_link)].name;
      throw text_.error(link, "finger link " + in_quotes(link) + " of joint " + in_quotes(name) +
                                  " has no collision geometry; give it the finger's <collision>");
    }
    return out;
  }

  // True if `link` is `ancestor` or hangs from it through fixed joints only.
  bool fixed_below(int link, int ancestor) const {
    while (link != ancestor && link > 0) {
      const ChainJoint& up = chain_.joints[static_cast<std::size_t>(
          chain_.links[static_cast<std::size_t>(link)].parent_joint)];
      if (up.type != JointType::kFixed) return false;
      link = up.parent_link;
    }
    return link == ancestor;
  }

  ParametricGripper fingers(const UrdfReadOptions& options) {
    if (options.finger_joints.size() != 2) {
      throw InputError({text_.source(), 0, 0},
                       "URDF: finger_joints must name the two prismatic finger joints, got " +
                           std::to_string(options.finger_joints.size()));
    }
    constexpr double kTolerance = 1e-6;  // m, and cosines
    std::vector<Pose> X_BL;
    JointVector rest;
    rest.size = static_cast<int>(chain_.arm_joints.size());
    chain_.link_poses(rest, X_BL);  // every joint off the arm, the fingers too, at its rest value
    const Pose X_GB =
        (X_BL[static_cast<std::size_t>(chain_.tool_link)] * options.X_TG).inverse(Eigen::Isometry);
    Finger a = finger(options.finger_joints[0], X_BL, X_GB);
    Finger b = finger(options.finger_joints[1], X_BL, X_GB);
    if (a.joint == b.joint) {
      throw text_.error(a.joint->name, "finger_joints names joint " + in_quotes(a.joint->name) +
                                           " twice; name the two finger joints");
    }
    const auto centre_y = [](const Finger& f) { return 0.5 * (f.box_G.min.y() + f.box_G.max.y()); };
    Finger& left = centre_y(a) >= centre_y(b) ? a : b;  // on G's +y side
    Finger& right = centre_y(a) >= centre_y(b) ? b : a;
    const std::string pair =
        "finger joints " + in_quotes(left.joint->name) + " and " + in_quotes(right.joint->name);
    if ((left.axis_G + right.axis_G).norm() > kTolerance) {
      throw text_.error(right.joint->name,
                        pair + ": their axes in the grasp frame, " + vector_text(left.axis_G) +
                            " and " + vector_text(right.axis_G) +
                            ", are not opposite; a parallel gripper's fingers slide toward "
                            "each other");
    }
    if (std::abs(left.axis_G.y()) < 1.0 - kTolerance) {
      throw text_.error(left.joint->name,
                        pair + " slide along " + vector_text(left.axis_G) +
                            " in the grasp frame, not along its y axis (the closing axis); "
                            "turn the grasp frame with grasp_roll, grasp_pitch, grasp_yaw");
    }
    // The inner faces' y in G at a joint value: the left finger's lowest y, the right's highest.
    const auto left_face = [&](double q) {
      return left.box_G.min.y() + (q - left.rest) * left.axis_G.y();
    };
    const auto right_face = [&](double q) {
      return right.box_G.max.y() + (q - right.rest) * right.axis_G.y();
    };
    const bool left_opens_up = left.axis_G.y() > 0;
    const double left_open = left_face(left_opens_up ? left.joint->upper : left.joint->lower);
    const double left_closed = left_face(left_opens_up ? left.joint->lower : left.joint->upper);
    const bool right_opens_up = right.axis_G.y() < 0;
    const double right_open = right_face(right_opens_up ? right.joint->upper : right.joint->lower);
    const double right_closed =
        right_face(right_opens_up ? right.joint->lower : right.joint->upper);
    ParametricGripper gripper;
    gripper.max_opening = left_open - right_open;
    if (!(gripper.max_opening > kTolerance)) {
      throw text_.error(left.joint->name, pair + ": fully open, the fingers' inner faces are " +
                                              number_text(gripper.max_opening) +
                                              " m apart; check the joint limits");
    }
    if (std::abs(left_open + right_open) > kTolerance) {
      throw text_.error(left.joint->name,
                        pair + ": fully open, the inner faces are at y = " +
                            number_text(left_open) + " and " + number_text(right_open) +
                            " m in the grasp frame, not symmetric about it; tenon's fingers open "
                            "symmetrically: move the grasp frame (grasp_y) to their middle");
    }
    if (left_closed - right_closed > kTolerance) {
      throw text_.error(left.joint->name,
                        pair + ": closed, the inner faces stay " +
                            number_text(left_closed - right_closed) +
                            " m apart; tenon's parallel gripper closes to touching");
    }
    const geometry::Aabb& l = left.box_G;
    const geometry::Aabb& r = right.box_G;
    const bool mirrored = std::abs(l.min.x() - r.min.x()) <= kTolerance &&
                          std::abs(l.max.x() - r.max.x()) <= kTolerance &&
                          std::abs(l.min.z() - r.min.z()) <= kTolerance &&
                          std::abs(l.max.z() - r.max.z()) <= kTolerance &&
                          std::abs((l.max.y() - l.min.y()) - (r.max.y() - r.min.y())) <= kTolerance;
    if (!mirrored) {
      throw text_.error(right.joint->name,
                        pair + ": the finger links' collision boxes in the grasp frame, " +
                            box_text(l) + " and " + box_text(r) +
                            ", are not mirror images across its x-z plane");
    }
    gripper.finger_size = l.max - l.min;
    gripper.finger_center_x = 0.5 * (l.min.x() + l.max.x());
    gripper.finger_center_z = 0.5 * (l.min.z() + l.max.z());
    // The model's finger bodies stand for the finger links from now on.
    for (const Finger* f : {&left, &right}) {
      for (const int link : f->links) {
        chain_.links[static_cast<std::size_t>(link)].collision.clear();
      }
    }
    return gripper;
  }

  static std::string vector_text(const Vec3& v) {
    return "(" + number_text(v.x()) + ", " + number_text(v.y()) + ", " + number_text(v.z()) + ")";
  }
  static std::string box_text(const geometry::Aabb& box) {
    return "[" + vector_text(box.min) + " .. " + vector_text(box.max) + "]";
  }

  const urdf::ModelInterface& model_;
  const UrdfText& text_;
  std::string folder_;
  MeshCollision mesh_collision_ = MeshCollision::kExact;
  KinematicChain chain_;
};

}  // namespace

UrdfRobot parse_urdf_robot(const std::string& xml, const std::string& source,
                           const std::string& mesh_folder, const UrdfReadOptions& options) {
  const UrdfText text(xml, source);
  const urdf::ModelInterfaceSharedPtr model = parse_model(xml, text);
  return ChainBuilder(*model, text, mesh_folder).build(options);
}

KinematicChain parse_urdf(const std::string& xml, const std::string& source,
                          const std::string& mesh_folder, const UrdfReadOptions& options) {
  UrdfReadOptions chain_only = options;
  chain_only.finger_joints.clear();
  return parse_urdf_robot(xml, source, mesh_folder, chain_only).chain;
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

UrdfRobot read_urdf_robot(const std::string& path, const UrdfReadOptions& options) {
  check_urdf_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError({path, 0, 0},
                     "cannot read the URDF file: check the path (relative paths "
                     "are taken from the problem file's folder)");
  }
  std::ostringstream xml;
  xml << in.rdbuf();
  return parse_urdf_robot(xml.str(), path, std::filesystem::path(path).parent_path().string(),
                          options);
}

KinematicChain read_urdf(const std::string& path, const UrdfReadOptions& options) {
  UrdfReadOptions chain_only = options;
  chain_only.finger_joints.clear();
  return read_urdf_robot(path, chain_only).chain;
}

}  // namespace tenon::robot
