#include "tenon/domain/body_pose_cache.h"

#include <algorithm>

namespace tenon::domain {

BodyPoseCache::BodyPoseCache(const Domains& domains, const robot::RobotModel& model,
                             std::size_t capacity)
    : domains_(domains),
      world_(robot::RobotInWorld::on_floor(model, domains.floor_height)),
      capacity_(std::max<std::size_t>(capacity, 2)) {
  std::size_t values = 0;
  for (const auto& variable : domains.variables) {
    first_value_.push_back(values);
    values += variable.values.size();
  }
  slot_of_.assign(values, -1);
  // References handed out stay valid while their entry is not reused: the entries never move.
  entries_.reserve(std::min(capacity_, values));
}

void BodyPoseCache::unlink(std::int32_t e) {
  Entry& entry = entries_[static_cast<std::size_t>(e)];
  if (entry.previous >= 0) {
    entries_[static_cast<std::size_t>(entry.previous)].next = entry.next;
  } else {
    head_ = entry.next;
  }
  if (entry.next >= 0) {
    entries_[static_cast<std::size_t>(entry.next)].previous = entry.previous;
  } else {
    tail_ = entry.previous;
  }
  entry.previous = entry.next = -1;
}

void BodyPoseCache::push_front(std::int32_t e) {
  Entry& entry = entries_[static_cast<std::size_t>(e)];
  entry.previous = -1;
  entry.next = head_;
  if (head_ >= 0) entries_[static_cast<std::size_t>(head_)].previous = e;
  head_ = e;
  if (tail_ < 0) tail_ = e;
}

const robot::WorldBodies& BodyPoseCache::bodies(VariableId x, ValueId u) {
  const std::size_t value = first_value_.at(x.index()) + u.index();
  if (const std::int32_t e = slot_of_.at(value); e >= 0) {
    if (e != head_) {
      unlink(e);
      push_front(e);
    }
    return entries_[static_cast<std::size_t>(e)].bodies;
  }
  ++misses_;
  std::int32_t e = tail_;
  if (entries_.size() < std::min(capacity_, slot_of_.size())) {
    e = static_cast<std::int32_t>(entries_.size());
    entries_.emplace_back();
  } else {
    // The least recently used entry's storage is reused for the new value.
    slot_of_[entries_[static_cast<std::size_t>(e)].value] = -1;
    unlink(e);
  }
  Entry& entry = entries_[static_cast<std::size_t>(e)];
  entry.value = value;
  world_.world_bodies(domains_.variable(x).values.at(u.index()).q, entry.bodies);
  push_front(e);
  slot_of_[value] = e;
  return entry.bodies;
}

}  // namespace tenon::domain
