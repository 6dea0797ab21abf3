// SQLite behind the Database interface: one file in WAL mode with synchronous=FULL, so that a
// commit is on disk before the client sees its acknowledgement.
#include "database.hpp"

#include "waverley/protocol/error.hpp"

#include <sqlite3.h>

#include <algorithm>

namespace waverley::server {
namespace {

class SqliteDatabase;

class SqliteCursor final : public Cursor {
 public:
  SqliteCursor(const SqliteDatabase& db, const std::string& sql);
  ~SqliteCursor() override { sqlite3_finalize(stmt_); }
  SqliteCursor(const SqliteCursor&) = delete;
  SqliteCursor& operator=(const SqliteCursor&) = delete;

  void bind_text(int i, const std::string& s) override {
    check(sqlite3_bind_text(stmt_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT));
  }
  void bind_integer(int i, std::int64_t v) override { check(sqlite3_bind_int64(stmt_, i, v)); }
  void bind_real(int i, double v) override { check(sqlite3_bind_double(stmt_, i, v)); }
  bool step() override;
  std::string text(int col) const override {
    const auto* p = sqlite3_column_text(stmt_, col);
    const int n = sqlite3_column_bytes(stmt_, col);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n)) : "";
  }
  std::int64_t integer(int col) const override { return sqlite3_column_int64(stmt_, col); }
  double real(int col) const override { return sqlite3_column_double(stmt_, col); }
  bool is_null(int col) const override { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  int changes() const override;

 private:
  void check(int rc) const;
  const SqliteDatabase& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

class SqliteDatabase final : public Database {
 public:
  explicit SqliteDatabase(const std::string& path) {
    if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
      const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw Error(ErrorCode::kUnavailable, "store: cannot open " + path + ": " + msg);
    }
    // Planning threads and HTTP threads share the connection through the mutex, but a second
    // process (or a test restarting the server) may briefly hold the file.
    sqlite3_busy_timeout(db_, 5000);
    // Pages freed by retention go back to the file system (reclaim_free_pages), so the file's
    // size follows what is kept. The mode takes effect with the first table of a new file; a
    // file made before it is converted once, by a VACUUM (a one-off copy of the file).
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
  ~SqliteDatabase() override { sqlite3_close(db_); }
  SqliteDatabase(const SqliteDatabase&) = delete;
  SqliteDatabase& operator=(const SqliteDatabase&) = delete;

  Dialect dialect() const override { return Dialect::kSqlite; }

  void exec(const std::string& sql) override {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : "unknown error";
      sqlite3_free(err);
      throw Error(ErrorCode::kInternal, "store: " + sql + ": " + msg);
    }
  }

  std::unique_ptr<Cursor> prepare(const std::string& sql) override {
    return std::make_unique<SqliteCursor>(*this, sql);
  }

  // The file's write lock for the whole transaction: every writer already takes turns.
  void begin(const std::string& /*lock_key*/) override { exec("BEGIN IMMEDIATE"); }

  const char* now_sql() const override { return "unixepoch()"; }
  const char* insertion_order() const override { return "rowid"; }

  void reclaim_free_pages(std::int64_t keep_pages, std::int64_t max_pages) override {
    const std::int64_t free_pages = pragma_integer("PRAGMA freelist_count");
    if (free_pages <= 2 * keep_pages) return;
    const std::int64_t n = std::min(max_pages, free_pages - keep_pages);
    Statement s(*this, "PRAGMA incremental_vacuum(" + std::to_string(n) + ")");
    s.finish();
  }

  [[noreturn]] void fail_here(const std::string& what) const {
    throw Error(ErrorCode::kInternal, "store: " + what + ": " + sqlite3_errmsg(db_));
  }
  sqlite3* handle() const { return db_; }

 private:
  // The first column of a one-row statement (a PRAGMA's value); 0 when it returns no row.
  std::int64_t pragma_integer(const char* sql) {
    Statement s(*this, sql);
    return s.step() ? s.integer(0) : 0;
  }

  sqlite3* db_ = nullptr;
};

SqliteCursor::SqliteCursor(const SqliteDatabase& db, const std::string& sql) : db_(db) {
  if (sqlite3_prepare_v2(db.handle(), sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
    db.fail_here(sql);
  }
}

bool SqliteCursor::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_.fail_here(sqlite3_sql(stmt_));
}

int SqliteCursor::changes() const { return sqlite3_changes(db_.handle()); }

void SqliteCursor::check(int rc) const {
  if (rc != SQLITE_OK) db_.fail_here("bind");
}

}  // namespace

std::unique_ptr<Database> open_sqlite(const std::string& path) {
  return std::make_unique<SqliteDatabase>(path);
}

}  // namespace waverley::server
