#include "tenon/domain/body_pose_cache.h"

#include <algorithm>

namespace tenon::domain {

BodyPoseCache::BodyPoseCache(const Domains& domains, const robot::RobotModel& model,
                             std::size_t capacity)
    : domains_(domains),
      world_(robot::RobotInWorld::on_floor(model, domains.floor_height)),
      capacity_(std::max<std::size_t>(capacity, 2)) {
  index_.reserve(capacity_);
}

const robot::WorldBodies& BodyPoseCache::bodies(VariableId x, ValueId u) {
  const std::uint64_t key = (static_cast<std::uint64_t>(x.index()) << 32) | u.index();
  if (auto it = index_.find(key); it != index_.end()) {
    order_.splice(order_.begin(), order_, it->second);
    return it->second->bodies;
  }
  ++misses_;
  if (order_.size() < capacity_) {
    order_.emplace_front();
  } else {
    // The least recently used entry's storage is reused for the new value.
    index_.erase(order_.back().key);
    order_.splice(order_.begin(), order_, std::prev(order_.end()));
  }
  Entry& entry = order_.front();
  entry.key = key;
  world_.world_bodies(domains_.variable(x).values.at(u.index()).q, entry.bodies);
  index_.emplace(key, order_.begin());
  return entry.bodies;
}

}  // namespace tenon::domain
