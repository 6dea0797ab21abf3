#include "waverley/server/events.hpp"

namespace waverley::server {

// Microseconds since the epoch are about 1.8e15: exact in a JavaScript number (< 2^53) for
// centuries, and ahead of any id an earlier process gave unless it published a million events
// a second.
EventBus::EventBus(std::size_t window_per_mission)
    : window_(window_per_mission),
      next_id_(static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                              std::chrono::system_clock::now().time_since_epoch())
                                              .count())) {}

std::uint64_t EventBus::publish(const std::string& mission, const std::string& type,
                                nlohmann::json data) {
  std::uint64_t id = 0;
  {
    std::lock_guard lock(mutex_);
    id = next_id_++;
    auto& window = events_[mission];
    window.push_back({id, mission, type, std::move(data)});
    while (window.size() > window_) window.pop_front();
  }
  changed_.notify_all();
  return id;
}

std::vector<Event> EventBus::since(const std::string& mission, std::uint64_t after,
                                   std::chrono::milliseconds wait) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  std::unique_lock lock(mutex_);
  for (;;) {
    std::vector<Event> out;
    if (auto it = events_.find(mission); it != events_.end()) {
      for (const Event& e : it->second) {
        if (e.id > after) out.push_back(e);
      }
    }
    if (!out.empty() || closed_) return out;
    if (changed_.wait_until(lock, deadline) == std::cv_status::timeout) return {};
  }
}

void EventBus::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

bool EventBus::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

}  // namespace waverley::server
