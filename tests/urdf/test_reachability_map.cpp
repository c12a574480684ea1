// The inverse-reachability map of an arm on a planar base: its cache file, and the base placements
// it gives a mobile URDF robot.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tenon/core/error.h"
#include "tenon/core/random.h"
#include "tenon/io/problem_yaml.h"
#include "urdf/urdf_fixtures.h"

namespace tenon::robot {
namespace {

namespace fs = std::filesystem;

// A small map: enough for the cache tests, built in a fraction of a second.
ReachabilityMapOptions small_map() {
  ReachabilityMapOptions options;
  options.samples = 20'000;
  return options;
}

fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::path(TENON_BINARY_DIR) / "reachability-tests" / name;
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

void write_bytes(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

CachedReachabilityMap cached(const KinematicChain& chain, const std::string& folder,
                             const std::string& description = "ur5e-mobile") {
  const Pose X_TG = testing::ur5e_options().X_TG;
  return cached_reachability_map(chain, X_TG, Pose::Identity(), small_map(), description, folder);
}

TEST(ReachabilityMap, WrittenOnFirstUseAndReadOnTheSecond) {
  const fs::path folder = fresh_folder("first-second");
  const KinematicChain chain = testing::ur5e_mobile_chain();
  const CachedReachabilityMap first = cached(chain, folder.string());
  EXPECT_EQ(first.origin, MapOrigin::kComputed);
  EXPECT_TRUE(first.warning.empty()) << first.warning;
  ASSERT_TRUE(fs::is_regular_file(first.file)) << first.file;
  EXPECT_EQ(fs::path(first.file).parent_path(), folder);
  const auto written = fs::last_write_time(first.file);
  const CachedReachabilityMap second = cached(chain, folder.string());
  EXPECT_EQ(second.origin, MapOrigin::kRead);
  EXPECT_EQ(second.file, first.file);
  EXPECT_EQ(fs::last_write_time(second.file), written);  // read, not written again
  // The same map whether computed or read.
  EXPECT_TRUE(*first.map == *second.map);
  EXPECT_GT(first.map->cells().size(), 1000u);
  // Only the cache file is left in the folder (the temporary one was renamed).
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(ReachabilityMap, Deterministic) {
  const KinematicChain chain = testing::ur5e_mobile_chain();
  const CachedReachabilityMap a = cached(chain, ""), b = cached(chain, "");
  EXPECT_TRUE(a.file.empty());
  EXPECT_TRUE(*a.map == *b.map);
  ReachabilityMapOptions other = small_map();
  other.seed = 2;
  const ReachabilityMap c =
      ReachabilityMap::build(chain, testing::ur5e_options().X_TG, Pose::Identity(), other);
  EXPECT_FALSE(*a.map == c);
}

// A damaged file (a flipped byte, a truncated file, another format version, garbage) is never
// trusted: the map is rebuilt, equal to the original, and the file replaced.
TEST(ReachabilityMap, CorruptFileIsRecomputed) {
  const fs::path folder = fresh_folder("corrupt");
  const KinematicChain chain = testing::ur5e_mobile_chain();
  const CachedReachabilityMap original = cached(chain, folder.string());
  const std::string good = bytes_of(original.file);
  ASSERT_GT(good.size(), 200u);
  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x10);
  std::string version = good;
  version[8] = static_cast<char>(version[8] + 1);  // the format version follows the magic
  for (const std::string& damaged : {flipped, good.substr(0, good.size() - 3), good.substr(0, 20),
                                     version, std::string("not a map"), std::string()}) {
    write_bytes(original.file, damaged);
    const CachedReachabilityMap again = cached(chain, folder.string());
    EXPECT_EQ(again.origin, MapOrigin::kComputed) << damaged.size();
    EXPECT_TRUE(*again.map == *original.map);
    EXPECT_EQ(bytes_of(original.file), good);
  }
  // parse() itself refuses a map under another key.
  EXPECT_FALSE(
      ReachabilityMap::parse(good, 12345, static_cast<int>(chain.arm_joints.size())).has_value());
}

// A changed URDF is another file, under another key; so is another map option.
TEST(ReachabilityMap, ChangedUrdfGetsANewKey) {
  const fs::path folder = fresh_folder("changed");
  std::string text = bytes_of(testing::kRobots + "ur5e-mobile/ur5e-mobile.urdf");
  const std::string d1 = "<origin xyz=\"0 0 0.1625\"";
  ASSERT_NE(text.find(d1), std::string::npos);
  const fs::path copy = folder / "ur5e-mobile.urdf";
  write_bytes(copy, text);
  ChainRobotOptions options = testing::ur5e_mobile_options();
  options.reach_map = small_map();
  options.cache_dir = folder.string();
  const auto same = make_chain_robot(testing::ur5e_mobile_chain(copy.string()), options);
  text.replace(text.find(d1), d1.size(), "<origin xyz=\"0 0 0.1700\"");
  write_bytes(copy, text);
  const auto changed = make_chain_robot(testing::ur5e_mobile_chain(copy.string()), options);
  const ChainRobotMapInfo a = chain_robot_map(*same), b = chain_robot_map(*changed);
  ASSERT_NE(a.map, nullptr);
  ASSERT_NE(b.map, nullptr);
  EXPECT_NE(a.file, b.file);
  EXPECT_EQ(b.origin, MapOrigin::kComputed);
  EXPECT_NE(reachability_cache_key("urdf text", small_map(), 6),
            reachability_cache_key("urdf text ", small_map(), 6));
  ReachabilityMapOptions finer = small_map();
  finer.distance_step /= 2;
  EXPECT_NE(reachability_cache_key("urdf text", small_map(), 6),
            reachability_cache_key("urdf text", finer, 6));
  // The original file read again is the first map, read from its cache.
  text.replace(text.find("<origin xyz=\"0 0 0.1700\""), d1.size(), d1);
  write_bytes(copy, text);
  const auto back = make_chain_robot(testing::ur5e_mobile_chain(copy.string()), options);
  EXPECT_EQ(chain_robot_map(*back).file, a.file);
  EXPECT_EQ(chain_robot_map(*back).origin, MapOrigin::kRead);
}

// A folder that cannot be written loses the cache, not the map.
TEST(ReachabilityMap, UnwritableFolderOnlyLosesTheCache) {
  const fs::path folder = fresh_folder("unwritable");
  write_bytes(folder / "a-file", "x");
  const CachedReachabilityMap result =
      cached(testing::ur5e_mobile_chain(), (folder / "a-file" / "cache").string());
  ASSERT_NE(result.map, nullptr);
  EXPECT_EQ(result.origin, MapOrigin::kComputed);
  EXPECT_NE(result.warning.find("cannot write the reachability map cache"), std::string::npos)
      << result.warning;
  EXPECT_GT(result.map->cells().size(), 1000u);
}

TEST(ReachabilityMap, UserCacheFolder) {
  const char* saved = std::getenv("TENON_CACHE_DIR");
  const std::string restore = saved != nullptr ? saved : "";
  setenv("TENON_CACHE_DIR", "/some/cache", 1);
  EXPECT_EQ(user_cache_dir(), "/some/cache");
  unsetenv("TENON_CACHE_DIR");
  setenv("XDG_CACHE_HOME", "/xdg", 1);
  EXPECT_EQ(user_cache_dir(), "/xdg/tenon");
  unsetenv("XDG_CACHE_HOME");
  setenv("HOME", "/home/someone", 1);
  EXPECT_EQ(user_cache_dir(), "/home/someone/.cache/tenon");
  if (!restore.empty()) setenv("TENON_CACHE_DIR", restore.c_str(), 1);
}

// The UR5e's shoulder turns about a vertical axis through whole turns: the map bins no bearing,
// and its pivot is the arm's mount on the platform.
TEST(ReachabilityMap, PivotIsTheShoulderAxis) {
  const CachedReachabilityMap result = cached(testing::ur5e_mobile_chain(), "");
  EXPECT_TRUE(result.map->bearing_free());
  EXPECT_NEAR(result.map->pivot().x(), 0.30, 1e-12);
  EXPECT_NEAR(result.map->pivot().y(), 0.0, 1e-12);
  // Reach: the arm's 0.85 m plus the wrist and the grasp offset, at most.
  EXPECT_GT(result.map->max_reach(), 0.8);
  EXPECT_LT(result.map->max_reach(), 1.2);
}

RobotConfiguration random_configuration(const RobotModel& model, Rng& rng) {
  RobotConfiguration q;
  q.base = {rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-kPi, kPi)};
  q.arm.size = model.num_arm_joints();
  for (int i = 0; i < q.arm.size; ++i) {
    const JointLimit& limit = model.joint_limits()[static_cast<std::size_t>(i)];
    q.arm[i] = rng.uniform(limit.lower, limit.upper);
  }
  return q;
}

// Poses known reachable (forward kinematics of random configurations from random base poses):
// base placements exist for nearly all of them, every one has an IK solution, and every solution
// puts G at the pose within 1e-6, inside the limits. No more placements than the work bound.
TEST(MobileUr5e, PlacementsReachThePose) {
  ChainRobotOptions options = testing::ur5e_mobile_options();
  const auto model = make_chain_robot(testing::ur5e_mobile_chain(), options);
  const BasePlacementResolution resolution{0.1, 45.0 * kPi / 180};
  const double bound = model->base_placement_work_bound(resolution);
  Rng rng(7);
  int poses = 0, placed = 0, checked = 0;
  std::size_t placements = 0;
  double worst = 0;
  for (int s = 0; s < 60; ++s) {
    const RobotConfiguration q = random_configuration(*model, rng);
    const Pose X_WG = model->gripper_pose(q);
    ++poses;
    const std::vector<PlanarPose> bases = model->base_placements(X_WG, resolution);
    EXPECT_LE(static_cast<double>(bases.size()), bound);
    placements += bases.size();
    if (!bases.empty()) ++placed;
    // Every placement of the first poses, a few of the others.
    const std::size_t every = s < 6 ? 1 : 17;
    for (std::size_t b = 0; b < bases.size(); b += every) {
      const auto solutions = model->inverse_kinematics(X_WG, bases[b]);
      ASSERT_FALSE(solutions.empty()) << "pose " << s << " base " << b;
      for (const IkSolution& solution : solutions) {
        const RobotConfiguration reached{bases[b], solution.arm, 0.0};
        EXPECT_TRUE(model->within_limits(solution.arm));
        worst = std::max({worst, translation_distance(model->gripper_pose(reached), X_WG),
                          rotation_distance(model->gripper_pose(reached), X_WG)});
      }
      ++checked;
    }
  }
  EXPECT_LE(worst, 1e-6);
  EXPECT_GE(placed, poses * 9 / 10) << placed << " of " << poses;
  std::printf(
      "[ figures  ] ur5e-mobile, %d reachable poses: %d with placements, %.1f placements per "
      "pose (work bound %.0f), %d checked by IK, worst error %.2g\n",
      poses, placed, static_cast<double>(placements) / poses, bound, checked, worst);
}

// The same model twice gives the same placements and IK.
TEST(MobileUr5e, PlacementsAreDeterministic) {
  const auto a = make_chain_robot(testing::ur5e_mobile_chain(), testing::ur5e_mobile_options());
  const auto b = make_chain_robot(testing::ur5e_mobile_chain(), testing::ur5e_mobile_options());
  Rng rng(11);
  const Pose X_WG = a->gripper_pose(random_configuration(*a, rng));
  const BasePlacementResolution resolution{0.1, 60.0 * kPi / 180};
  const auto pa = a->base_placements(X_WG, resolution), pb = b->base_placements(X_WG, resolution);
  ASSERT_EQ(pa.size(), pb.size());
  ASSERT_FALSE(pa.empty());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i].x, pb[i].x);
    EXPECT_EQ(pa[i].y, pb[i].y);
    EXPECT_EQ(pa[i].yaw, pb[i].yaw);
  }
  const auto sa = a->inverse_kinematics(X_WG, pa[0]), sb = b->inverse_kinematics(X_WG, pa[0]);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) EXPECT_EQ(sa[i].arm.values, sb[i].arm.values);
}

