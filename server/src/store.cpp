#include "waverley/server/store.hpp"

#include "waverley/protocol/error.hpp"

#include "sqlite.hpp"

namespace waverley::server {
namespace {

MissionRecord read_mission(const Statement& s) {
  return {s.text(0), s.text(1), s.text(2), s.text(3), s.integer(4)};
}

}  // namespace

Store::Store(const std::string& path) : db_(std::make_unique<Database>(path)) {
  db_->create_table(
      "CREATE TABLE IF NOT EXISTS missions ("
      " id TEXT PRIMARY KEY, body TEXT NOT NULL, status TEXT NOT NULL,"
      " error TEXT NOT NULL DEFAULT '', created INTEGER NOT NULL)");
  db_->create_table(
      "CREATE TABLE IF NOT EXISTS plans ("
      " mission_id TEXT NOT NULL REFERENCES missions(id), version INTEGER NOT NULL,"
      " json TEXT NOT NULL, PRIMARY KEY (mission_id, version))");
}

Store::~Store() = default;

void Store::insert_mission(const MissionRecord& m) {
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, "INSERT INTO missions (id, body, status, error, created) VALUES (?,?,?,?,?)");
  s.bind(1, m.id).bind(2, m.body).bind(3, m.status).bind(4, m.error).bind(5, m.created);
  s.step();
}

void Store::set_status(const std::string& id, const std::string& status, const std::string& error) {
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, "UPDATE missions SET status = ?, error = ? WHERE id = ?");
  s.bind(1, status).bind(2, error).bind(3, id);
  s.step();
}

std::optional<MissionRecord> Store::mission(const std::string& id) {
  std::lock_guard lock(db_->mutex());
  Statement s(*db_, "SELECT id, body, status, error, created FROM missions WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_mission(s);
}

std::vector<MissionRecord> Store::unfinished_missions() {
  std::lock_guard lock(db_->mutex());
  Statement s(*db_,
              "SELECT id, body, status, error, created FROM missions"
              " WHERE status IN ('queued', 'planning') ORDER BY created, rowid");
  std::vector<MissionRecord> out;
  while (s.step()) out.push_back(read_mission(s));
  return out;
}

std::vector<MissionRecord> Store::recent_missions(std::size_t limit) {
  std::lock_guard lock(db_->mutex());
  // The name is read by SQLite (JSON1) so that no body leaves the database.
  Statement s(
      *db_,
      "SELECT id, CASE WHEN json_valid(body) THEN COALESCE(json_extract(body, '$.name'), '')"
      " ELSE '' END, status, error, created FROM missions"
      " ORDER BY created DESC, rowid DESC LIMIT ?");
  s.bind(1, static_cast<std::int64_t>(limit));
  std::vector<MissionRecord> out;
  while (s.step()) out.push_back(read_mission(s));
  return out;
}

int Store::add_plan(const std::string& mission_id, const std::string& json) {
  std::lock_guard lock(db_->mutex());
  // One statement computes and inserts the version, so two writers cannot pick the same one.
  Statement s(*db_,
              "INSERT INTO plans (mission_id, version, json) VALUES (?1,"
              " (SELECT COALESCE(MAX(version), 0) + 1 FROM plans WHERE mission_id = ?1), ?2)"
              " RETURNING version");
  s.bind(1, mission_id).bind(2, json);
  if (!s.step()) db_->fail("add_plan returned no version");
  const int version = static_cast<int>(s.integer(0));
  s.finish();
  return version;
}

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

}  // namespace waverley::server
