#include "tenon/robot/reachability_map.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <unordered_map>

#include "tenon/core/error.h"
#include "tenon/core/random.h"
#include "tenon/core/text.h"

namespace tenon::robot {
namespace {

constexpr double kTwoPi = 2 * kPi;
constexpr char kMagic[8] = {'T', 'E', 'N', 'O', 'N', 'I', 'R', 'M'};
constexpr std::uint32_t kEndianProbe = 0x01020304;
constexpr int kHeightOffset = 1 << 15;  // height bins are stored as 16 unsigned bits
constexpr int kMaxRadiusBin = (1 << 12) - 1;
constexpr int kMaxAngleBins = (1 << 10) - 1;
constexpr double kVertical = 1e-9;  // |x|, |y| of a unit axis taken as vertical

int bin_of(double value, double step, int bins) {
  return std::clamp(static_cast<int>(std::floor(value / step)), 0, bins - 1);
}

double turn(double angle) {  // into [0, 2 pi)
  const double a = angle - kTwoPi * std::floor(angle / kTwoPi);
  return a >= kTwoPi ? 0.0 : a;
}

// The tilt bin of the up direction u in G, and the G axis least aligned with the bin's centre
// (whose horizontal projection is H's x axis).
struct Tilt {
  int bin = 0;
  int reference_axis = 0;
};

Tilt tilt_of(const Vec3& u, double ring_step, const std::vector<int>& ring_offset,
             const std::vector<int>& ring_count) {
  const double theta = std::acos(std::clamp(u.z(), -1.0, 1.0));
  const int num = static_cast<int>(ring_count.size());
  const int ring = bin_of(theta, ring_step, num);
  const int azimuths = ring_count[static_cast<std::size_t>(ring)];
  const double azimuth_step = kTwoPi / azimuths;
  const int j = bin_of(turn(std::atan2(u.y(), u.x())), azimuth_step, azimuths);
  const double theta_c = (ring + 0.5) * ring_step, phi_c = (j + 0.5) * azimuth_step;
  const Vec3 centre(std::sin(theta_c) * std::cos(phi_c), std::sin(theta_c) * std::sin(phi_c),
                    std::cos(theta_c));
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(centre[k]) < std::abs(centre[axis])) axis = k;
  }
  return {ring_offset[static_cast<std::size_t>(ring)] + j, axis};
}

void check_options(const ReachabilityMapOptions& options, const std::string& source) {
  const auto refuse = [&](const std::string& what) {
    throw InputError({source, 0, 0}, "reachability map: " + what);
  };
  if (options.samples < 1) refuse("reach_map_samples must be at least 1");
  if (!(options.distance_step >= 1e-3 && options.distance_step <= 10)) {
    refuse("reach_map_distance_step must be between 0.001 and 10 m, got " +
           number_text(options.distance_step));
  }
  if (!(options.angle_step >= kTwoPi / kMaxAngleBins && options.angle_step <= kPi)) {
    refuse("reach_map_angle_step must be between 2 pi / 1023 and pi rad, got " +
           number_text(options.angle_step));
  }
}

template <typename T>
void put(std::string& out, const T& value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

template <typename T>
bool get(std::string_view in, std::size_t& at, T& value) {
  if (at + sizeof(T) > in.size()) return false;
  std::memcpy(&value, in.data() + at, sizeof(T));
  at += sizeof(T);
  return true;
}

std::size_t cell_bytes(int joints) {
  return sizeof(std::uint64_t) + sizeof(float) * (static_cast<std::size_t>(joints) + 1);
}

}  // namespace

