// Robots from URDF files: the numerical IK per solve (and the solutions it finds per reachable
// pose) against the youBot's closed form; the mobile UR5e-class arm's reachability map (built cold,
// read warm from its cache file) and its base placements per gripper pose; and domain building for
// the cells of fixed and of mobile arms against the chair.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tenon/core/random.h"
#include "tenon/domain/domain.h"
#include "tenon/geometry/collision.h"
#include "tenon/io/problem_yaml.h"
#include "tenon/robot/chain_robot.h"
#include "tenon/robot/urdf.h"
#include "tenon/robot/youbot.h"

namespace {

using namespace tenon;
using namespace tenon::robot;

const std::string kSource = TENON_SOURCE_DIR;

std::shared_ptr<const RobotModel> ur5e() {
  ChainRobotOptions options;
  options.X_TG = make_pose(Vec3(0, 0, 0.095));
  return make_chain_robot(
      read_urdf(kSource + "/data/robots/ur5e/ur5e.urdf", {"base_link", "tool0"}), options);
}

std::shared_ptr<const RobotModel> youbot_urdf() {
  ChainRobotOptions options;
  options.X_TG = make_pose(Vec3(0.004, 0, 0.0564));
  options.gripper.max_opening = 0.023;
  return make_chain_robot(
      read_urdf(kSource + "/data/robots/youbot/youbot.urdf", {"base_link", "arm_link_5"}), options);
}

// Reachable gripper poses: forward kinematics of random joint values, from the origin.
std::vector<Pose> reachable_poses(const RobotModel& robot, int count) {
  Rng rng(1234);
  std::vector<Pose> poses;
  for (int s = 0; s < count; ++s) {
    RobotConfiguration q;
    q.arm.size = robot.num_arm_joints();
    for (int i = 0; i < q.arm.size; ++i) {
      const JointLimit& limit = robot.joint_limits()[static_cast<std::size_t>(i)];
      q.arm[i] = rng.uniform(limit.lower, limit.upper);
    }
    poses.push_back(robot.gripper_pose(q));
  }
  return poses;
}

void solve_all(benchmark::State& state, const RobotModel& robot) {
  const std::vector<Pose> poses = reachable_poses(robot, 256);
  std::size_t i = 0, solutions = 0, solves = 0;
  for (auto _ : state) {
    const auto found = robot.inverse_kinematics(poses[i], {});
    solutions += found.size();
    ++solves;
    i = (i + 1) % poses.size();
  }
  state.counters["solutions_per_pose"] =
      static_cast<double>(solutions) / static_cast<double>(solves);
}

void BM_IkUr5eNumerical(benchmark::State& state) {
  solve_all(state, *ur5e());
}
BENCHMARK(BM_IkUr5eNumerical)->Unit(benchmark::kMicrosecond);

void BM_IkYouBotNumerical(benchmark::State& state) {
  solve_all(state, *youbot_urdf());
}
BENCHMARK(BM_IkYouBotNumerical)->Unit(benchmark::kMicrosecond);

void BM_IkYouBotClosedForm(benchmark::State& state) {
  solve_all(state, *make_youbot());
}
BENCHMARK(BM_IkYouBotClosedForm)->Unit(benchmark::kMicrosecond);

KinematicChain ur5e_mobile_chain() {
  return read_urdf(kSource + "/data/robots/ur5e-mobile/ur5e-mobile.urdf",
                   {"base_footprint", "tool0"});
}

ChainRobotOptions ur5e_mobile_options(const std::string& cache_dir) {
  ChainRobotOptions options;
  options.base = BaseMode::kMobile;
  options.X_TG = make_pose(Vec3(0, 0, 0.095));
  options.ik_restarts = 4;
  options.cache_dir = cache_dir;
  return options;
}

std::string bench_cache_dir() {
  return (std::filesystem::temp_directory_path() / "tenon-bench-reachability").string();
}

// The map built from nothing (no cache folder): sampling and binning.
void BM_ReachMapBuildCold(benchmark::State& state) {
  const KinematicChain chain = ur5e_mobile_chain();
  std::size_t cells = 0;
  for (auto _ : state) {
    const auto robot = make_chain_robot(chain, ur5e_mobile_options(""));
    cells = chain_robot_map(*robot).map->cells().size();
  }
  state.counters["cells"] = static_cast<double>(cells);
}
BENCHMARK(BM_ReachMapBuildCold)->Unit(benchmark::kMillisecond);

// The map read back from its cache file (written once before timing).
void BM_ReachMapLoadWarm(benchmark::State& state) {
  const KinematicChain chain = ur5e_mobile_chain();
  const std::string folder = bench_cache_dir();
  (void)make_chain_robot(chain, ur5e_mobile_options(folder));
  int read = 0, runs = 0;
  for (auto _ : state) {
    const auto robot = make_chain_robot(chain, ur5e_mobile_options(folder));
    read += chain_robot_map(*robot).origin == MapOrigin::kRead ? 1 : 0;
    ++runs;
  }
  state.counters["read_from_cache"] = static_cast<double>(read) / runs;
}
BENCHMARK(BM_ReachMapLoadWarm)->Unit(benchmark::kMillisecond);

// Base placements of reachable gripper poses at the default resolution and at cell-mobile's.
void BM_BasePlacementsUr5eMobile(benchmark::State& state) {
  const auto robot = make_chain_robot(ur5e_mobile_chain(), ur5e_mobile_options(bench_cache_dir()));
  const std::vector<Pose> poses = reachable_poses(*robot, 64);
  const BasePlacementResolution resolution{state.range(0) / 1000.0,
                                           static_cast<double>(state.range(1)) * kPi / 180};
  std::size_t i = 0, placements = 0, calls = 0;
  for (auto _ : state) {
    placements += robot->base_placements(poses[i], resolution).size();
    ++calls;
    i = (i + 1) % poses.size();
  }
  state.counters["placements_per_pose"] =
      static_cast<double>(placements) / static_cast<double>(calls);
  state.counters["work_bound"] = robot->base_placement_work_bound(resolution);
}
BENCHMARK(BM_BasePlacementsUr5eMobile)
    ->Args({40, 20})
    ->Args({150, 45})
    ->Unit(benchmark::kMillisecond);

void build_domains_of(benchmark::State& state, const std::string& example) {
  const scene::Problem problem = io::load_problem(kSource + "/examples/" + example);
  domain::DomainOptions options;
  options.discretization = problem.discretization;
  options.threads = 1;
  for (auto _ : state) {
    const domain::Domains domains = domain::build_domains(problem, options);
    benchmark::DoNotOptimize(domains.variables.data());
  }
}

void BM_DomainsCellArms(benchmark::State& state) {
  build_domains_of(state, "cell-arms.yaml");
}
BENCHMARK(BM_DomainsCellArms)->Unit(benchmark::kMillisecond)->Iterations(1);

// With the map in the cache (the first run of the example builds it).
void BM_DomainsCellMobile(benchmark::State& state) {
  build_domains_of(state, "cell-mobile.yaml");
}
BENCHMARK(BM_DomainsCellMobile)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_DomainsChair(benchmark::State& state) {
  build_domains_of(state, "chair.yaml");
}
BENCHMARK(BM_DomainsChair)->Unit(benchmark::kMillisecond)->Iterations(1);

// A URDF link whose collision is a non-convex mesh (the chair's back panel with its hole), against
// a box probe at random poses in and up to 5 cm around its bounding box: collision time with the
// mesh as read against its convex hull (mesh_collision: convex_hull). Counter "hits": probes that
// collide; the hull's are a superset.
void collide_mesh_link(benchmark::State& state, MeshCollision meshes) {
  const std::string xml = R"(<robot name="panel"><link name="base"/>
    <link name="panel"><collision><geometry>
      <mesh filename="meshes/back_with_hole.stl" scale="0.001 0.001 0.001"/>
    </geometry></collision></link>
    <joint name="turn" type="revolute"><parent link="base"/><child link="panel"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
  const KinematicChain chain =
      parse_urdf(xml, "panel.urdf", kSource + "/examples",
                 {.base_link = "base", .tool_link = "panel", .mesh_collision = meshes});
  const geometry::CollisionBody link("panel", chain.links[1].collision);
  const geometry::CollisionBody probe(
      "probe", {{geometry::Box{Vec3(0.03, 0.02, 0.05)}, Pose::Identity(), ""}});
  const geometry::Aabb box = link.local_aabb();
  Rng rng(7);
  std::vector<Pose> poses;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p(rng.uniform(box.min.x() - 0.05, box.max.x() + 0.05),
                 rng.uniform(box.min.y() - 0.05, box.max.y() + 0.05),
                 rng.uniform(box.min.z() - 0.05, box.max.z() + 0.05));
    poses.push_back(
        make_pose(p, rot_rpy(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3))));
  }
  int hits = 0;
  for (auto _ : state) {
    hits = 0;
    for (const Pose& X : poses) hits += geometry::intersects(link, Pose::Identity(), probe, X);
    benchmark::DoNotOptimize(hits);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(poses.size()));
  state.counters["hits"] = hits;
  state.counters["triangles"] = static_cast<double>(
      std::get<std::shared_ptr<const geometry::TriangleMesh>>(chain.links[1].collision[0].shape)
          ->triangles.size());
}

void BM_MeshLinkCollisionExact(benchmark::State& state) {
  collide_mesh_link(state, MeshCollision::kExact);
}
BENCHMARK(BM_MeshLinkCollisionExact)->Unit(benchmark::kMicrosecond);

void BM_MeshLinkCollisionConvexHull(benchmark::State& state) {
  collide_mesh_link(state, MeshCollision::kConvexHull);
}
BENCHMARK(BM_MeshLinkCollisionConvexHull)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