// Too far above the floor for the arm, or a bad resolution.
TEST(MobileUr5e, UnreachableAndBadResolution) {
  const auto model = make_chain_robot(testing::ur5e_mobile_chain(), testing::ur5e_mobile_options());
  EXPECT_TRUE(model->base_placements(make_pose(Vec3(0, 0, 3.0)), {0.1, 0.5}).empty());
  EXPECT_THROW((void)model->base_placements(Pose::Identity(), {0.0, 0.5}), InputError);
  EXPECT_THROW((void)model->base_placement_work_bound({0.1, -1.0}), InputError);
}

// Map options out of range are refused at their line of the problem file, before any map is built.
TEST(MobileUr5e, MapOptionsOutOfRangeAreRefused) {
  const std::string example = std::string(TENON_SOURCE_DIR) + "/examples/cell-mobile.yaml";
  std::string text = bytes_of(example);
  const std::string restarts = "  ik_restarts: 4\n";
  ASSERT_NE(text.find(restarts), std::string::npos);
  for (const char* bad :
       {"reach_map_angle_step: 0.001", "reach_map_distance_step: 20", "reach_map_samples: 1.5"}) {
    std::string changed = text;
    changed.replace(changed.find(restarts), restarts.size(), restarts + "  " + bad + "\n");
    try {
      io::load_problem_from_string(changed, example);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find(':'));
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("cell-mobile.yaml:"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace tenon::robot
