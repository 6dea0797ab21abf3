#include "waverley/server/store.hpp"

#include "waverley/protocol/error.hpp"

#include "database.hpp"

namespace waverley::server {
namespace {

MissionRecord read_mission(const Statement& s) {
  return {s.text(0), s.text(1), s.text(2), s.text(3), s.integer(4), s.real(5)};
}

struct JobTable {
  const char* table;
  const char* active;  // the status of a claimed job
};

JobTable job_table(JobKind kind) {
  return kind == JobKind::kMission ? JobTable{"missions", "planning"}
                                   : JobTable{"campaigns", "running"};
}

}  // namespace

Store::Store(const std::string& url) : db_(Database::open(url)) {}

Store::~Store() = default;

bool Store::shared() const { return db_->shared(); }

void Store::ping() {
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, "SELECT 1");
  s.finish();
}

void Store::insert_mission(const MissionRecord& m) {
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, "INSERT INTO missions (id, body, status, error, created) VALUES (?,?,?,?,?)");
  s.bind(1, m.id).bind(2, m.body).bind(3, m.status).bind(4, m.error).bind(5, m.created);
  s.step();
}

std::optional<MissionRecord> Store::mission(const std::string& id) {
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, "SELECT id, body, status, error, created, progress FROM missions WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_mission(s);
}

std::vector<MissionRecord> Store::recent_missions(std::size_t limit) {
  std::lock_guard lock(db_->mutex());
  // The name is read by the database (SQLite's JSON1, PostgreSQL's jsonb) so that no body
  // leaves it; every stored body was parsed as JSON before it was stored.
  const std::string name =
      db_->dialect() == Dialect::kPostgres
          ? "COALESCE(CAST(body AS jsonb) ->> 'name', '')"
          : "CASE WHEN json_valid(body) THEN COALESCE(json_extract(body, '$.name'), '') ELSE ''"
            " END";
  Statement s(*db_, "SELECT id, " + name + ", status, error, created, progress FROM missions" +
                        " ORDER BY created DESC, " + db_->insertion_order() + " DESC LIMIT ?");
  s.bind(1, static_cast<std::int64_t>(limit));
  std::vector<MissionRecord> out;
  while (s.step()) out.push_back(read_mission(s));
  return out;
}

namespace {

// The next plan version and its row, in the caller's transaction (which holds the mission's
// plan lock, so that two replicas cannot pick the same version).
int insert_next_plan(Database& db, const std::string& mission_id, const std::string& json) {
  Statement s(db,
              "INSERT INTO plans (mission_id, version, json) VALUES (?1,"
              " (SELECT COALESCE(MAX(version), 0) + 1 FROM plans WHERE mission_id = ?1), ?2)"
              " RETURNING version");
  s.bind(1, mission_id).bind(2, json);
  if (!s.step()) db.fail("the next plan version: no row returned");
  const int version = static_cast<int>(s.integer(0));
  s.finish();
  return version;
}

}  // namespace

std::optional<PlanRecord> Store::latest_plan(const std::string& mission_id) {
  std::lock_guard lock(db_->mutex());
  Statement s(*db_,
              "SELECT version, json FROM plans WHERE mission_id = ? ORDER BY version DESC LIMIT 1");
  s.bind(1, mission_id);
  if (!s.step()) return std::nullopt;
  return PlanRecord{static_cast<int>(s.integer(0)), s.text(1)};
}

std::optional<PlanRecord> Store::plan(const std::string& mission_id, int version) {
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, "SELECT json FROM plans WHERE mission_id = ? AND version = ?");
  s.bind(1, mission_id).bind(2, static_cast<std::int64_t>(version));
  if (!s.step()) return std::nullopt;
  return PlanRecord{version, s.text(0)};
}