std::uint64_t fnv1a(std::string_view bytes, std::uint64_t hash) {
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

// Ring i covers polar angles [i, i + 1) * pi / rings, divided into about as many azimuth bins
// as make them angle_step wide; a polar cap is one bin.
void ReachabilityMap::init_rings() {
  const int num = std::max(1, static_cast<int>(std::ceil(kPi / options_.angle_step - 1e-9)));
  ring_step_ = kPi / num;
  ring_offset_.clear();
  ring_count_.clear();
  int next = 0;
  for (int i = 0; i < num; ++i) {
    const double theta = (i + 0.5) * ring_step_;
    const int azimuths =
        std::max(1, static_cast<int>(std::ceil(kTwoPi * std::sin(theta) / ring_step_)));
    ring_offset_.push_back(next);
    ring_count_.push_back(azimuths);
    next += azimuths;
  }
}

int ReachabilityMap::angle_bins() const {
  return std::min(kMaxAngleBins, static_cast<int>(std::ceil(kTwoPi / options_.angle_step - 1e-9)));
}

double ReachabilityMap::max_reach() const {
  return (max_r_bin_ + 1) * options_.distance_step;
}

ReachabilityMap::Heading ReachabilityMap::heading(const Pose& X_FG) const {
  const Vec3 up_G = X_FG.linear().row(2).transpose();
  const Tilt tilt = tilt_of(up_G, ring_step_, ring_offset_, ring_count_);
  const Vec3 axis_F = X_FG.linear().col(tilt.reference_axis);
  Heading h;
  h.p_F = X_FG.translation();
  h.heading = std::atan2(axis_F.y(), axis_F.x());
  const int height = static_cast<int>(std::floor(h.p_F.z() / options_.distance_step));
  const auto height_bits =
      static_cast<std::uint64_t>(std::clamp(height + kHeightOffset, 0, 2 * kHeightOffset - 1));
  h.prefix = (height_bits << 16) | static_cast<std::uint64_t>(tilt.bin);
  return h;
}

ReachabilityMap::Place ReachabilityMap::place(const Pose& X_FG) const {
  const Heading h = heading(X_FG);
  const double dx = h.p_F.x() - pivot_.x(), dy = h.p_F.y() - pivot_.y();
  const double r = std::hypot(dx, dy);
  const double bearing = std::atan2(dy, dx);
  const int bins = angle_bins();
  const double step = kTwoPi / bins;
  const int r_bin =
      std::min(kMaxRadiusBin, static_cast<int>(std::floor(r / options_.distance_step)));
  const int alpha_bin = bin_of(turn(h.heading - bearing), step, bins);
  const int beta_bin = bearing_free_ ? 0 : bin_of(turn(bearing), step, bins);
  Place p;
  p.prefix = h.prefix;
  p.bearing = bearing;
  p.key = (h.prefix << 32) | (static_cast<std::uint64_t>(r_bin) << 20) |
          (static_cast<std::uint64_t>(alpha_bin) << 10) | static_cast<std::uint64_t>(beta_bin);
  return p;
}

const ReachabilityMap::Cell* ReachabilityMap::find(std::uint64_t key) const {
  const auto it = std::lower_bound(cells_.begin(), cells_.end(), key,
                                   [](const Cell& c, std::uint64_t k) { return c.key < k; });
  return it != cells_.end() && it->key == key ? &*it : nullptr;
}

bool ReachabilityMap::has_prefix(std::uint64_t prefix) const {
  const auto it = std::lower_bound(cells_.begin(), cells_.end(), prefix << 32,
                                   [](const Cell& c, std::uint64_t k) { return c.key < k; });
  return it != cells_.end() && (it->key >> 32) == prefix;
}

std::optional<JointVector> ReachabilityMap::seed(const Pose& X_FG) const {
  const Place p = place(X_FG);
  const Cell* cell = find(p.key);
  if (cell == nullptr) return std::nullopt;
  JointVector q;
  q.size = joints_;
  for (int i = 0; i < joints_; ++i) q[i] = cell->q[static_cast<std::size_t>(i)];
  if (bearing_free_) {
    // Turning the first joint turns G about the pivot: to the query's bearing, kept inside the
    // limits (which span a whole turn) nearest their middle.
    const double middle = (joint0_lower_ + joint0_upper_) / 2;
    const double turned = q[0] + pivot_sign_ * (p.bearing - cell->bearing);
    q[0] =
        std::clamp(middle + std::remainder(turned - middle, kTwoPi), joint0_lower_, joint0_upper_);
  }
  return q;
}

ReachabilityMap ReachabilityMap::build(const KinematicChain& chain, const Pose& X_TG,
                                       const Pose& X_FB, const ReachabilityMapOptions& options) {
  check_options(options, chain.source);
  ReachabilityMap map;
  map.options_ = options;
  map.init_rings();
  map.joints_ = static_cast<int>(chain.arm_joints.size());
  const std::vector<JointLimit> limits = chain.arm_limits();
  std::vector<Pose> X_BL;
  JointVector q;
  q.size = map.joints_;
  chain.link_poses(q, X_BL);
  if (!chain.arm_joints.empty()) {
    const ChainJoint& first = chain.joints[static_cast<std::size_t>(chain.arm_joints[0])];
    const Pose X_FJ = X_FB * X_BL[static_cast<std::size_t>(first.parent_link)] * first.X_PJ;
    const Vec3 axis_F = X_FJ.linear() * first.axis;
    if (first.type == JointType::kRevolute && std::abs(axis_F.x()) < kVertical &&
        std::abs(axis_F.y()) < kVertical) {
      map.pivot_ = Vec3(X_FJ.translation().x(), X_FJ.translation().y(), 0);
      map.pivot_sign_ = axis_F.z() > 0 ? 1 : -1;
      map.joint0_lower_ = limits[0].lower;
      map.joint0_upper_ = limits[0].upper;
      map.bearing_free_ = limits[0].upper - limits[0].lower >= kTwoPi - 1e-9;
    }
  }
  Rng rng(options.seed);
  std::unordered_map<std::uint64_t, Cell> cells;
  for (int s = 0; s < options.samples; ++s) {
    for (int i = 0; i < q.size; ++i) {
      q[i] = rng.uniform(limits[static_cast<std::size_t>(i)].lower,
                         limits[static_cast<std::size_t>(i)].upper);
    }
    chain.link_poses(q, X_BL);
    const Pose X_FG = X_FB * X_BL[static_cast<std::size_t>(chain.tool_link)] * X_TG;
    const Place p = map.place(X_FG);
    if (cells.contains(p.key)) continue;
    Cell cell;
    cell.key = p.key;
    for (int i = 0; i < q.size; ++i) cell.q[static_cast<std::size_t>(i)] = static_cast<float>(q[i]);
    cell.bearing = static_cast<float>(p.bearing);
    cells.emplace(p.key, cell);
  }
  map.cells_.reserve(cells.size());
  for (const auto& [key, cell] : cells) map.cells_.push_back(cell);
  std::sort(map.cells_.begin(), map.cells_.end(),
            [](const Cell& a, const Cell& b) { return a.key < b.key; });
  for (const Cell& cell : map.cells_) {
    map.max_r_bin_ = std::max(map.max_r_bin_, static_cast<int>((cell.key >> 20) & 0xfff));
  }
  return map;
}

std::string ReachabilityMap::serialize(std::uint64_t cache_key) const {
  std::string out(kMagic, sizeof(kMagic));
  put(out, kFormatVersion);
  put(out, kEndianProbe);
  put(out, cache_key);
  put(out, static_cast<std::uint32_t>(joints_));
  put(out, static_cast<std::uint32_t>(bearing_free_ ? 1 : 0));
  put(out, options_.samples);
  put(out, options_.seed);
  put(out, options_.distance_step);
  put(out, options_.angle_step);
  put(out, pivot_.x());
  put(out, pivot_.y());
  put(out, pivot_sign_);
  put(out, joint0_lower_);
  put(out, joint0_upper_);
  put(out, max_r_bin_);
  put(out, static_cast<std::uint64_t>(cells_.size()));
  for (const Cell& cell : cells_) {
    put(out, cell.key);
    for (int i = 0; i < joints_; ++i) put(out, cell.q[static_cast<std::size_t>(i)]);
    put(out, cell.bearing);
  }
  put(out, fnv1a(out));
  return out;
}

std::optional<ReachabilityMap> ReachabilityMap::parse(std::string_view bytes,
                                                      std::uint64_t cache_key, int joints) {
  if (bytes.size() < sizeof(kMagic) + sizeof(std::uint64_t) ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return std::nullopt;
  }
  const std::string_view body = bytes.substr(0, bytes.size() - sizeof(std::uint64_t));
  std::uint64_t checksum = 0;
  std::memcpy(&checksum, bytes.data() + body.size(), sizeof(checksum));
  std::size_t at = sizeof(kMagic);
  std::uint32_t version = 0, probe = 0, stored_joints = 0, bearing_free = 0;
  std::uint64_t stored_key = 0, count = 0;
  ReachabilityMap map;
  const bool header =
      get(body, at, version) && version == kFormatVersion && get(body, at, probe) &&
      probe == kEndianProbe && get(body, at, stored_key) && stored_key == cache_key &&
      get(body, at, stored_joints) && static_cast<int>(stored_joints) == joints &&
      joints <= kMaxArmJoints && get(body, at, bearing_free) &&
      get(body, at, map.options_.samples) && get(body, at, map.options_.seed) &&
      get(body, at, map.options_.distance_step) && get(body, at, map.options_.angle_step) &&
      get(body, at, map.pivot_.x()) && get(body, at, map.pivot_.y()) &&
      get(body, at, map.pivot_sign_) && get(body, at, map.joint0_lower_) &&
      get(body, at, map.joint0_upper_) && get(body, at, map.max_r_bin_) && get(body, at, count);
  if (!header || count > (body.size() - at) / cell_bytes(joints) ||
      body.size() - at != count * cell_bytes(joints) || fnv1a(body) != checksum) {
    return std::nullopt;
  }
  map.joints_ = joints;
  map.bearing_free_ = bearing_free != 0;
  const ReachabilityMapOptions& o = map.options_;
  if (o.samples < 1 || !(o.distance_step >= 1e-3 && o.distance_step <= 10) ||
      !(o.angle_step >= kTwoPi / kMaxAngleBins && o.angle_step <= kPi)) {
    return std::nullopt;
  }
  map.init_rings();
  map.cells_.resize(count);
  for (Cell& cell : map.cells_) {
    get(body, at, cell.key);
    for (int i = 0; i < joints; ++i) get(body, at, cell.q[static_cast<std::size_t>(i)]);
    get(body, at, cell.bearing);
  }
  for (std::size_t c = 1; c < map.cells_.size(); ++c) {
    if (map.cells_[c - 1].key >= map.cells_[c].key) return std::nullopt;
  }
  return map;
}

bool operator==(const ReachabilityMap& a, const ReachabilityMap& b) {
  const auto same_cell = [](const ReachabilityMap::Cell& x, const ReachabilityMap::Cell& y) {
    return x.key == y.key && x.q == y.q && x.bearing == y.bearing;
  };
  return a.options_.samples == b.options_.samples && a.options_.seed == b.options_.seed &&
         a.options_.distance_step == b.options_.distance_step &&
         a.options_.angle_step == b.options_.angle_step && a.joints_ == b.joints_ &&
         a.bearing_free_ == b.bearing_free_ && a.pivot_sign_ == b.pivot_sign_ &&
         a.joint0_lower_ == b.joint0_lower_ && a.joint0_upper_ == b.joint0_upper_ &&
         a.pivot_ == b.pivot_ && a.max_r_bin_ == b.max_r_bin_ &&
         std::equal(a.cells_.begin(), a.cells_.end(), b.cells_.begin(), b.cells_.end(), same_cell);
}

std::string user_cache_dir() {
  const auto env = [](const char* name) -> std::string {
    const char* value = std::getenv(name);
    return value != nullptr ? value : "";
  };
  if (const std::string dir = env("TENON_CACHE_DIR"); !dir.empty()) return dir;
  if (const std::string xdg = env("XDG_CACHE_HOME"); !xdg.empty()) {
    return (std::filesystem::path(xdg) / "tenon").string();
  }
  if (const std::string home = env("HOME"); !home.empty()) {
    return (std::filesystem::path(home) / ".cache" / "tenon").string();
  }
  return "";
}

std::uint64_t reachability_cache_key(std::string_view description,
                                     const ReachabilityMapOptions& options, int joints) {
  char text[256];
  std::snprintf(text, sizeof(text), "format %u joints %d samples %d seed %llu steps %a %a",
                ReachabilityMap::kFormatVersion, joints, options.samples,
                static_cast<unsigned long long>(options.seed), options.distance_step,
                options.angle_step);
  return fnv1a(text, fnv1a(description));
}

std::string reachability_file_name(std::uint64_t cache_key) {
  char name[64];
  std::snprintf(name, sizeof(name), "reachability-%016llx.bin",
                static_cast<unsigned long long>(cache_key));
  return name;
}

CachedReachabilityMap cached_reachability_map(const KinematicChain& chain, const Pose& X_TG,
                                              const Pose& X_FB,
                                              const ReachabilityMapOptions& options,
                                              std::string_view description,
                                              const std::string& cache_dir) {
  const int joints = static_cast<int>(chain.arm_joints.size());
  const std::uint64_t key = reachability_cache_key(description, options, joints);
  CachedReachabilityMap result;
  namespace fs = std::filesystem;
  if (!cache_dir.empty()) {
    result.file = (fs::path(cache_dir) / reachability_file_name(key)).string();
    std::error_code error;
    if (fs::is_regular_file(result.file, error)) {
      std::ifstream in(result.file, std::ios::binary);
      std::ostringstream bytes;
      bytes << in.rdbuf();
      if (auto map = ReachabilityMap::parse(bytes.str(), key, joints)) {
        result.map = std::make_shared<const ReachabilityMap>(std::move(*map));
        result.origin = MapOrigin::kRead;
        return result;
      }
    }
  }
  result.map =
      std::make_shared<const ReachabilityMap>(ReachabilityMap::build(chain, X_TG, X_FB, options));
  result.origin = MapOrigin::kComputed;
  if (result.file.empty()) return result;
  // Written under a name of its own, then renamed over the cache file: a reader sees the old
  // file or the whole new one, never a part.
  static std::atomic<int> counter{0};
  const std::string temporary = result.file + ".tmp-" + std::to_string(::getpid()) + "-" +
                                std::to_string(counter.fetch_add(1));
  std::error_code error;
  fs::create_directories(cache_dir, error);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    const std::string bytes = result.map->serialize(key);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      fs::remove(temporary, error);
      result.warning = "cannot write the reachability map cache " + in_quotes(result.file) +
                       (error ? ": " + error.message() : std::string()) +
                       "; the map is rebuilt on every run (set TENON_CACHE_DIR to a writable "
                       "folder)";
      return result;
    }
  }
  fs::rename(temporary, result.file, error);
  if (error) {
    result.warning = "cannot write the reachability map cache " + in_quotes(result.file) + ": " +
                     error.message() + "; the map is rebuilt on every run";
    std::error_code ignored;
    fs::remove(temporary, ignored);
  }
  return result;
}

}  // namespace tenon::robot
