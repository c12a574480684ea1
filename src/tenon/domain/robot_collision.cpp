#include "tenon/domain/robot_collision.h"

#include <utility>

#include "tenon/geometry/collision.h"

namespace tenon::domain {
namespace {
// Largest dense memo table per variable pair; beyond it a hash map keeps only the pairs asked.
constexpr std::size_t kMaxDenseTableBytes = std::size_t{64} << 20;
}  // namespace

RobotCollisionQuery::RobotCollisionQuery(const Domains& domains, const robot::RobotModel& model)
    : domains_(domains),
      model_(model),
      bodies_(domains.bodies_per_robot),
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
  const Variable& vx = domains_.variable(x);
  const Variable& vy = domains_.variable(y);
  bool answer = false;
  if (!vx.robot_aabbs[u.index()].overlaps(vy.robot_aabbs[v.index()])) {
    ++statistics_.broad_phase_rejects;
  } else {
    ++statistics_.narrow_phase_queries;
    answer = collide_uncached(x, u, y, v);
  }
  if (memo.dense) {
    memo.packed[cell >> 2] |= static_cast<std::uint8_t>((answer ? 2 : 1) << ((cell & 3) * 2));
  } else {
    memo.sparse.emplace(cell, answer);
  }
  return answer;
}

bool RobotCollisionQuery::collide_uncached(VariableId x, ValueId u, VariableId y, ValueId v) const {
  const Variable& vx = domains_.variable(x);
  const Variable& vy = domains_.variable(y);
  if (!vx.robot_aabbs[u.index()].overlaps(vy.robot_aabbs[v.index()])) return false;
  const auto bodies = model_.bodies();
  const std::size_t base_u = u.index() * bodies_;
  const std::size_t base_v = v.index() * bodies_;
  for (std::size_t i = 0; i < bodies_; ++i) {
    const auto& box_i = vx.body_aabbs[base_u + i];
    if (!box_i.overlaps(vy.robot_aabbs[v.index()])) continue;
    for (std::size_t j = 0; j < bodies_; ++j) {
      if (!box_i.overlaps(vy.body_aabbs[base_v + j])) continue;
      if (geometry::intersects(bodies[i].geometry, vx.X_WB[base_u + i], bodies[j].geometry,
                               vy.X_WB[base_v + j])) {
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
