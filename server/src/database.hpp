// The stores' SQL connection: SQLite (one file, the default) or PostgreSQL (shared by server
// replicas), one connection per process behind a mutex. The stores write SQL that both accept
// (`?`/`?N` parameters, ON CONFLICT, RETURNING); where the two differ they ask dialect(). The
// schema is made by versioned migrations (schema.hpp), not by the stores. Private to server/src.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

namespace waverley::server {

enum class Dialect { kSqlite, kPostgres };

// One statement's execution: parameters bound by 1-based index (unbound ones are NULL), rows
// read by 0-based column. Made by Database::prepare.
class Cursor {
 public:
  virtual ~Cursor() = default;
  virtual void bind_text(int i, const std::string& s) = 0;
  virtual void bind_integer(int i, std::int64_t v) = 0;
  virtual void bind_real(int i, double v) = 0;
  virtual bool step() = 0;  // true while there is a row to read
  virtual std::string text(int col) const = 0;
  virtual std::int64_t integer(int col) const = 0;
  virtual double real(int col) const = 0;
  virtual bool is_null(int col) const = 0;
  virtual int changes() const = 0;  // rows changed by the statement, once it has run
};

class Database {
 public:
  // "postgresql://..." or "postgres://..." (a libpq URI): PostgreSQL; "sqlite:PATH" or a plain
  // path: SQLite (":memory:" for throwaways). Throws Error(kUnavailable) when it cannot connect.
  // The schema is brought to the current version (migrations, under a lock) before it returns.
  static std::unique_ptr<Database> open(const std::string& url);
  virtual ~Database() = default;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  virtual Dialect dialect() const = 0;
  // True when other processes (replicas) read and write the same data: jobs are claimed with
  // leases, events travel through the database.
  bool shared() const { return dialect() == Dialect::kPostgres; }

  virtual void exec(const std::string& sql) = 0;  // schema and transaction statements
  virtual std::unique_ptr<Cursor> prepare(const std::string& sql) = 0;
  // Starts a transaction that holds `lock_key` (when not empty) until it ends: PostgreSQL takes
  // a transaction-scoped advisory lock, so that replicas writing the same series (a vehicle's
  // commands, a mission's plan versions) take turns; SQLite's BEGIN IMMEDIATE already holds
  // the whole file.
  virtual void begin(const std::string& lock_key) = 0;
  // A lock other processes see, held across transactions until unlock(): PostgreSQL's session
  // advisory lock (released too when the connection ends, so a dead replica holds nothing);
  // SQLite's one process needs none (true). try_lock does not wait. Hold the mutex.
  virtual bool try_lock(const std::string& /*key*/) { return true; }
  virtual void unlock(const std::string& /*key*/) {}
  // The current time in unix seconds as an SQL expression, by the database's clock: the one
  // clock every replica's leases are compared against.
  virtual const char* now_sql() const = 0;
  // The column that orders rows by insertion (ties of `created`).
  virtual const char* insertion_order() const = 0;
  // Hands free pages back to the file system (SQLite's incremental vacuum); nothing where the
  // database does it itself. Hold the mutex.
  virtual void reclaim_free_pages(std::int64_t keep_pages, std::int64_t max_pages) = 0;

  // Held by every store method for the whole of its statement(s).
  std::mutex& mutex() { return mutex_; }
  [[noreturn]] void fail(const std::string& what) const;

 protected:
  Database() = default;

 private:
  std::mutex mutex_;
};

// A prepared statement that cleans up after itself, so every early return and throw does.
class Statement {
 public:
  Statement(Database& db, const std::string& sql) : cursor_(db.prepare(sql)) {}

  Statement& bind(int i, const std::string& s) {
    cursor_->bind_text(i, s);
    return *this;
  }
  Statement& bind(int i, std::int64_t v) {
    cursor_->bind_integer(i, v);
    return *this;
  }
  Statement& bind(int i, double v) {
    cursor_->bind_real(i, v);
    return *this;
  }
  bool step() { return cursor_->step(); }
  // Steps to the end (for statements with RETURNING or several result rows not read).
  void finish() {
    while (step()) {
    }
  }
  std::string text(int col) const { return cursor_->text(col); }
  std::int64_t integer(int col) const { return cursor_->integer(col); }
  double real(int col) const { return cursor_->real(col); }
  bool is_null(int col) const { return cursor_->is_null(col); }
  int changes() const { return cursor_->changes(); }

 private:
  std::unique_ptr<Cursor> cursor_;
};

// A transaction (Database::begin) that rolls back on destruction unless commit() ran, so a
// throw half-way through a store method leaves nothing behind. Hold the Database mutex.
class Transaction {
 public:
  explicit Transaction(Database& db, const std::string& lock_key = {});
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool open_ = true;
};

// The transaction lock key of a mission's plan versions: planning's end and replans take it,
// so that two replicas never pick the same version.
inline std::string plan_lock(const std::string& mission_id) { return "plans/" + mission_id; }

// Holds Database::try_lock(key) for its lifetime, asking every 5 ms until it gets it: the turn
// of one replica at something the replicas must do one at a time (a mission's replans, so that
// none prepares on a version another is replacing).
class SharedTurn {
 public:
  SharedTurn(Database& db, std::string key);
  ~SharedTurn();
  SharedTurn(const SharedTurn&) = delete;
  SharedTurn& operator=(const SharedTurn&) = delete;

 private:
  Database& db_;
  std::string key_;
};

// Unix seconds now: the created/created_at column of the stores.
std::int64_t unix_seconds_now();

// The two implementations (sqlite_database.cpp, postgres_database.cpp), without migrations.
std::unique_ptr<Database> open_sqlite(const std::string& path);
std::unique_ptr<Database> open_postgres(const std::string& uri);

}  // namespace waverley::server
