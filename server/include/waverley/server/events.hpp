// Mission events for live subscribers (the operator page's server-sent events): status and plan
// changes, replans, vehicle events. Kept in memory per mission, a bounded window of the latest
// ones, each with an id that keeps increasing across restarts (it starts from the wall clock in
// microseconds), so that a client reconnecting with Last-Event-ID gets what it missed while the
// window still holds it, and after a restart everything the new process has. What must survive a
// restart (plans, replans, telemetry) is in the store; events only announce it.
// Replicas sharing a PostgreSQL store share their events too: publish() appends to the
// database's event log (share_through), and a feed listening to it (postgres_events.cpp)
// delivers every replica's events, in the log's id order, into each replica's window.
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace waverley::server {

struct Event {
  std::uint64_t id = 0;
  std::string mission;
  std::string type;  // e.g. "status", "plan", "replan", "vehicle_event"
  // The server-sent-events record ("id: N\nevent: TYPE\ndata: JSON\n\n"), formatted once when
  // published: every subscriber sends the same bytes.
  std::string text;
};

class EventBus {
 public:
  explicit EventBus(std::size_t window_per_mission = 1000);

  // Thread-safe; returns the event's id (0: a shared log out of reach lost it, said on stderr).
  std::uint64_t publish(const std::string& mission, const std::string& type,
                        const nlohmann::json& data);

  // Appends an event to a log shared with other processes and returns its id there.
  using Append = std::function<std::uint64_t(const std::string& mission, const std::string& type,
                                             const std::string& data_text)>;
  // From now on publish() appends to `append` instead of the window; what reaches the window
  // comes through deliver(). Set before anything is published.
  void share_through(Append append);
  // An event from the shared log, ids ascending: one not above the last delivered is dropped.
  void deliver(std::uint64_t id, const std::string& mission, const std::string& type,
               const std::string& data_text);

  // The mission's events with id > after, oldest first, shared (not copied: a hundred
  // subscribers read the same events). When there are none, waits up to `wait` for one; empty
  // on timeout or once closed.
  std::vector<std::shared_ptr<const Event>> since(const std::string& mission, std::uint64_t after,
                                                  std::chrono::milliseconds wait = {});

  // Wakes every waiter and makes further waits return at once (server stopping or draining).
  void close();
  bool closed() const;

 private:
  std::size_t window_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, std::deque<std::shared_ptr<const Event>>> events_;  // by id, ascending
  std::uint64_t next_id_;
  Append append_;
  std::uint64_t delivered_ = 0;  // the shared log's last id in the window
  bool closed_ = false;
};

// A "status" event {id, status, error?} of a mission or campaign `id` on `bus` (none: nothing);
// `error` is the error document's JSON text, empty when there is none.
void publish_status(EventBus* bus, const std::string& id, const std::string& status,
                    const std::string& error = {});

}  // namespace waverley::server
