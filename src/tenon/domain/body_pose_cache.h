#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tenon/core/ids.h"
#include "tenon/domain/domain.h"
#include "tenon/robot/robot_in_world.h"

namespace tenon::domain {

// The robot's bodies posed in the world for values of the domains, recomputed from the value's
// configuration when asked and kept for the most recently used values only (least recently used
// out first). Domains keep one AABB per value and no body poses: at 13 bodies a youBot value's
// poses and boxes take about 2.3 KB, so keeping all of them cost gigabytes on large problems,
// while a narrow-phase check needs only the two robots it compares. Recomputing is bit for bit
// what domain building computed, so answers do not depend on the capacity.
//
// Not thread-safe: one per thread. The Domains and the model must outlive it.
class BodyPoseCache {
 public:
  // About 80 MB for the youBot (13 bodies): enough for the values a five-robot operation of the
  // grids keeps comparing, so that posing them again costs little.
  static constexpr std::size_t kDefaultCapacity = 32768;

  // capacity: values kept at most, at least 2 (a pair's two robots stay valid together).
  BodyPoseCache(const Domains& domains, const robot::RobotModel& model,
                std::size_t capacity = kDefaultCapacity);

  // The bodies of value u of x. The reference stays valid until the second call after this one.
  const robot::WorldBodies& bodies(VariableId x, ValueId u);

  [[nodiscard]] std::size_t capacity() const { return capacity_; }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  // Times bodies() had to pose a value.
  [[nodiscard]] std::uint64_t misses() const { return misses_; }

 private:
  // Entries form a doubly linked list by index, most recently used first; a value's slot is found
  // by its flat index (the variable's offset plus the value), so a hit allocates and hashes
  // nothing.
  struct Entry {
    std::size_t value = 0;  // flat index of the value it holds
    std::int32_t previous = -1, next = -1;
    robot::WorldBodies bodies;
  };
  void unlink(std::int32_t e);
  void push_front(std::int32_t e);

  const Domains& domains_;
  robot::RobotInWorld world_;
  std::size_t capacity_;
  std::vector<std::size_t> first_value_;  // per variable, into slot_of_
  std::vector<std::int32_t> slot_of_;     // per value: its entry, or -1
  std::vector<Entry> entries_;            // never more than capacity_, reserved up front
  std::int32_t head_ = -1, tail_ = -1;
  std::uint64_t misses_ = 0;
};

}  // namespace tenon::domain
