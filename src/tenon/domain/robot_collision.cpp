#include "tenon/domain/robot_collision.h"

#include <cmath>
#include <new>
#include <utility>
#include <variant>

#include "tenon/geometry/collision.h"

namespace tenon::domain {
namespace {
// Largest dense memo table per variable pair, and the most bytes all dense tables of a query may
// take together; a table past either is a hash map that keeps only the answers past the broad
// phase. Dense tables are the fastest, but on the large domains of Stairs-25 they alone took most
// of a 5 GB peak; tables are made dense in the order they are first used, which is the same in
// every run, so answers and plans do not depend on it.
constexpr std::size_t kMaxDenseTableBytes = std::size_t{64} << 20;
constexpr std::size_t kDenseBudgetBytes = std::size_t{256} << 20;
// The most answers all hash maps keep together (about 40 bytes each, some 320 MB). Past it they
// are all emptied and fill again with the answers asked from then on: a long run on the grids
// asks about ever new pairs, and kept them all took more than 4 GB on Grid-4x4. When they are
// emptied depends only on the questions asked, so answers and plans do not depend on it.
constexpr std::size_t kSparseBudgetEntries = std::size_t{8} << 20;

// Separation with this much room (m) is certain: FCL reports touching boxes as colliding, never
// boxes this far apart.
constexpr double kApartMargin = 1e-6;
// Added to |R| so that near-parallel edges, whose cross product is near zero, cannot make an axis
// look separating by rounding (Ericson, Real-Time Collision Detection, 4.4.1).
constexpr double kParallelSlack = 1e-9;

// Whether two boxes (half extents, world poses) are proven apart by a separating axis among the
// 15 of the two boxes; false when no axis proves it, for FCL to decide. Most pairs of posed robots
// whose boxes overlap are apart; proving it here costs a fraction of FCL's box-box test, which
// also computes contact points.
bool boxes_apart(const Vec3& half_a, const Pose& X_WA, const Vec3& half_b, const Pose& X_WB) {
  const Mat3 R = X_WA.linear().transpose() * X_WB.linear();
  const Vec3 t = X_WA.linear().transpose() * (X_WB.translation() - X_WA.translation());
  const Mat3 absR = (R.cwiseAbs().array() + kParallelSlack).matrix();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t[i]) > half_a[i] + half_b.dot(absR.row(i)) + kApartMargin) return true;
  }
  for (int j = 0; j < 3; ++j) {
    if (std::abs(t.dot(R.col(j))) > half_a.dot(absR.col(j)) + half_b[j] + kApartMargin) {
      return true;
    }
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = half_a[i1] * absR(i2, j) + half_a[i2] * absR(i1, j);
      const double rb = half_b[j1] * absR(i, j2) + half_b[j2] * absR(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb + kApartMargin) return true;
    }
  }
  return false;
}

// geometry::intersects on two bodies, primitive pair by primitive pair in the same order with the
// same poses and boxes, with box pairs proven apart skipped before FCL: the same answer.
bool bodies_intersect(const geometry::CollisionBody& a, const Pose& X_WA,
                      const geometry::CollisionBody& b, const Pose& X_WB) {
  if (a.empty() || b.empty()) return false;
  if (!a.local_aabb().transformed(X_WA).overlaps(b.local_aabb().transformed(X_WB))) return false;
  for (std::size_t i = 0; i < a.shapes().size(); ++i) {
    const Pose X_WSa = X_WA * a.primitives()[i].X_FS;
    const geometry::Aabb box_a = a.shapes()[i].local_aabb().transformed(X_WSa);
    const auto* cuboid_a = std::get_if<geometry::Box>(&a.primitives()[i].shape);
    for (std::size_t j = 0; j < b.shapes().size(); ++j) {
      const Pose X_WSb = X_WB * b.primitives()[j].X_FS;
      if (!box_a.overlaps(b.shapes()[j].local_aabb().transformed(X_WSb))) continue;
      const auto* cuboid_b = std::get_if<geometry::Box>(&b.primitives()[j].shape);
      if (cuboid_a != nullptr && cuboid_b != nullptr &&
          boxes_apart(cuboid_a->size / 2, X_WSa, cuboid_b->size / 2, X_WSb)) {
        continue;
      }
      if (geometry::intersects(a.shapes()[i], X_WSa, b.shapes()[j], X_WSb)) return true;
    }
  }
  return false;
}
}  // namespace

RobotCollisionQuery::RobotCollisionQuery(const Domains& domains, const robot::RobotModel& model,
                                         std::size_t posed_values)
    : domains_(domains),
      model_(model),
      bodies_(domains.bodies_per_robot),
      world_(robot::RobotInWorld::on_floor(model, domains.floor_height)),
      poses_(domains, model, posed_values),
      tables_(domains.variables.size() * domains.variables.size()) {}

