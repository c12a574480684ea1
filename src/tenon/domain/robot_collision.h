#pragma once

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <optional>
#include <vector>

#include "tenon/domain/body_pose_cache.h"
#include "tenon/domain/domain.h"

namespace tenon::domain {

// Collision answers by cell (u * columns + v), open addressing with linear probing: each slot holds
// (cell + 1) * 2 + answer, 0 when empty, so a lookup reads one array and an insert allocates only
// when the table doubles (at half full). A node-based hash map spent a tenth of a grid run in
// malloc and rehashing.
class SparseAnswers {
 public:
  [[nodiscard]] std::optional<bool> find(std::uint64_t cell) const;
  // False when the cell was known already (its answer is not changed).
  bool insert(std::uint64_t cell, bool collide);
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t bytes() const { return slots_.size() * sizeof(std::uint64_t); }
  void clear();  // and free the slots

 private:
  [[nodiscard]] std::size_t home(std::uint64_t cell) const;
  void grow();

  std::vector<std::uint64_t> slots_;  // 2^slot_bits_ of them, or none
  std::size_t size_ = 0;
  unsigned slot_bits_ = 0;
};

// "Do value u of variable x and value v of variable y put their robots in collision?" — the
// constraint every solver asks millions of times. Answered by a whole-robot AABB reject (the
// domains keep one box per value), then per-body AABB rejects, a separating-axis test that proves
// most overlapping box pairs apart, and FCL on the link primitives it leaves,
// with the two robots' bodies from a BodyPoseCache of bounded size. Answers are memoized in a
// table per variable pair, allocated on first use: two bits per value pair while that is small
// enough and all such tables fit a budget, beyond it a hash map that keeps only the answers past
// the broad phase, all hash maps within a budget of entries (most pairs of large domains end at the
// broad phase, which costs about what a lookup costs, and keeping them all took gigabytes on
// Stairs-25).
//
// Not thread-safe: one instance per thread (it memoizes). The Domains must outlive it.
class RobotCollisionQuery {
 public:
  RobotCollisionQuery(const Domains& domains, const robot::RobotModel& model,
                      std::size_t posed_values = BodyPoseCache::kDefaultCapacity);

  [[nodiscard]] bool collide(VariableId x, ValueId u, VariableId y, ValueId v);
  // The same answer without the memo and without the shared pose cache, so that several threads
  // may ask at once (the exact planner does). The validator does not use it: it tests robot
  // against robot with its own code on purpose (N-version checking, validate/validate.cpp).
  [[nodiscard]] bool collide_uncached(VariableId x, ValueId u, VariableId y, ValueId v) const;

  // The pieces of collide_uncached for a caller that poses each value once and asks many pairs
  // (the exact planner's compatibility rows): the whole-robot box test, the posing of one value,
  // and the narrow phase on two posed robots. Thread-safe.
  [[nodiscard]] bool robots_overlap(VariableId x, ValueId u, VariableId y, ValueId v) const;
  void pose_uncached(VariableId x, ValueId u, robot::WorldBodies& posed) const;
  [[nodiscard]] bool bodies_collide(const robot::WorldBodies& posed_u,
                                    const robot::WorldBodies& posed_v) const;

  struct Statistics {
    std::uint64_t queries = 0;
    std::uint64_t memo_hits = 0;
    std::uint64_t broad_phase_rejects = 0;
    std::uint64_t narrow_phase_queries = 0;
    std::uint64_t memo_flushes = 0;  // times the hash maps were emptied to stay in budget
  };
  // The body poses of the values the narrow phase compared.
  [[nodiscard]] const BodyPoseCache& body_poses() const { return poses_; }
  [[nodiscard]] const Statistics& statistics() const { return statistics_; }
  // Queries a caller answered with the pieces above join the statistics.
  void count_external(const Statistics& answered);
  // Bytes held by the memo tables.
  [[nodiscard]] std::size_t memo_bytes() const;
  // Frees the memo tables, for a caller that asks no more questions through the memo (the exact
  // planner after its warm start). Answers are asked again if needed; none changes.
  void release_memo();

 private:
  // 2 bits per (u, v): 0 unknown, 1 free, 2 collide.
  struct PairTable {
    // Dense when small enough: zeroed by calloc, whose large blocks are fresh pages that the
    // system zeroes when first touched, so a table costs only the pages its answers reach (a
    // zeroing pass over each new table took a tenth of a staircase run).
    struct FreeBytes {
      void operator()(std::uint8_t* bytes) const { std::free(bytes); }
    };
    std::unique_ptr<std::uint8_t[], FreeBytes> packed;
    std::size_t packed_bytes = 0;
    SparseAnswers sparse;  // otherwise
    std::size_t columns = 0;
    bool dense = false;
  };
  PairTable& table(VariableId x, VariableId y);
  PairTable& new_table(std::unique_ptr<PairTable>& slot, VariableId x, VariableId y);
  void remember(PairTable& memo, std::size_t cell, bool collide);
  // Per-body boxes, then FCL; for two values whose robots' boxes overlap.
  [[nodiscard]] bool narrow_phase(VariableId x, ValueId u, VariableId y, ValueId v) const;

  const Domains& domains_;
  const robot::RobotModel& model_;
  std::size_t bodies_;
  robot::RobotInWorld world_;                       // for poses outside the cache
  mutable BodyPoseCache poses_;                     // posing a value changes no answer
  std::vector<std::unique_ptr<PairTable>> tables_;  // indexed x * n + y for x < y
  std::size_t dense_bytes_ = 0;                     // of the dense tables
  std::size_t sparse_entries_ = 0;                  // in all hash maps
  Statistics statistics_;
};

}  // namespace tenon::domain
