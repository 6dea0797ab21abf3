// Events shared by the replicas of one PostgreSQL store: EventBus::publish appends to table
// `events` (ids from one sequence, appends taking turns on an advisory lock so that ids commit
// in order) and notifies channel `waverley_events`; a thread with its own connection listens
// and delivers every replica's new events into this replica's bus, so that a subscriber on any
// replica sees them all and Last-Event-ID means the same everywhere. The log keeps an hour;
// a replica starting loads that hour. Private to server/src.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

namespace waverley::server {

class Database;
class EventBus;
class PgConnection;

class PostgresEventFeed {
 public:
  // Connects (throws Error(kUnavailable) when it cannot), delivers the log's last hour into
  // `bus`, routes the bus's publishing through `db` and starts listening.
  PostgresEventFeed(const std::string& uri, Database& db, EventBus& bus);
  ~PostgresEventFeed();
  PostgresEventFeed(const PostgresEventFeed&) = delete;
  PostgresEventFeed& operator=(const PostgresEventFeed&) = delete;

 private:
  std::uint64_t append(const std::string& mission, const std::string& type,
                       const std::string& data_text);
  // Delivers the log's events after the last delivered one (the last hour at first).
  void fetch(PgConnection& connection);
  void connect();  // the listening connection, LISTEN, and what it missed
  void listen();

  std::string uri_;
  Database& db_;
  EventBus& bus_;
  std::unique_ptr<PgConnection> listening_;  // the listening thread's, as is last_
  std::uint64_t last_ = 0;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace waverley::server
