#include "postgres_connection.hpp"

#include "waverley/protocol/error.hpp"

#include <regex>

namespace waverley::server {
namespace {

std::string redacted(const std::string& uri) {
  static const std::regex password(R"(^(\w+://[^:/@]*):[^@]*@)");
  static const std::regex keyword(R"((password=)[^&\s]*)");
  return std::regex_replace(std::regex_replace(uri, password, "$1:***@"), keyword, "$1***");
}

// NOTICEs (e.g. "relation already exists, skipping") are not the operator's concern.
void ignore_notice(void*, const char*) {}

}  // namespace

PgConnection::PgConnection(std::string uri) : uri_(std::move(uri)), display_(redacted(uri_)) {
  conn_ = PQconnectdb(uri_.c_str());
  if (PQstatus(conn_) != CONNECTION_OK) {
    const std::string why = conn_ ? PQerrorMessage(conn_) : "out of memory";
    PQfinish(conn_);
    conn_ = nullptr;
    throw Error(ErrorCode::kUnavailable, "store: cannot connect to " + display_ + ": " + why);
  }
  PQsetNoticeProcessor(conn_, ignore_notice, nullptr);
}

PgConnection::~PgConnection() { PQfinish(conn_); }

bool PgConnection::reconnect() {
  PQreset(conn_);
  return PQstatus(conn_) == CONNECTION_OK;
}

PgResult PgConnection::run(const std::string& sql,
                           const std::vector<std::optional<std::string>>& params,
                           bool may_reconnect) {
  if (PQstatus(conn_) != CONNECTION_OK && !(may_reconnect && reconnect())) {
    throw Error(ErrorCode::kUnavailable,
                "store: the database at " + display_ + " is unreachable: " + PQerrorMessage(conn_));
  }
  std::vector<const char*> values;
  values.reserve(params.size());
  for (const auto& p : params) values.push_back(p ? p->c_str() : nullptr);
  PgResult result(PQexecParams(conn_, sql.c_str(), static_cast<int>(values.size()), nullptr,
                               values.data(), nullptr, nullptr, 0));
  const ExecStatusType status = PQresultStatus(result.get());
  if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) return result;
  const std::string why = result ? PQresultErrorMessage(result.get()) : PQerrorMessage(conn_);
  if (PQstatus(conn_) != CONNECTION_OK) {
    throw Error(ErrorCode::kUnavailable, "store: lost the database at " + display_ + ": " + why);
  }
  throw Error(ErrorCode::kInternal, "store: " + sql + ": " + why);
}

}  // namespace waverley::server
