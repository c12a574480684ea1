#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tenon/robot/kinematic_chain.h"
#include "tenon/robot/robot_model.h"

namespace tenon::robot {

// How finely an inverse-reachability map is sampled and binned. Every field changes the map, so
// every field is part of its cache key.
struct ReachabilityMapOptions {
  int samples = 300'000;                 // joint configurations drawn inside the limits
  double distance_step = 0.08;           // m: bins of G's height and horizontal distance
  double angle_step = 25.0 * kPi / 180;  // rad: bins of G's tilt, heading and bearing
  std::uint64_t seed = 1;                // of the joint configurations
};

// Where an arm on a planar base reaches, as the base poses from which a gripper pose is
// reachable (an inverse-reachability map).
//
// The map is built with the base at the origin of its floor frame F (the floor under the base,
// z up): it draws joint configurations inside the limits, computes the grasp frame G by forward
// kinematics and bins each X_FG by what a planar base motion does not change and by where the
// base stands relative to G:
//   * h, G's height above the floor;
//   * the tilt: the up direction expressed in G (a unit vector, binned on rings of the sphere);
//   * r, the horizontal distance of G from the pivot (the first joint's axis when it is vertical,
//     else F's origin);
//   * alpha, the heading of G's horizontal frame H relative to the line from the pivot to G (H's
//     x axis is the horizontal projection of the G axis least aligned with the tilt bin's centre);
//   * beta, the bearing of G from the pivot in F; not binned when the first joint turns about a
//     vertical axis through a whole turn, since that joint then moves G to every bearing.
// Each occupied cell keeps the first configuration that landed in it (a start for the numerical
// IK). The cells are sorted by key, so the map depends on the chain, X_TG, X_FB and the options
// only.
class ReachabilityMap {
 public:
  static constexpr std::uint32_t kFormatVersion = 1;

  struct Cell {
    std::uint64_t key = 0;
    std::array<float, kMaxArmJoints> q{};  // the configuration that first landed here
    float bearing = 0;                     // its beta (rad)
  };

  // Where a gripper pose X_FG falls in the map.
  struct Place {
    std::uint64_t key = 0;
    std::uint64_t prefix = 0;  // the bins of height and tilt: what the base cannot change
    double bearing = 0;        // beta (rad)
  };

  // The gripper pose's horizontal frame H: what base_placements() turns around.
  struct Heading {
    std::uint64_t prefix = 0;
    Vec3 p_F = Vec3::Zero();  // G's position
    double heading = 0;       // H's x axis, about +z (rad)
  };

  // X_FB: the base link in F.
  static ReachabilityMap build(const KinematicChain& chain, const Pose& X_TG, const Pose& X_FB,
                               const ReachabilityMapOptions& options);

  [[nodiscard]] Place place(const Pose& X_FG) const;
  [[nodiscard]] Heading heading(const Pose& X_FG) const;
  [[nodiscard]] const Cell* find(std::uint64_t key) const;
  // True if some cell has this height and tilt.
  [[nodiscard]] bool has_prefix(std::uint64_t prefix) const;
  // A start for the IK of X_FG: the configuration of its cell, the first joint turned to X_FG's
  // bearing when beta is not binned; none if the cell is empty.
  [[nodiscard]] std::optional<JointVector> seed(const Pose& X_FG) const;

  [[nodiscard]] const ReachabilityMapOptions& options() const { return options_; }
  [[nodiscard]] const std::vector<Cell>& cells() const { return cells_; }
  [[nodiscard]] bool bearing_free() const { return bearing_free_; }
  // The pivot in F (x, y); z unused.
  [[nodiscard]] const Vec3& pivot() const { return pivot_; }
  // The farthest horizontal distance of G from the pivot over the cells (m, a bin's far edge).
  [[nodiscard]] double max_reach() const;
  // Angle bins around a turn (alpha, beta): the step is 2 pi / angle_bins() <= angle_step.
  [[nodiscard]] int angle_bins() const;

  // The map as bytes: a header (magic, format version, cache key, sizes, options), the cells, and
  // an FNV-1a checksum of all that comes before it.
  [[nodiscard]] std::string serialize(std::uint64_t cache_key) const;
  // The map from serialize()'s bytes, or none when the magic, version, key, size or checksum does
  // not match what is expected.
  static std::optional<ReachabilityMap> parse(std::string_view bytes, std::uint64_t cache_key,
                                              int joints);

  friend bool operator==(const ReachabilityMap& a, const ReachabilityMap& b);

 private:
  ReachabilityMapOptions options_;
  int joints_ = 0;
  bool bearing_free_ = false;
  double pivot_sign_ = 1;  // +1 when the first joint's axis is +z, -1 when -z
  double joint0_lower_ = 0, joint0_upper_ = 0;
  Vec3 pivot_ = Vec3::Zero();
  int max_r_bin_ = -1;
  std::vector<Cell> cells_;
  // The rings of the tilt sphere (from angle_step): ring i covers polar angles
  // [i, i + 1) * ring_step_ and has ring_count_[i] azimuth bins, numbered from ring_offset_[i].
  void init_rings();
  double ring_step_ = 0;
  std::vector<int> ring_offset_, ring_count_;
};

// 64-bit FNV-1a.
std::uint64_t fnv1a(std::string_view bytes, std::uint64_t hash = 0xcbf29ce484222325ULL);

// The user cache folder: $TENON_CACHE_DIR if set, else $XDG_CACHE_HOME/tenon, else
// $HOME/.cache/tenon; empty when none of them is set.
std::string user_cache_dir();

enum class MapOrigin { kComputed, kRead };

struct CachedReachabilityMap {
  std::shared_ptr<const ReachabilityMap> map;
  MapOrigin origin = MapOrigin::kComputed;
  std::string file;     // the cache file, empty without a cache folder
  std::string warning;  // why the cache could not be read or written, if so
};

// The map from the cache file keyed by `description` (the robot description's text and every
// option outside the map's that changes it) and the map options, else built and written there
// (a temporary file renamed into place). A file that does not parse is rebuilt and replaced; a
// folder that cannot be written only loses the cache.
CachedReachabilityMap cached_reachability_map(const KinematicChain& chain, const Pose& X_TG,
                                              const Pose& X_FB,
                                              const ReachabilityMapOptions& options,
                                              std::string_view description,
                                              const std::string& cache_dir);

// The cache file name for a key, "reachability-<16 hex digits>.bin".
std::string reachability_file_name(std::uint64_t cache_key);
// The cache key of a description and the map options.
std::uint64_t reachability_cache_key(std::string_view description,
                                     const ReachabilityMapOptions& options, int joints);

}  // namespace tenon::robot
