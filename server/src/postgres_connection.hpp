// One libpq connection, reopened when lost: the PostgreSQL store's connection and the event
// feed's listening one (postgres_events.cpp). Private to server/src.
#pragma once

#include <libpq-fe.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace waverley::server {

struct PgResultFree {
  void operator()(PGresult* r) const { PQclear(r); }
};
using PgResult = std::unique_ptr<PGresult, PgResultFree>;

class PgConnection {
 public:
  // Connects at once; throws Error(kUnavailable) naming the server (never the password).
  explicit PgConnection(std::string uri);
  ~PgConnection();
  PgConnection(const PgConnection&) = delete;
  PgConnection& operator=(const PgConnection&) = delete;

  // Runs one statement with text parameters (nullopt: NULL). `may_reconnect`: a connection
  // found lost is reopened first (not inside a transaction). Throws Error(kUnavailable) when
  // the server cannot be reached, Error(kInternal) for a failed statement.
  PgResult run(const std::string& sql, const std::vector<std::optional<std::string>>& params,
               bool may_reconnect);

  PGconn* handle() { return conn_; }
  // Reopens a lost connection; false when the server is still unreachable.
  bool reconnect();
  // The URI with any password replaced by "***", for messages.
  const std::string& display() const { return display_; }

 private:
  std::string uri_;
  std::string display_;
  PGconn* conn_ = nullptr;
};

}  // namespace waverley::server