std::optional<std::string> Store::claim_job(JobKind kind, const std::string& replica, int lease_s) {
  const JobTable t = job_table(kind);
  const std::string now = db_->now_sql();
  const bool postgres = db_->dialect() == Dialect::kPostgres;
  const std::string progress = kind == JobKind::kMission ? ", progress = 0" : "";
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, std::string("UPDATE ") + t.table + " SET status = '" + t.active +
                        "', claimed_by = ?1, lease_until = " + now + " + ?2" + progress +
                        " WHERE id = (SELECT id FROM " + t.table + " WHERE status = 'queued' OR" +
                        " (status = '" + t.active + "' AND lease_until < " + now + ")" +
                        " ORDER BY created, " + db_->insertion_order() + " LIMIT 1" +
                        (postgres ? " FOR UPDATE SKIP LOCKED" : "") + ") RETURNING id");
  s.bind(1, replica).bind(2, static_cast<std::int64_t>(lease_s));
  if (!s.step()) return std::nullopt;
  std::string id = s.text(0);
  s.finish();
  return id;
}

void Store::renew_leases(JobKind kind, const std::string& replica, int lease_s) {
  const JobTable t = job_table(kind);
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, std::string("UPDATE ") + t.table + " SET lease_until = " + db_->now_sql() +
                        " + ?2 WHERE claimed_by = ?1 AND status = '" + t.active + "'");
  s.bind(1, replica).bind(2, static_cast<std::int64_t>(lease_s));
  s.step();
}

std::vector<std::string> Store::requeue_abandoned(JobKind kind, const std::string& replica) {
  const JobTable t = job_table(kind);
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, std::string("UPDATE ") + t.table + " SET status = 'queued' WHERE status = '" +
                        t.active + "'" + (shared() ? " AND claimed_by = ?1" : "") +
                        " RETURNING id");
  if (shared()) s.bind(1, replica);
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.text(0));
  return out;
}

void Store::requeue(JobKind kind, const std::string& id, const std::string& replica) {
  const JobTable t = job_table(kind);
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, std::string("UPDATE ") + t.table +
                        " SET status = 'queued', claimed_by = '' WHERE id = ? AND claimed_by = ?" +
                        " AND status = '" + t.active + "'");
  s.bind(1, id).bind(2, replica);
  s.step();
}

bool Store::holds(JobKind kind, const std::string& id, const std::string& replica) {
  const JobTable t = job_table(kind);
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, std::string("SELECT 1 FROM ") + t.table + " WHERE id = ? AND claimed_by = ?" +
                        " AND status = '" + t.active + "'");
  s.bind(1, id).bind(2, replica);
  return s.step();
}

std::size_t Store::queued_jobs(JobKind kind) {
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, std::string("SELECT COUNT(*) FROM ") + job_table(kind).table +
                        " WHERE status = 'queued'");
  return s.step() ? static_cast<std::size_t>(s.integer(0)) : 0;
}

void Store::set_progress(const std::string& mission_id, double progress) {
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, "UPDATE missions SET progress = ? WHERE id = ?");
  s.bind(1, progress).bind(2, mission_id);
  s.step();
}

std::optional<int> Store::finish_planning(const std::string& id, const std::string& replica,
                                          const std::string* plan_json, const std::string& status,
                                          const std::string& error) {
  std::lock_guard lock(db_->mutex());
  Transaction transaction(*db_, plan_lock(id));
  {
    // Locks the row until the commit, so a claim by another replica waits for this end.
    Statement held(*db_, std::string("SELECT 1 FROM missions WHERE id = ? AND claimed_by = ?") +
                             " AND status = 'planning'" + (shared() ? " FOR UPDATE" : ""));
    held.bind(1, id).bind(2, replica);
    if (!held.step()) return std::nullopt;
    held.finish();
  }
  const int version = plan_json ? insert_next_plan(*db_, id, *plan_json) : 0;
  Statement s(*db_, "UPDATE missions SET status = ?, error = ?, progress = ? WHERE id = ?");
  s.bind(1, status).bind(2, error).bind(3, status == "ready" ? 1.0 : 0.0).bind(4, id);
  s.step();
  transaction.commit();
  return version;
}

}  // namespace waverley::server
