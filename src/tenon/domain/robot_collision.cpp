#include "tenon/domain/robot_collision.h"

#include <cstdlib>
#include <new>
#include <utility>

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

}  // namespace

std::size_t SparseAnswers::home(std::uint64_t cell) const {
  // Fibonacci hashing (the top bits of the product): consecutive cells of a row land far apart.
  return static_cast<std::size_t>((cell * 0x9E3779B97F4A7C15ULL) >> (64 - slot_bits_));
}

std::optional<bool> SparseAnswers::find(std::uint64_t cell) const {
  if (slots_.empty()) return std::nullopt;
  const std::uint64_t key = cell + 1;
  for (std::size_t i = home(cell);; i = (i + 1) & (slots_.size() - 1)) {
    const std::uint64_t slot = slots_[i];
    if (slot == 0) return std::nullopt;
    if ((slot >> 1) == key) return (slot & 1) != 0;
  }
}

bool SparseAnswers::insert(std::uint64_t cell, bool collide) {
  if (2 * (size_ + 1) > slots_.size()) grow();
  const std::uint64_t key = cell + 1;
  for (std::size_t i = home(cell);; i = (i + 1) & (slots_.size() - 1)) {
    std::uint64_t& slot = slots_[i];
    if (slot == 0) {
      slot = (key << 1) | (collide ? 1 : 0);
      ++size_;
      return true;
    }
    if ((slot >> 1) == key) return false;
  }
}

void SparseAnswers::grow() {
  std::vector<std::uint64_t> old = std::move(slots_);
  slot_bits_ = old.empty() ? 10 : slot_bits_ + 1;
  slots_.assign(std::size_t{1} << slot_bits_, 0);
  size_ = 0;
  for (const std::uint64_t slot : old) {
    if (slot != 0) insert((slot >> 1) - 1, (slot & 1) != 0);
  }
}

void SparseAnswers::clear() {
  slots_ = {};
  size_ = 0;
  slot_bits_ = 0;
}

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
  if (slot) [[likely]]
    return *slot;
  return new_table(slot, x, y);
}

RobotCollisionQuery::PairTable& RobotCollisionQuery::new_table(std::unique_ptr<PairTable>& slot,
                                                               VariableId x, VariableId y) {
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
    if (const std::optional<bool> known = memo.sparse.find(cell)) {
      ++statistics_.memo_hits;
      return *known;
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
      if (table && !table->dense) table->sparse.clear();
    }
    sparse_entries_ = 0;
    ++statistics_.memo_flushes;
  }
  if (memo.sparse.insert(cell, collide)) ++sparse_entries_;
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
      // The bodies' world boxes overlap (above): only their primitives are left to compare.
      if (geometry::primitives_intersect(bodies[i].geometry, posed_u.X_WB[i], bodies[j].geometry,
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
    bytes += table->packed_bytes + table->sparse.bytes();
  }
  return bytes;
}

void RobotCollisionQuery::release_memo() {
  for (auto& table : tables_) table.reset();
  dense_bytes_ = 0;
  sparse_entries_ = 0;
}

}  // namespace tenon::domain
