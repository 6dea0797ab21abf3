// The durable state: missions (raw body as posted, status, error) and plan versions, in one
// SQLite file in WAL mode so that an acknowledged write survives a crash. One connection behind
// a mutex: writes are rare and small next to planning, so contention is not a concern yet.
// The other tables (replans, telemetry) live in their own store classes on the same Database.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace waverley::server {

class Database;  // src/sqlite.hpp

struct MissionRecord {
  std::string id;
  std::string body;
  std::string status;        // queued | planning | ready | failed
  std::string error;         // empty unless failed
  std::int64_t created = 0;  // unix seconds
};

struct PlanRecord {
  int version = 0;
  std::string json;
};

class Store {
 public:
  // Opens (creating if needed) the database file; ":memory:" works for throwaway servers.
  explicit Store(const std::string& path);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  void insert_mission(const MissionRecord& m);
  void set_status(const std::string& id, const std::string& status, const std::string& error = {});
  std::optional<MissionRecord> mission(const std::string& id);
  // Missions a previous process left queued or planning, oldest first.
  std::vector<MissionRecord> unfinished_missions();

  // Stores the next plan version for the mission and returns its number.
  int add_plan(const std::string& mission_id, const std::string& json);
  std::optional<PlanRecord> latest_plan(const std::string& mission_id);
  std::optional<PlanRecord> plan(const std::string& mission_id, int version);

  Database& database() { return *db_; }

 private:
  std::unique_ptr<Database> db_;
};

}  // namespace waverley::server
