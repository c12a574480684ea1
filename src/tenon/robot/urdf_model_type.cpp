// The "urdf" robot model type: a URDF file read into the generic chain model.
#include <cmath>
#include <filesystem>
#include <sstream>

#include "tenon/core/error.h"
#include "tenon/core/text.h"
#include "tenon/robot/chain_robot.h"
#include "tenon/robot/registry.h"
#include "tenon/robot/urdf.h"
#include "tenon/robot/youbot.h"

namespace tenon::robot {
namespace {

RobotOptionSpec number(std::string name, std::string unit, OptionBound bound, double value,
                       std::string help) {
  return {.name = std::move(name),
          .kind = OptionKind::kNumber,
          .unit = std::move(unit),
          .bound = bound,
          .default_value = value,
          .help = std::move(help)};
}

RobotOptionSpec rows(std::string name, std::vector<std::string> fields, std::string help) {
  return {.name = std::move(name),
          .kind = OptionKind::kRows,
          .unit = "",
          .bound = OptionBound::kAny,
          .default_value = OptionRows{},
          .help = std::move(help),
          .row_fields = std::move(fields)};
}

RobotOptionSpec text(std::string name, std::string value, std::string help) {
  return {.name = std::move(name),
          .kind = OptionKind::kText,
          .unit = "",
          .bound = OptionBound::kAny,
          .default_value = std::move(value),
          .help = std::move(help)};
}

std::vector<RobotOptionSpec> urdf_options() {
  const ParametricGripper gripper;
  const ReachabilityMapOptions reach_map;
  return {
      text("urdf", "", "The URDF file, relative to the problem file."),
      text("base_link", "base_link", "The link the arm starts from; fixed to the URDF root."),
      text("tool_link", "tool0", "The link the gripper is mounted on."),
      text("base", "fixed", "fixed (arms on mounts) or mobile (a base on the floor)."),
      rows("mounts", {"x", "y", "yaw_deg"},
           "base: fixed: one mount per arm, a list of [x, y, yaw_deg] (m, m, degrees)."),
      number("mount_height", "m", OptionBound::kNonNegative, 0,
             "base: fixed: height of the mounting surface above the floor."),
      number("grasp_x", "m", OptionBound::kAny, 0, "Grasp frame G in the tool link: x."),
      number("grasp_y", "m", OptionBound::kAny, 0, "Grasp frame G in the tool link: y."),
      number("grasp_z", "m", OptionBound::kAny, 0, "Grasp frame G in the tool link: z."),
      number("grasp_roll", "rad", OptionBound::kAny, 0, "Grasp frame G in the tool link: roll."),
      number("grasp_pitch", "rad", OptionBound::kAny, 0, "Grasp frame G in the tool link: pitch."),
      number("grasp_yaw", "rad", OptionBound::kAny, 0, "Grasp frame G in the tool link: yaw."),
      number("max_gripper_opening", "m", OptionBound::kPositive, gripper.max_opening,
             "Widest distance between the finger inner faces."),
      number("finger_width", "m", OptionBound::kPositive, gripper.finger_size.x(),
             "Finger box size along G's x."),
      number("finger_thickness", "m", OptionBound::kPositive, gripper.finger_size.y(),
             "Finger box size along the closing axis (G's y), outward from the inner face."),
      number("finger_length", "m", OptionBound::kPositive, gripper.finger_size.z(),
             "Finger box size along the approach (G's z)."),
      number("finger_center_x", "m", OptionBound::kAny, 0, "Finger box centre along G's x."),
      number("finger_center_z", "m", OptionBound::kAny, 0, "Finger box centre along G's z."),
      text("mesh_collision", "exact",
           "exact (collision meshes as read) or convex_hull (each mesh's convex hull, faster)."),
      text("finger_joints", "",
           "The URDF's two prismatic finger joints, 'left right': the gripper from the URDF "
           "instead of max_gripper_opening and finger_*."),
      text("self_collision_pairs", "",
           "Body pairs to check, as 'a:b c:d'; replaces the pairs computed from the chain."),
      number("self_collision_samples", "", OptionBound::kPositive, 100,
             "Configurations sampled to find the body pairs that always collide."),
      number("ik_restarts", "", OptionBound::kPositive, 24, "Starts of the numerical IK."),
      number("ik_seed", "", OptionBound::kNonNegative, 1, "Seed of the IK starts and samples."),
      text("analytic_ik", "", "youbot: the youBot's closed-form IK and base placements."),
      number("base_speed", "m/s", OptionBound::kNonNegative, 0,
             "base: mobile: top speed of the base, for timing motions (tenon execute)."),
      number("base_yaw_rate", "rad/s", OptionBound::kNonNegative, 0,
             "base: mobile: top turning rate of the base, for timing motions (tenon execute)."),
      number("reach_map_samples", "", OptionBound::kPositive, reach_map.samples,
             "base: mobile: joint configurations sampled for the inverse-reachability map."),
      number("reach_map_distance_step", "m", OptionBound::kPositive, reach_map.distance_step,
             "base: mobile: the map's bins of G's height and horizontal distance."),
      number("reach_map_angle_step", "rad", OptionBound::kPositive, reach_map.angle_step,
             "base: mobile: the map's bins of G's tilt, heading and bearing."),
  };
}

int whole(const RobotOptionValues& values, const std::string& name) {
  const double value = values.number(name);
  if (value != std::floor(value) || value > 1e9) {
    throw InputError(values.where(name),
                     name + " must be a whole number, got " + number_text(value));
  }
  return static_cast<int>(value);
}

std::vector<std::pair<std::string, std::string>> body_pairs(const RobotOptionValues& values) {
  std::string list = values.text("self_collision_pairs");
  for (char& c : list) c = c == ',' ? ' ' : c;
  std::istringstream in(list);
  std::vector<std::pair<std::string, std::string>> pairs;
  for (std::string pair; in >> pair;) {
    const std::size_t colon = pair.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == pair.size()) {
      throw InputError(
          values.where("self_collision_pairs"),
          "self_collision_pairs: expected body pairs as 'a:b', got " + in_quotes(pair));
    }
    pairs.emplace_back(pair.substr(0, colon), pair.substr(colon + 1));
  }
  return pairs;
}

std::vector<PlanarPose> mounts(const RobotOptionValues& values) {
  std::vector<PlanarPose> poses;
  for (const std::vector<double>& row : values.rows("mounts")) {  // x, y, yaw_deg: checked
    poses.push_back({row[0], row[1], row[2] * kPi / 180});
  }
  return poses;
}

// The names of finger_joints; with them, the parametric gripper's options may not be given too.
std::vector<std::string> finger_joints(const RobotOptionValues& values) {
  std::istringstream in(values.text("finger_joints"));
  std::vector<std::string> names;
  for (std::string name; in >> name;) names.push_back(name);
  if (names.empty()) return names;
  if (names.size() != 2) {
    throw InputError(values.where("finger_joints"),
                     "finger_joints: name the two prismatic finger joints of the URDF, "
                     "'left_joint right_joint'; got " +
                         in_quotes(values.text("finger_joints")));
  }
  for (const char* parametric : {"max_gripper_opening", "finger_width", "finger_thickness",
                                 "finger_length", "finger_center_x", "finger_center_z"}) {
    if (values.where(parametric).line > 0) {
      throw InputError(values.where(parametric),
                       std::string(parametric) +
                           " is given, but finger_joints takes the gripper from the URDF; "
                           "give one or the other");
    }
  }
  return names;
}

MeshCollision mesh_collision(const RobotOptionValues& values) {
  const std::string& given = values.text("mesh_collision");
  if (given == "exact") return MeshCollision::kExact;
  if (given == "convex_hull") return MeshCollision::kConvexHull;
  throw InputError(values.where("mesh_collision"),
                   "mesh_collision must be exact or convex_hull, got " + in_quotes(given));
}

std::string urdf_path(const RobotOptionValues& values) {
  const std::string& given = values.text("urdf");
  if (given.empty()) {
    throw InputError(values.where("urdf"),
                     "robot model 'urdf' needs the option urdf: the URDF file, relative to the "
                     "problem file");
  }
  const std::filesystem::path path(given);
  const std::string& problem_file = values.where("urdf").file;
  if (path.is_absolute() || problem_file.empty()) return given;
  return (std::filesystem::path(problem_file).parent_path() / path).string();
}

ChainRobotOptions chain_options(const RobotOptionValues& values) {
  ChainRobotOptions options;
  const std::string& base = values.text("base");
  if (base != "fixed" && base != "mobile") {
    throw InputError(values.where("base"), "base must be fixed or mobile, got " + in_quotes(base));
  }
  options.base = base == "fixed" ? BaseMode::kFixed : BaseMode::kMobile;
  options.mounts = mounts(values);
  options.mount_height = values.number("mount_height");
  options.X_TG = make_pose_xyz_rpy(values.number("grasp_x"), values.number("grasp_y"),
                                   values.number("grasp_z"), values.number("grasp_roll"),
                                   values.number("grasp_pitch"), values.number("grasp_yaw"));
  options.gripper = {
      .max_opening = values.number("max_gripper_opening"),
      .finger_size = Vec3(values.number("finger_width"), values.number("finger_thickness"),
                          values.number("finger_length")),
      .finger_center_x = values.number("finger_center_x"),
      .finger_center_z = values.number("finger_center_z")};
  options.self_collision_pairs = body_pairs(values);
  options.self_collision_samples = whole(values, "self_collision_samples");
  options.ik_restarts = whole(values, "ik_restarts");
  options.base_speed = values.number("base_speed");
  options.base_yaw_rate = values.number("base_yaw_rate");
  options.seed = static_cast<std::uint64_t>(whole(values, "ik_seed"));
  options.reach_map = {.samples = whole(values, "reach_map_samples"),
                       .distance_step = values.number("reach_map_distance_step"),
                       .angle_step = values.number("reach_map_angle_step"),
                       .seed = options.seed};
  options.cache_dir = user_cache_dir();
  const auto in_range = [&values](const std::string& name, double low, double high,
                                  const std::string& range) {
    const double value = values.number(name);
    if (!(value >= low && value <= high)) {
      throw InputError(values.where(name),
                       name + " must be between " + range + ", got " + number_text(value));
    }
  };
  in_range("reach_map_distance_step", 1e-3, 10, "0.001 and 10 m");
  in_range("reach_map_angle_step", 2 * kPi / 1023, kPi, "2 pi / 1023 and pi rad");
  const std::string& analytic = values.text("analytic_ik");
  if (analytic == "youbot") {
    options.analytic = make_youbot({.max_gripper_opening = options.gripper.max_opening});
  } else if (!analytic.empty()) {
    throw InputError(
        values.where("analytic_ik"),
        "analytic_ik: tenon has the closed form of youbot only, got " + in_quotes(analytic));
  }
  return options;
}

}  // namespace

RobotModelType urdf_model_type() {
  return {.name = "urdf",
          .description =
              "A robot read from a URDF file: a fixed arm or a mobile manipulator "
              "(docs/robots.md)",
          .options = urdf_options(),
          .make = [](const RobotOptionValues& values) {
            ChainRobotOptions options = chain_options(values);
            const std::string path = urdf_path(values);
            options.name = "urdf:" + std::filesystem::path(path).stem().string();
            UrdfRobot robot = read_urdf_robot(path, {.base_link = values.text("base_link"),
                                                     .tool_link = values.text("tool_link"),
                                                     .mesh_collision = mesh_collision(values),
                                                     .finger_joints = finger_joints(values),
                                                     .X_TG = options.X_TG});
            if (robot.gripper) {
              options.gripper = *robot.gripper;
              if (options.analytic != nullptr) {
                options.analytic =
                    make_youbot({.max_gripper_opening = options.gripper.max_opening});
              }
            }
            return make_chain_robot(std::move(robot.chain), options);
          }};
}

}  // namespace tenon::robot
