#include "sqlite.hpp"

#include "waverley/protocol/error.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <chrono>

namespace waverley::server {

Database::Database(const std::string& path) {
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw Error(ErrorCode::kInternal, "store: cannot open " + path + ": " + msg);
  }
  // Planning threads and HTTP threads share the connection through mutex_, but a second
  // process (or a test restarting the server) may briefly hold the file.
  sqlite3_busy_timeout(db_, 5000);
  // Pages freed by retention go back to the file system (reclaim_free_pages), so the file's
  // size follows what is kept. The mode takes effect with the first table of a new file; a file
  // made before it is converted once, by a VACUUM (a one-off copy of the file at that start).
  exec("PRAGMA auto_vacuum=INCREMENTAL");
  if (pragma_integer("PRAGMA auto_vacuum") != 2 && pragma_integer("PRAGMA page_count") > 0) {
    exec("VACUUM");
  }
  exec("PRAGMA journal_mode=WAL");
  // The WAL is reset at each checkpoint but keeps its largest size unless capped.
  exec("PRAGMA journal_size_limit=16777216");
  exec("PRAGMA synchronous=FULL");
  exec("PRAGMA foreign_keys=ON");
}

Database::~Database() { sqlite3_close(db_); }

void Database::create_table(const char* sql) {
  std::lock_guard lock(mutex_);
  exec(sql);
}

Transaction::Transaction(Database& db) : db_(db) { db_.exec("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (!open_) return;
  try {
    db_.exec("ROLLBACK");
  } catch (...) {  // NOLINT(bugprone-empty-catch): the first error is the one to report
  }
}

void Transaction::commit() {
  db_.exec("COMMIT");
  open_ = false;
}

std::int64_t unix_seconds_now() {
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::int64_t Database::pragma_integer(const char* sql) {
  Statement s(*this, sql);
  return s.step() ? s.integer(0) : 0;
}

void Database::reclaim_free_pages(std::int64_t keep_pages, std::int64_t max_pages) {
  const std::int64_t free_pages = pragma_integer("PRAGMA freelist_count");
  if (free_pages <= 2 * keep_pages) return;
  const std::int64_t n = std::min(max_pages, free_pages - keep_pages);
  const std::string sql = "PRAGMA incremental_vacuum(" + std::to_string(n) + ")";
  Statement s(*this, sql.c_str());
  s.finish();
}

void Database::fail(const std::string& what) const {
  throw Error(ErrorCode::kInternal, "store: " + what + ": " + sqlite3_errmsg(db_));
}

void Database::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw Error(ErrorCode::kInternal, std::string("store: ") + sql + ": " + msg);
  }
}

Statement::Statement(const Database& db, const char* sql) : db_(db) {
  if (sqlite3_prepare_v2(db.handle(), sql, -1, &stmt_, nullptr) != SQLITE_OK) db.fail(sql);
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int i, const std::string& s) {
  check(sqlite3_bind_text(stmt_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT));
  return *this;
}

Statement& Statement::bind(int i, std::int64_t v) {
  check(sqlite3_bind_int64(stmt_, i, v));
  return *this;
}

Statement& Statement::bind(int i, double v) {
  check(sqlite3_bind_double(stmt_, i, v));
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_.fail("step");
}

void Statement::finish() {
  while (step()) {
  }
}

std::string Statement::text(int col) const {
  const auto* p = sqlite3_column_text(stmt_, col);
  const int n = sqlite3_column_bytes(stmt_, col);
  return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n)) : "";
}

std::int64_t Statement::integer(int col) const { return sqlite3_column_int64(stmt_, col); }

double Statement::real(int col) const { return sqlite3_column_double(stmt_, col); }

bool Statement::is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }

int Statement::changes() const { return sqlite3_changes(db_.handle()); }

void Statement::check(int rc) const {
  if (rc != SQLITE_OK) db_.fail("bind");
}

}  // namespace waverley::server
