#include "tenon/domain/robot_collision.h"

#include <utility>

#include "tenon/geometry/collision.h"

namespace tenon::domain {
namespace {
// Largest dense memo table per variable pair; beyond it a hash map keeps only the pairs asked.
// Only pairs past the broad phase are memoized, a small share of a large table's cells, so a
// hash map costs less there (on Stairs-25 the dense tables would be most of the peak memory) at
// a little more time a lookup.
constexpr std::size_t kMaxDenseTableBytes = std::size_t{16} << 20;
}  // namespace

RobotCollisionQuery::RobotCollisionQuery(const Domains& domains, const robot::RobotModel& model,
                                         std::size_t posed_values)
    : domains_(domains),
      model_(model),
      bodies_(domains.bodies_per_robot),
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
    if (bytes <= kMaxDenseTableBytes) {
      slot->dense = true;
      slot->packed.assign(bytes, 0);
    }
  }
  return *slot;
}

bool RobotCollisionQuery::collide(VariableId x, ValueId u, VariableId y, ValueId v) {
  ++statistics_.queries;
  if (!robots_overlap(x, u, y, v)) {
    ++statistics_.broad_phase_rejects;
    return false;
  }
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
  } else if (auto it = memo.sparse.find(cell); it != memo.sparse.end()) {
    ++statistics_.memo_hits;
    return it->second;
  }
  ++statistics_.narrow_phase_queries;
  const bool answer = narrow_phase(x, u, y, v);
  if (memo.dense) {
    memo.packed[cell >> 2] |= static_cast<std::uint8_t>((answer ? 2 : 1) << ((cell & 3) * 2));
  } else {
    memo.sparse.emplace(cell, answer);
  }
  return answer;
}

bool RobotCollisionQuery::collide_uncached(VariableId x, ValueId u, VariableId y, ValueId v) const {
  return robots_overlap(x, u, y, v) && narrow_phase(x, u, y, v);
}

bool RobotCollisionQuery::robots_overlap(VariableId x, ValueId u, VariableId y, ValueId v) const {
  return domains_.variable(x).robot_aabbs[u.index()].overlaps(
      domains_.variable(y).robot_aabbs[v.index()]);
}

bool RobotCollisionQuery::narrow_phase(VariableId x, ValueId u, VariableId y, ValueId v) const {
  const robot::WorldBodies& posed_u = poses_.bodies(x, u);
  const robot::WorldBodies& posed_v = poses_.bodies(y, v);
  const auto bodies = model_.bodies();
  for (std::size_t i = 0; i < bodies_; ++i) {
    const auto& box_i = posed_u.body_aabbs[i];
    if (!box_i.overlaps(posed_v.robot_aabb)) continue;
    for (std::size_t j = 0; j < bodies_; ++j) {
      if (!box_i.overlaps(posed_v.body_aabbs[j])) continue;
      if (geometry::intersects(bodies[i].geometry, posed_u.X_WB[i], bodies[j].geometry,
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
    bytes += table->packed.capacity() + table->sparse.size() * (sizeof(std::uint64_t) + 16);
  }
  return bytes;
}

}  // namespace tenon::domain
