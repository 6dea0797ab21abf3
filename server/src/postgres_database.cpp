// PostgreSQL (libpq) behind the Database interface: the store that server replicas share.
// Statements are sent with their parameters as text (PQexecParams), the `?`/`?N` of the shared
// SQL rewritten to `$N`; results are read as text.
#include "database.hpp"
#include "postgres_connection.hpp"

#include "waverley/protocol/error.hpp"

#include <libpq-fe.h>

#include <charconv>
#include <cstdlib>
#include <optional>
#include <vector>

namespace waverley::server {
namespace {

// `?N` -> `$N` and each bare `?` -> the next `$k`, outside quoted literals; `count` gets the
// highest parameter number.
std::string dollar_parameters(const std::string& sql, int& count) {
  std::string out;
  out.reserve(sql.size() + 8);
  count = 0;
  int bare = 0;
  bool quoted = false;
  for (std::size_t i = 0; i < sql.size(); ++i) {
    const char c = sql[i];
    if (c == '\'') quoted = !quoted;
    if (c != '?' || quoted) {
      out += c;
      continue;
    }
    std::size_t j = i + 1;
    while (j < sql.size() && sql[j] >= '0' && sql[j] <= '9') ++j;
    const int n = j > i + 1 ? std::atoi(sql.substr(i + 1, j - i - 1).c_str()) : ++bare;
    out += '$' + std::to_string(n);
    count = std::max(count, n);
    i = j - 1;
  }
  return out;
}

class PostgresDatabase;

class PostgresCursor final : public Cursor {
 public:
  PostgresCursor(PostgresDatabase& db, const std::string& sql) : db_(db) {
    int count = 0;
    sql_ = dollar_parameters(sql, count);
    params_.resize(static_cast<std::size_t>(count));
  }
  void bind_text(int i, const std::string& s) override { param(i) = s; }
  void bind_integer(int i, std::int64_t v) override { param(i) = std::to_string(v); }
  void bind_real(int i, double v) override {
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;  // round-trips
    param(i) = std::string(buffer, end);
  }
  bool step() override;
  std::string text(int col) const override {
    return {PQgetvalue(result_.get(), row_, col),
            static_cast<std::size_t>(PQgetlength(result_.get(), row_, col))};
  }
  std::int64_t integer(int col) const override {
    return std::strtoll(PQgetvalue(result_.get(), row_, col), nullptr, 10);
  }
  double real(int col) const override {
    return std::strtod(PQgetvalue(result_.get(), row_, col), nullptr);
  }
  bool is_null(int col) const override { return PQgetisnull(result_.get(), row_, col) == 1; }
  int changes() const override { return changes_; }

 private:
  std::optional<std::string>& param(int i) {
    if (i < 1 || static_cast<std::size_t>(i) > params_.size()) {
      throw Error(ErrorCode::kInternal, "store: parameter " + std::to_string(i) + " of " + sql_);
    }
    return params_[static_cast<std::size_t>(i - 1)];
  }

  PostgresDatabase& db_;
  std::string sql_;
  std::vector<std::optional<std::string>> params_;
  PgResult result_;
  bool executed_ = false;
  int rows_ = 0;
  int row_ = -1;
  int changes_ = 0;
};

class PostgresDatabase final : public Database {
 public:
  explicit PostgresDatabase(const std::string& uri) : connection_(uri) {}

  Dialect dialect() const override { return Dialect::kPostgres; }

  void exec(const std::string& sql) override {
    if (sql == "COMMIT" || sql == "ROLLBACK") in_transaction_ = false;
    connection_.run(sql, {}, !in_transaction_);
  }

  std::unique_ptr<Cursor> prepare(const std::string& sql) override {
    return std::make_unique<PostgresCursor>(*this, sql);
  }

  void begin(const std::string& lock_key) override {
    connection_.run("BEGIN", {}, true);
    in_transaction_ = true;
    if (!lock_key.empty()) {
      connection_.run("SELECT pg_advisory_xact_lock(hashtextextended($1, 0))", {lock_key}, false);
    }
  }

  bool try_lock(const std::string& key) override {
    const PgResult r = run("SELECT pg_try_advisory_lock(hashtextextended($1, 1))", {key});
    return PQntuples(r.get()) == 1 && PQgetvalue(r.get(), 0, 0)[0] == 't';
  }
  void unlock(const std::string& key) override {
    run("SELECT pg_advisory_unlock(hashtextextended($1, 1))", {key});
  }

  const char* now_sql() const override { return "CAST(EXTRACT(EPOCH FROM now()) AS BIGINT)"; }
  const char* insertion_order() const override { return "seq"; }
  // Autovacuum hands space back; nothing to do here.
  void reclaim_free_pages(std::int64_t, std::int64_t) override {}

  PgResult run(const std::string& sql, const std::vector<std::optional<std::string>>& params) {
    // A lost connection is reopened between transactions, never inside one (its statements
    // would then run outside it).
    return connection_.run(sql, params, !in_transaction_);
  }

 private:
  PgConnection connection_;
  bool in_transaction_ = false;  // under the mutex, like every use of the connection
};

bool PostgresCursor::step() {
  if (!executed_) {
    executed_ = true;
    result_ = db_.run(sql_, params_);
    rows_ = PQntuples(result_.get());
    changes_ = std::atoi(PQcmdTuples(result_.get()));
  }
  return ++row_ < rows_;
}

}  // namespace

std::unique_ptr<Database> open_postgres(const std::string& uri) {
  return std::make_unique<PostgresDatabase>(uri);
}

}  // namespace waverley::server
