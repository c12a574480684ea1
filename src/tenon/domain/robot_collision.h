#pragma once

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "tenon/domain/domain.h"

namespace tenon::domain {

// "Do value u of variable x and value v of variable y put their robots in collision?" — the
// constraint every solver asks millions of times. Answered from the cached body poses of each
// value: a whole-robot AABB reject, then per-body AABB rejects, then FCL on the link primitives;
// answers are memoized (two bits per value pair, tables allocated per variable pair on first use).
//
// Not thread-safe: one instance per thread (it memoizes). The Domains must outlive it.
class RobotCollisionQuery {
 public:
  RobotCollisionQuery(const Domains& domains, const robot::RobotModel& model);

  [[nodiscard]] bool collide(VariableId x, ValueId u, VariableId y, ValueId v);
  // The same answer without the memo (for tests). The validator does not use it: it tests robot
  // against robot with its own code on purpose (N-version checking, validate/validate.cpp).
  [[nodiscard]] bool collide_uncached(VariableId x, ValueId u, VariableId y, ValueId v) const;

  struct Statistics {
    std::uint64_t queries = 0;
    std::uint64_t memo_hits = 0;
    std::uint64_t broad_phase_rejects = 0;
    std::uint64_t narrow_phase_queries = 0;
  };
  [[nodiscard]] const Statistics& statistics() const { return statistics_; }
  // Bytes held by the memo tables.
  [[nodiscard]] std::size_t memo_bytes() const;

 private:
  // 2 bits per (u, v): 0 unknown, 1 free, 2 collide.
  struct PairTable {
    std::vector<std::uint8_t> packed;                // dense when small enough
    std::unordered_map<std::uint64_t, bool> sparse;  // otherwise
    std::size_t columns = 0;
    bool dense = false;
  };
  PairTable& table(VariableId x, VariableId y);

  const Domains& domains_;
  const robot::RobotModel& model_;
  std::size_t bodies_;
  std::vector<std::unique_ptr<PairTable>> tables_;  // indexed x * n + y for x < y
  Statistics statistics_;
};

}  // namespace tenon::domain
