// The durable state: missions (raw body as posted, status, error, who is planning it) and plan
// versions, in SQLite (one file in WAL mode, the default) or PostgreSQL (shared by replicas), so
// that an acknowledged write survives a crash. One connection behind a mutex: writes are small
// next to planning. The other tables (replans, telemetry, ...) live in their own store classes
// on the same Database. Jobs (planning, campaigns) are queued here and claimed with a lease by
// whichever process has a free worker (job_workers.hpp).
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
  double progress = 0.0;     // 0..1 while planning, as its planner last stored it
};

// The two kinds of job in the store: a mission's initial planning (table missions, status
// "planning" while claimed) and an outcome campaign (table campaigns, status "running").
enum class JobKind { kMission, kCampaign };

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
  // Opens the database: a SQLite file (created if needed; ":memory:" for throwaways, "sqlite:"
  // prefix optional) or a PostgreSQL libpq URI (postgresql://...); migrates its schema.
  // Throws Error(kUnavailable) when it cannot.
  explicit Store(const std::string& url);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  void insert_mission(const MissionRecord& m);
  std::optional<MissionRecord> mission(const std::string& id);
  // The newest missions first, at most `limit`, without their bodies: the mission's name (its
  // document's "name", empty when it has none) stands in the body's place.
  std::vector<MissionRecord> recent_missions(std::size_t limit);

  std::optional<PlanRecord> latest_plan(const std::string& mission_id);
  std::optional<PlanRecord> plan(const std::string& mission_id, int version);

  // Jobs. claim_job: the oldest queued job of the kind, or one whose lease ran out (its
  // claimer died), becomes this replica's until `lease_s` from now by the database's clock;
  // replicas claiming at once get different jobs (FOR UPDATE SKIP LOCKED). Its id, or nothing.
  std::optional<std::string> claim_job(JobKind kind, const std::string& replica, int lease_s);
  // Extends the leases of every job of the kind the replica holds.
  void renew_leases(JobKind kind, const std::string& replica, int lease_s);
  // Jobs the replica's previous run left claimed go back to queued at once, and their ids are
  // returned. On SQLite, which one process owns, every claimed job does.
  std::vector<std::string> requeue_abandoned(JobKind kind, const std::string& replica);
  // A claimed job back to queued (a campaign stopped at a run boundary by a drain).
  void requeue(JobKind kind, const std::string& id, const std::string& replica);
  // Whether the replica still holds the job (its lease not taken over by another).
  bool holds(JobKind kind, const std::string& id, const std::string& replica);
  std::size_t queued_jobs(JobKind kind);
  void set_progress(const std::string& mission_id, double progress);
  // The planning job's end, if the replica still holds it: the plan (version 1) when there is
  // one and the final status, in one transaction; the plan's version (0 without a plan).
  // Nothing (nothing written) when another replica took the job over.
  std::optional<int> finish_planning(const std::string& id, const std::string& replica,
                                     const std::string* plan_json, const std::string& status,
                                     const std::string& error);

  // True when other processes share the database (PostgreSQL).
  bool shared() const;
  // One round trip to the database; throws Error(kUnavailable) when it is out of reach.
  void ping();
  Database& database() { return *db_; }

 private:
  std::unique_ptr<Database> db_;
};

}  // namespace waverley::server
