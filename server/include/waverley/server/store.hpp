// The durable state: missions (raw body as posted, status, error) and plan versions, in one
// SQLite file in WAL mode so that an acknowledged write survives a crash. One connection behind
// a mutex: writes are rare and small next to planning, so contention is not a concern yet.
// The other tables (replans, telemetry) live in their own store classes on the same Database.
#pragma once

#include <cstddef>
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

// How much history the store keeps per mission (server/README.md "Storage and retention").
// Older rows are deleted on write, a bounded batch at a time in the writing transaction, and
// the freed pages go back to the file system (auto_vacuum=INCREMENTAL), so the file's size is
// bounded by these counts, not by how long or how fast vehicles write. 0 keeps everything.
struct RetentionPolicy {
  // Plan versions per mission besides the initial plan (version 1, always kept): the latest N
  // answer GET .../plan?version=N; older ones are 404 like a version that never existed.
  std::size_t plan_versions = 100;
  // Replan answers per (mission, vehicle) kept for idempotent replay: a retry of one of the
  // vehicle's latest N request_ids gets the stored answer; an older request_id is a new request.
  std::size_t replans = 100;
  // Telemetry samples per (mission, vehicle): the latest N by t (about 28 h at 1 Hz).
  std::size_t telemetry_samples = 100000;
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
  // The newest missions first, at most `limit`, without their bodies: the mission's name (its
  // document's "name", empty when it has none) stands in the body's place.
  std::vector<MissionRecord> recent_missions(std::size_t limit);

  // Stores the next plan version for the mission and returns its number.
  int add_plan(const std::string& mission_id, const std::string& json);
  std::optional<PlanRecord> latest_plan(const std::string& mission_id);
  std::optional<PlanRecord> plan(const std::string& mission_id, int version);

  Database& database() { return *db_; }

 private:
  std::unique_ptr<Database> db_;
};

}  // namespace waverley::server
