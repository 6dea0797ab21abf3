#include "waverley/server/store.hpp"

#include "waverley/protocol/error.hpp"

#include <sqlite3.h>

namespace waverley::server {
namespace {

[[noreturn]] void fail(sqlite3* db, const std::string& what) {
  throw Error(ErrorCode::kInternal, "store: " + what + ": " + sqlite3_errmsg(db));
}

// A prepared statement that finalizes itself, so every early return and throw cleans up.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail(db, sql);
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, const std::string& s) {
    check(sqlite3_bind_text(stmt_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Statement& bind(int i, std::int64_t v) {
    check(sqlite3_bind_int64(stmt_, i, v));
    return *this;
  }
  // True while there is a row to read.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail(db_, "step");
  }
  std::string text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    const int n = sqlite3_column_bytes(stmt_, col);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n)) : "";
  }
  std::int64_t integer(int col) const { return sqlite3_column_int64(stmt_, col); }

 private:
  void check(int rc) const {
    if (rc != SQLITE_OK) fail(db_, "bind");
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

MissionRecord read_mission(const Statement& s) {
  return {s.text(0), s.text(1), s.text(2), s.text(3), s.integer(4)};
}

}  // namespace

Store::Store(const std::string& path) {
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw Error(ErrorCode::kInternal, "store: cannot open " + path + ": " + msg);
  }
  // Planning threads and HTTP threads share the connection through mutex_, but a second
  // process (or a test restarting the server) may briefly hold the file.
  sqlite3_busy_timeout(db_, 5000);
  exec("PRAGMA journal_mode=WAL");
  // FULL: a commit is on disk before the client sees 201 (acknowledged means durable).
  exec("PRAGMA synchronous=FULL");
  exec("PRAGMA foreign_keys=ON");
  exec(
      "CREATE TABLE IF NOT EXISTS missions ("
      " id TEXT PRIMARY KEY, body TEXT NOT NULL, status TEXT NOT NULL,"
      " error TEXT NOT NULL DEFAULT '', created INTEGER NOT NULL)");
  exec(
      "CREATE TABLE IF NOT EXISTS plans ("
      " mission_id TEXT NOT NULL REFERENCES missions(id), version INTEGER NOT NULL,"
      " json TEXT NOT NULL, PRIMARY KEY (mission_id, version))");
}

Store::~Store() { sqlite3_close(db_); }

void Store::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw Error(ErrorCode::kInternal, std::string("store: ") + sql + ": " + msg);
  }
}

void Store::insert_mission(const MissionRecord& m) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "INSERT INTO missions (id, body, status, error, created) VALUES (?,?,?,?,?)");
  s.bind(1, m.id).bind(2, m.body).bind(3, m.status).bind(4, m.error).bind(5, m.created);
  s.step();
}

void Store::set_status(const std::string& id, const std::string& status, const std::string& error) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "UPDATE missions SET status = ?, error = ? WHERE id = ?");
  s.bind(1, status).bind(2, error).bind(3, id);
  s.step();
}

std::optional<MissionRecord> Store::mission(const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT id, body, status, error, created FROM missions WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_mission(s);
}

std::vector<MissionRecord> Store::unfinished_missions() {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "SELECT id, body, status, error, created FROM missions"
              " WHERE status IN ('queued', 'planning') ORDER BY created, rowid");
  std::vector<MissionRecord> out;
  while (s.step()) out.push_back(read_mission(s));
  return out;
}

int Store::add_plan(const std::string& mission_id, const std::string& json) {
  std::lock_guard lock(mutex_);
  // One statement computes and inserts the version, so two writers cannot pick the same one.
  Statement s(db_,
              "INSERT INTO plans (mission_id, version, json) VALUES (?1,"
              " (SELECT COALESCE(MAX(version), 0) + 1 FROM plans WHERE mission_id = ?1), ?2)"
              " RETURNING version");
  s.bind(1, mission_id).bind(2, json);
  if (!s.step()) fail(db_, "add_plan returned no version");
  const int version = static_cast<int>(s.integer(0));
  while (s.step()) {
  }
  return version;
}

std::optional<PlanRecord> Store::latest_plan(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "SELECT version, json FROM plans WHERE mission_id = ? ORDER BY version DESC LIMIT 1");
  s.bind(1, mission_id);
  if (!s.step()) return std::nullopt;
  return PlanRecord{static_cast<int>(s.integer(0)), s.text(1)};
}

}  // namespace waverley::server
