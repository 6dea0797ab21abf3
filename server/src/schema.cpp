#include "schema.hpp"

#include "database.hpp"
#include "waverley/protocol/error.hpp"

#include <vector>

namespace waverley::server {
namespace {

struct Migration {
  int version;
  std::vector<const char*> statements;
};

// Version 1 is the schema servers had before migrations were versioned (each store made its
// table if missing), so a file from then simply gets recorded as version 1.
const std::vector<Migration> kSqlite = {
    {1,
     {"CREATE TABLE IF NOT EXISTS missions (id TEXT PRIMARY KEY, body TEXT NOT NULL,"
      " status TEXT NOT NULL, error TEXT NOT NULL DEFAULT '', created INTEGER NOT NULL)",
      "CREATE TABLE IF NOT EXISTS plans (mission_id TEXT NOT NULL REFERENCES missions(id),"
      " version INTEGER NOT NULL, json TEXT NOT NULL, PRIMARY KEY (mission_id, version))",
      "CREATE TABLE IF NOT EXISTS replans (mission_id TEXT NOT NULL REFERENCES missions(id),"
      " vehicle TEXT NOT NULL, request_id TEXT NOT NULL, request TEXT NOT NULL,"
      " answer TEXT NOT NULL, plan_version INTEGER NOT NULL, created INTEGER NOT NULL,"
      " PRIMARY KEY (mission_id, vehicle, request_id))",
      "CREATE INDEX IF NOT EXISTS replans_by_version ON replans (mission_id, vehicle,"
      " plan_version)",
      "CREATE TABLE IF NOT EXISTS telemetry (mission_id TEXT NOT NULL REFERENCES missions(id),"
      " vehicle TEXT NOT NULL, t REAL NOT NULL, sample TEXT NOT NULL,"
      " PRIMARY KEY (mission_id, vehicle, t)) WITHOUT ROWID",
      "CREATE TABLE IF NOT EXISTS commands (mission TEXT NOT NULL REFERENCES missions(id),"
      " vehicle TEXT NOT NULL, seq INTEGER NOT NULL, body TEXT NOT NULL,"
      " created_at INTEGER NOT NULL, PRIMARY KEY (mission, vehicle, seq)) WITHOUT ROWID",
      "CREATE TABLE IF NOT EXISTS campaigns (id TEXT PRIMARY KEY, request TEXT NOT NULL,"
      " info TEXT NOT NULL, status TEXT NOT NULL, error TEXT NOT NULL DEFAULT '',"
      " runs_total INTEGER NOT NULL, created INTEGER NOT NULL, finished INTEGER)",
      "CREATE TABLE IF NOT EXISTS campaign_outputs (campaign_id TEXT NOT NULL"
      " REFERENCES campaigns(id), name TEXT NOT NULL, body TEXT NOT NULL,"
      " PRIMARY KEY (campaign_id, name)) WITHOUT ROWID",
      "CREATE TABLE IF NOT EXISTS vessels (name TEXT PRIMARY KEY, description TEXT NOT NULL,"
      " body TEXT NOT NULL, created INTEGER NOT NULL)"}},
    // Jobs are claimed: by whom, until when (the lease), and how far planning has got.
    {2,
     {"ALTER TABLE missions ADD COLUMN claimed_by TEXT NOT NULL DEFAULT ''",
      "ALTER TABLE missions ADD COLUMN lease_until INTEGER NOT NULL DEFAULT 0",
      "ALTER TABLE missions ADD COLUMN progress REAL NOT NULL DEFAULT 0",
      "ALTER TABLE campaigns ADD COLUMN claimed_by TEXT NOT NULL DEFAULT ''",
      "ALTER TABLE campaigns ADD COLUMN lease_until INTEGER NOT NULL DEFAULT 0"}},
};

// The same tables (integers 64-bit, t double precision; `seq` orders rows by insertion where
// SQLite has its rowid), and the event log the replicas share (ids continue from the wall
// clock in microseconds, as a single server's do).
const std::vector<Migration> kPostgres = {
    {1,
     {"CREATE TABLE missions (id TEXT PRIMARY KEY, body TEXT NOT NULL, status TEXT NOT NULL,"
      " error TEXT NOT NULL DEFAULT '', created BIGINT NOT NULL,"
      " seq BIGINT GENERATED ALWAYS AS IDENTITY UNIQUE, claimed_by TEXT NOT NULL DEFAULT '',"
      " lease_until BIGINT NOT NULL DEFAULT 0, progress DOUBLE PRECISION NOT NULL DEFAULT 0)",
      "CREATE INDEX missions_by_status ON missions (status, created)",
      "CREATE TABLE plans (mission_id TEXT NOT NULL REFERENCES missions(id),"
      " version INTEGER NOT NULL, json TEXT NOT NULL, PRIMARY KEY (mission_id, version))",
      "CREATE TABLE replans (mission_id TEXT NOT NULL REFERENCES missions(id),"
      " vehicle TEXT NOT NULL, request_id TEXT NOT NULL, request TEXT NOT NULL,"
      " answer TEXT NOT NULL, plan_version INTEGER NOT NULL, created BIGINT NOT NULL,"
      " PRIMARY KEY (mission_id, vehicle, request_id))",
      "CREATE INDEX replans_by_version ON replans (mission_id, vehicle, plan_version)",
      "CREATE TABLE telemetry (mission_id TEXT NOT NULL REFERENCES missions(id),"
      " vehicle TEXT NOT NULL, t DOUBLE PRECISION NOT NULL, sample TEXT NOT NULL,"
      " PRIMARY KEY (mission_id, vehicle, t))",
      "CREATE TABLE commands (mission TEXT NOT NULL REFERENCES missions(id),"
      " vehicle TEXT NOT NULL, seq BIGINT NOT NULL, body TEXT NOT NULL,"
      " created_at BIGINT NOT NULL, PRIMARY KEY (mission, vehicle, seq))",
      "CREATE TABLE campaigns (id TEXT PRIMARY KEY, request TEXT NOT NULL, info TEXT NOT NULL,"
      " status TEXT NOT NULL, error TEXT NOT NULL DEFAULT '', runs_total BIGINT NOT NULL,"
      " created BIGINT NOT NULL, finished BIGINT,"
      " seq BIGINT GENERATED ALWAYS AS IDENTITY UNIQUE, claimed_by TEXT NOT NULL DEFAULT '',"
      " lease_until BIGINT NOT NULL DEFAULT 0)",
      "CREATE TABLE campaign_outputs (campaign_id TEXT NOT NULL REFERENCES campaigns(id),"
      " name TEXT NOT NULL, body TEXT NOT NULL, PRIMARY KEY (campaign_id, name))",
      "CREATE TABLE vessels (name TEXT PRIMARY KEY, description TEXT NOT NULL,"
      " body TEXT NOT NULL, created BIGINT NOT NULL)",
      "CREATE SEQUENCE events_id",
      "SELECT setval('events_id', CAST(EXTRACT(EPOCH FROM clock_timestamp()) * 1000000 AS"
      " BIGINT))",
      "CREATE TABLE events (id BIGINT PRIMARY KEY DEFAULT nextval('events_id'),"
      " mission TEXT NOT NULL, type TEXT NOT NULL, data TEXT NOT NULL, created BIGINT NOT NULL)",
      "CREATE INDEX events_by_created ON events (created)"}},
};

const std::vector<Migration>& migrations(const Database& db) {
  return db.dialect() == Dialect::kPostgres ? kPostgres : kSqlite;
}

// Any constant both sides agree on: the advisory lock every replica's migration takes.
constexpr const char* kMigrationLock = "SELECT pg_advisory_lock(7253102815)";
constexpr const char* kMigrationUnlock = "SELECT pg_advisory_unlock(7253102815)";

void apply(Database& db) {
  db.exec(
      "CREATE TABLE IF NOT EXISTS schema_migrations (version INTEGER PRIMARY KEY,"
      " applied BIGINT NOT NULL)");
  int current = 0;
  {
    Statement s(db, "SELECT COALESCE(MAX(version), 0) FROM schema_migrations");
    if (s.step()) current = static_cast<int>(s.integer(0));
  }
  if (current > schema_version(db)) {
    throw Error(ErrorCode::kUnsupported,
                "the database's schema is version " + std::to_string(current) +
                    ", newer than this server's " + std::to_string(schema_version(db)) +
                    ": run a server at least as new as the one that made it");
  }
  for (const Migration& m : migrations(db)) {
    if (m.version <= current) continue;
    Transaction transaction(db);
    {
      // Asked again inside the transaction: another process may have applied it meanwhile
      // (SQLite has no advisory lock; its write lock is this transaction's).
      Statement applied(db, "SELECT 1 FROM schema_migrations WHERE version = ?");
      applied.bind(1, static_cast<std::int64_t>(m.version));
      if (applied.step()) continue;
    }
    for (const char* sql : m.statements) db.exec(sql);
    Statement s(db, "INSERT INTO schema_migrations (version, applied) VALUES (?, ?)");
    s.bind(1, static_cast<std::int64_t>(m.version)).bind(2, unix_seconds_now());
    s.step();
    transaction.commit();
  }
}

}  // namespace

int schema_version(const Database& db) { return migrations(db).back().version; }

void migrate(Database& db) {
  std::lock_guard lock(db.mutex());
  if (db.dialect() != Dialect::kPostgres) {
    apply(db);
    return;
  }
  db.exec(kMigrationLock);
  try {
    apply(db);
  } catch (...) {
    db.exec(kMigrationUnlock);
    throw;
  }
  db.exec(kMigrationUnlock);
}

}  // namespace waverley::server
