#include "waverley/server/plan_state_cache.hpp"

namespace waverley::server {

PlanStateCache::PlanStateCache(std::size_t max_missions, std::size_t max_bytes)
    : max_missions_(std::max<std::size_t>(1, max_missions)), max_bytes_(max_bytes) {}

void PlanStateCache::put(const std::string& id, MissionPlanning planning) {
  if (!planning.state || !planning.mission) return;
  std::lock_guard lock(mutex_);
  const std::size_t bytes = planning.state->bytes();
  if (auto it = entries_.find(id); it != entries_.end()) {
    bytes_ -= it->second.bytes;
    lru_.erase(it->second.lru);
    entries_.erase(it);
  }
  lru_.push_front(id);
  entries_[id] = Entry{std::move(planning), bytes, lru_.begin()};
  bytes_ += bytes;
  evict();
}

void PlanStateCache::evict() {
  while (lru_.size() > 1 && (lru_.size() > max_missions_ || bytes_ > max_bytes_)) {
    const auto it = entries_.find(lru_.back());
    bytes_ -= it->second.bytes;
    entries_.erase(it);
    lru_.pop_back();
  }
}

std::optional<MissionPlanning> PlanStateCache::get(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(id);
  if (it == entries_.end()) return std::nullopt;
  lru_.splice(lru_.begin(), lru_, it->second.lru);
  return it->second.planning;
}

std::size_t PlanStateCache::size() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

std::shared_ptr<std::mutex> PlanStateCache::mission_lock(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto& slot = locks_[id];
  auto held = slot.lock();
  if (!held) {
    held = std::make_shared<std::mutex>();
    slot = held;
    // Drop the entries of locks nobody holds any more, so the map stays small.
    for (auto it = locks_.begin(); it != locks_.end();) {
      it = it->second.expired() ? locks_.erase(it) : std::next(it);
    }
  }
  return held;
}

}  // namespace waverley::server
