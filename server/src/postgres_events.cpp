#include "postgres_events.hpp"

#include "database.hpp"
#include "postgres_connection.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/server/events.hpp"

#include <poll.h>

#include <chrono>
#include <iostream>
#include <memory>

namespace waverley::server {
namespace {

constexpr int kKeepSeconds = 3600;
constexpr int kBatch = 1000;
// How long the listener waits for a notification before it looks anyway (a notification lost
// with a connection) and checks whether it should stop.
constexpr int kWaitMs = 250;
constexpr auto kLookAnyway = std::chrono::seconds(2);
constexpr auto kPruneEvery = std::chrono::seconds(60);

}  // namespace

PostgresEventFeed::PostgresEventFeed(const std::string& uri, Database& db, EventBus& bus)
    : uri_(uri), db_(db), bus_(bus) {
  connect();
  bus_.share_through(
      [this](const std::string& mission, const std::string& type, const std::string& data_text) {
        return append(mission, type, data_text);
      });
  thread_ = std::thread([this] { listen(); });
}

void PostgresEventFeed::connect() {
  listening_ = std::make_unique<PgConnection>(uri_);
  // Listening before fetching: an event committed in between is then both fetched and
  // notified (delivered once), never missed.
  listening_->run("LISTEN waverley_events", {}, false);
  fetch(*listening_);
}

PostgresEventFeed::~PostgresEventFeed() {
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
}

std::uint64_t PostgresEventFeed::append(const std::string& mission, const std::string& type,
                                        const std::string& data_text) {
  std::lock_guard lock(db_.mutex());
  Transaction transaction(db_, "events");
  Statement s(db_, std::string("INSERT INTO events (mission, type, data, created) VALUES") +
                       " (?, ?, ?, " + db_.now_sql() + ") RETURNING id");
  s.bind(1, mission).bind(2, type).bind(3, data_text);
  if (!s.step()) db_.fail("event append returned no id");
  const auto id = static_cast<std::uint64_t>(s.integer(0));
  s.finish();
  db_.exec("NOTIFY waverley_events");  // delivered at the commit
  transaction.commit();
  return id;
}

void PostgresEventFeed::fetch(PgConnection& connection) {
  for (;;) {
    const std::string where = last_ == 0
                                  ? "created >= CAST(EXTRACT(EPOCH FROM now()) AS BIGINT) - " +
                                        std::to_string(kKeepSeconds)
                                  : "id > " + std::to_string(last_);
    const PgResult rows = connection.run("SELECT id, mission, type, data FROM events WHERE " +
                                             where + " ORDER BY id LIMIT " + std::to_string(kBatch),
                                         {}, true);
    const int n = PQntuples(rows.get());
    for (int i = 0; i < n; ++i) {
      last_ = std::stoull(PQgetvalue(rows.get(), i, 0));
      bus_.deliver(last_, PQgetvalue(rows.get(), i, 1), PQgetvalue(rows.get(), i, 2),
                   PQgetvalue(rows.get(), i, 3));
    }
    if (n < kBatch) return;
  }
}

void PostgresEventFeed::listen() {
  auto next_look = std::chrono::steady_clock::now() + kLookAnyway;
  auto next_prune = std::chrono::steady_clock::now();
  while (!stopping_) {
    try {
      if (!listening_) connect();
      PGconn* conn = listening_->handle();
      pollfd fd{PQsocket(conn), POLLIN, 0};
      bool notified = false;
      if (::poll(&fd, 1, kWaitMs) > 0) {
        if (PQconsumeInput(conn) == 0) {
          throw Error(ErrorCode::kUnavailable, std::string("listening: ") + PQerrorMessage(conn));
        }
        while (PGnotify* n = PQnotifies(conn)) {
          PQfreemem(n);
          notified = true;
        }
      }
      const auto now = std::chrono::steady_clock::now();
      if (notified || now >= next_look) {
        fetch(*listening_);
        next_look = now + kLookAnyway;
      }
      if (now >= next_prune) {
        // Every replica prunes; deleting what another already deleted costs nothing.
        listening_->run(
            "DELETE FROM events WHERE created < CAST(EXTRACT(EPOCH FROM now()) AS"
            " BIGINT) - " +
                std::to_string(kKeepSeconds),
            {}, true);
        next_prune = now + kPruneEvery;
      }
    } catch (const std::exception& e) {
      std::cerr << "events: " << e.what() << "; listening again in 1 s\n";
      listening_.reset();
      for (int i = 0; i < 4 && !stopping_; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(kWaitMs));
      }
    }
  }
}

}  // namespace waverley::server