RobotCollisionQuery::PairTable& RobotCollisionQuery::table(VariableId x, VariableId y) {
  auto& slot = tables_[x.index() * domains_.variables.size() + y.index()];
  if (!slot) {
    slot = std::make_unique<PairTable>();
    const std::size_t rows = domains_.variable(x).values.size();
    const std::size_t columns = domains_.variable(y).values.size();
    slot->columns = columns;
    const std::size_t bytes = (rows * columns + 3) / 4;
    if (bytes <= kMaxDenseTableBytes && dense_bytes_ + bytes <= kDenseBudgetBytes) {
      slot->dense = true;
      slot->packed.reset(static_cast<std::uint8_t*>(std::calloc(bytes, 1)));
      if (!slot->packed) throw std::bad_alloc();
      slot->packed_bytes = bytes;
      dense_bytes_ += bytes;
    }
  }
  return *slot;
}

bool RobotCollisionQuery::collide(VariableId x, ValueId u, VariableId y, ValueId v) {
  ++statistics_.queries;
  if (y < x) {
    std::swap(x, y);
    std::swap(u, v);
  }
  PairTable& memo = table(x, y);
  const std::size_t cell = u.index() * memo.columns + v.index();
  if (memo.dense) {
    const std::uint8_t bits = (memo.packed[cell >> 2] >> ((cell & 3) * 2)) & 3;
    if (bits != 0) {
      ++statistics_.memo_hits;
      return bits == 2;
    }
  }
  if (!robots_overlap(x, u, y, v)) {
    ++statistics_.broad_phase_rejects;
    if (memo.dense) remember(memo, cell, false);
    return false;
  }
  if (!memo.dense) {
    if (auto it = memo.sparse.find(cell); it != memo.sparse.end()) {
      ++statistics_.memo_hits;
      return it->second;
    }
  }
  ++statistics_.narrow_phase_queries;
  const bool answer = narrow_phase(x, u, y, v);
  remember(memo, cell, answer);
  return answer;
}

void RobotCollisionQuery::remember(PairTable& memo, std::size_t cell, bool collide) {
  if (memo.dense) {
    memo.packed[cell >> 2] |= static_cast<std::uint8_t>((collide ? 2 : 1) << ((cell & 3) * 2));
    return;
  }
  if (sparse_entries_ >= kSparseBudgetEntries) {
    for (auto& table : tables_) {
      if (table && !table->dense) table->sparse = {};
    }
    sparse_entries_ = 0;
    ++statistics_.memo_flushes;
  }
  if (memo.sparse.emplace(cell, collide).second) ++sparse_entries_;
}

bool RobotCollisionQuery::collide_uncached(VariableId x, ValueId u, VariableId y, ValueId v) const {
  if (!robots_overlap(x, u, y, v)) return false;
  robot::WorldBodies posed_u, posed_v;
  world_.world_bodies(domains_.variable(x).values.at(u.index()).q, posed_u);
  world_.world_bodies(domains_.variable(y).values.at(v.index()).q, posed_v);
  return bodies_collide(posed_u, posed_v);
}

void RobotCollisionQuery::pose_uncached(VariableId x, ValueId u, robot::WorldBodies& posed) const {
  world_.world_bodies(domains_.variable(x).values.at(u.index()).q, posed);
}

void RobotCollisionQuery::count_external(const Statistics& answered) {
  statistics_.queries += answered.queries;
  statistics_.memo_hits += answered.memo_hits;
  statistics_.broad_phase_rejects += answered.broad_phase_rejects;
  statistics_.narrow_phase_queries += answered.narrow_phase_queries;
}

bool RobotCollisionQuery::robots_overlap(VariableId x, ValueId u, VariableId y, ValueId v) const {
  return domains_.variable(x).robot_aabbs[u.index()].overlaps(
      domains_.variable(y).robot_aabbs[v.index()]);
}

bool RobotCollisionQuery::narrow_phase(VariableId x, ValueId u, VariableId y, ValueId v) const {
  const robot::WorldBodies& posed_u = poses_.bodies(x, u);
  return bodies_collide(posed_u, poses_.bodies(y, v));
}

bool RobotCollisionQuery::bodies_collide(const robot::WorldBodies& posed_u,
                                         const robot::WorldBodies& posed_v) const {
  const auto bodies = model_.bodies();
  for (std::size_t i = 0; i < bodies_; ++i) {
    const auto& box_i = posed_u.body_aabbs[i];
    if (!box_i.overlaps(posed_v.robot_aabb)) continue;
    for (std::size_t j = 0; j < bodies_; ++j) {
      if (!box_i.overlaps(posed_v.body_aabbs[j])) continue;
      if (bodies_intersect(bodies[i].geometry, posed_u.X_WB[i], bodies[j].geometry,
                           posed_v.X_WB[j])) {
        return true;
      }
    }
  }
  return false;
}

std::size_t RobotCollisionQuery::memo_bytes() const {
  std::size_t bytes = 0;
  for (const auto& table : tables_) {
    if (!table) continue;
    bytes += table->packed_bytes + table->sparse.size() * (sizeof(std::uint64_t) + 16);
  }
  return bytes;
}

void RobotCollisionQuery::release_memo() {
  for (auto& table : tables_) table.reset();
  dense_bytes_ = 0;
  sparse_entries_ = 0;
}

}  // namespace tenon::domain
