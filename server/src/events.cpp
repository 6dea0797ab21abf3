#include "waverley/server/events.hpp"

#include "waverley/server/json_text.hpp"

#include <algorithm>
#include <iostream>

namespace waverley::server {

// Microseconds since the epoch are about 1.8e15: exact in a JavaScript number (< 2^53) for
// centuries, and ahead of any id an earlier process gave unless it published a million events
// a second.
EventBus::EventBus(std::size_t window_per_mission)
    : window_(window_per_mission),
      next_id_(static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                              std::chrono::system_clock::now().time_since_epoch())
                                              .count())) {}

namespace {

std::string sse_record(std::uint64_t id, const std::string& type, const std::string& data_text) {
  return "id: " + std::to_string(id) + "\nevent: " + type + "\ndata: " + data_text + "\n\n";
}

}  // namespace

std::uint64_t EventBus::publish(const std::string& mission, const std::string& type,
                                const nlohmann::json& data) {
  const std::string data_text = json_text(data);  // outside the lock: it may be large
  if (append_) {
    // The write it announces is committed already: a log out of reach loses the announcement,
    // not the answer (a retried command would be sent twice).
    try {
      return append_(mission, type, data_text);
    } catch (const std::exception& e) {
      std::cerr << "events: " << type << " of " << mission << " not published: " << e.what()
                << "\n";
      return 0;
    }
  }
  auto event = std::make_shared<Event>(Event{0, mission, type, {}});
  std::uint64_t id = 0;
  {
    std::lock_guard lock(mutex_);
    id = event->id = next_id_++;
    event->text = sse_record(id, type, data_text);
    auto& window = events_[mission];
    window.push_back(std::move(event));
    while (window.size() > window_) window.pop_front();
  }
  changed_.notify_all();
  return id;
}

void EventBus::share_through(Append append) { append_ = std::move(append); }

void EventBus::deliver(std::uint64_t id, const std::string& mission, const std::string& type,
                       const std::string& data_text) {
  auto event = std::make_shared<Event>(Event{id, mission, type, sse_record(id, type, data_text)});
  {
    std::lock_guard lock(mutex_);
    if (id <= delivered_) return;
    delivered_ = id;
    auto& window = events_[mission];
    window.push_back(std::move(event));
    while (window.size() > window_) window.pop_front();
  }
  changed_.notify_all();
}

std::vector<std::shared_ptr<const Event>> EventBus::since(const std::string& mission,
                                                          std::uint64_t after,
                                                          std::chrono::milliseconds wait) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  std::unique_lock lock(mutex_);
  for (;;) {
    std::vector<std::shared_ptr<const Event>> out;
    if (auto it = events_.find(mission); it != events_.end()) {
      const auto& window = it->second;
      const auto first = std::upper_bound(
          window.begin(), window.end(), after,
          [](std::uint64_t id, const std::shared_ptr<const Event>& e) { return id < e->id; });
      out.assign(first, window.end());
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

void publish_status(EventBus* bus, const std::string& id, const std::string& status,
                    const std::string& error) {
  if (!bus) return;
  nlohmann::json data = {{"id", id}, {"status", status}};
  if (!error.empty()) data["error"] = nlohmann::json::parse(error)["error"];
  bus->publish(id, "status", data);
}

}  // namespace waverley::server
