// Thin RAII over the SQLite C API, shared by the store files: one connection behind a mutex and
// self-finalizing prepared statements. Private to server/src.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>

struct sqlite3;
struct sqlite3_stmt;

namespace waverley::server {

class Database {
 public:
  // Opens (creating if needed) the file in WAL mode with synchronous=FULL, so that a commit
  // is on disk before the client sees its acknowledgement. ":memory:" works for throwaways.
  // Not copyable (the mutex), as a connection must not be.
  explicit Database(const std::string& path);
  ~Database();

  void exec(const char* sql);  // for schema statements; throws Error(kInternal)
  // Under the mutex: a store's CREATE TABLE IF NOT EXISTS, run from its constructor.
  void create_table(const char* sql);
  [[noreturn]] void fail(const std::string& what) const;
  // The first column of a one-row statement (a PRAGMA's value); 0 when it returns no row.
  std::int64_t pragma_integer(const char* sql);
  // Hands free pages back to the file system once more than 2 * keep_pages are free, down to
  // keep_pages, at most max_pages per call (one short write transaction). Hold the mutex.
  void reclaim_free_pages(std::int64_t keep_pages, std::int64_t max_pages);

  sqlite3* handle() const { return db_; }
  // Held by every store method for the whole of its statement(s).
  std::mutex& mutex() { return mutex_; }

 private:
  std::mutex mutex_;
  sqlite3* db_ = nullptr;
};

// A prepared statement that finalizes itself, so every early return and throw cleans up.
class Statement {
 public:
  Statement(const Database& db, const char* sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, const std::string& s);
  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, double v);
  // True while there is a row to read.
  bool step();
  // Steps to the end (for statements with RETURNING or several result rows not read).
  void finish();
  std::string text(int col) const;
  std::int64_t integer(int col) const;
  double real(int col) const;
  bool is_null(int col) const;
  // Rows changed by the last INSERT/UPDATE/DELETE on this connection.
  int changes() const;

 private:
  void check(int rc) const;
  const Database& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE on construction; ROLLBACK on destruction unless commit() ran, so a throw
// half-way through a store method leaves nothing behind. Hold the Database mutex around it.
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool open_ = true;
};

// Unix seconds now: the created/created_at column of the stores.
std::int64_t unix_seconds_now();

}  // namespace waverley::server
