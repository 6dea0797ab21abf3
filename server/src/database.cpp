#include "database.hpp"

#include "schema.hpp"
#include "waverley/protocol/error.hpp"

#include <chrono>
#include <thread>

namespace waverley::server {
namespace {

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

std::unique_ptr<Database> Database::open(const std::string& url) {
  std::unique_ptr<Database> db;
  if (starts_with(url, "postgresql://") || starts_with(url, "postgres://")) {
    db = open_postgres(url);
  } else {
    db = open_sqlite(starts_with(url, "sqlite:") ? url.substr(7) : url);
  }
  migrate(*db);
  return db;
}

void Database::fail(const std::string& what) const {
  throw Error(ErrorCode::kInternal, "store: " + what);
}

Transaction::Transaction(Database& db, const std::string& lock_key) : db_(db) {
  db_.begin(lock_key);
}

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

SharedTurn::SharedTurn(Database& db, std::string key) : db_(db), key_(std::move(key)) {
  for (;;) {
    {
      std::lock_guard lock(db_.mutex());
      if (db_.try_lock(key_)) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

SharedTurn::~SharedTurn() {
  try {
    std::lock_guard lock(db_.mutex());
    db_.unlock(key_);
  } catch (...) {  // NOLINT(bugprone-empty-catch): a lost connection released it already
  }
}

std::int64_t unix_seconds_now() {
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace waverley::server
