#include "replan_store.hpp"

#include "sqlite.hpp"

#include <chrono>
#include <exception>

namespace waverley::server {

ReplanStore::ReplanStore(Database& db) : db_(db) {
  db_.create_table(
      "CREATE TABLE IF NOT EXISTS replans ("
      " mission_id TEXT NOT NULL REFERENCES missions(id), vehicle TEXT NOT NULL,"
      " request_id TEXT NOT NULL, request TEXT NOT NULL, answer TEXT NOT NULL,"
      " plan_version INTEGER NOT NULL, created INTEGER NOT NULL,"
      " PRIMARY KEY (mission_id, vehicle, request_id))");
}

std::optional<StoredReplan> ReplanStore::find(const std::string& mission,
                                              const std::string& vehicle,
                                              const std::string& request_id) {
  std::lock_guard lock(db_.mutex());
  Statement s(db_,
              "SELECT request, answer, plan_version FROM replans"
              " WHERE mission_id = ? AND vehicle = ? AND request_id = ?");
  s.bind(1, mission).bind(2, vehicle).bind(3, request_id);
  if (!s.step()) return std::nullopt;
  return StoredReplan{s.text(0), s.text(1), static_cast<int>(s.integer(2))};
}

StoredReplan ReplanStore::commit(const std::string& mission, const std::string& vehicle,
                                 const std::string& request_id, const std::string& request,
                                 const Build& build) {
  std::lock_guard lock(db_.mutex());
  Transaction transaction(db_);
  StoredReplan out;
  out.request = request;
  {
    Statement s(db_, "SELECT COALESCE(MAX(version), 0) + 1 FROM plans WHERE mission_id = ?");
    s.bind(1, mission);
    if (!s.step()) db_.fail("next plan version");
    out.plan_version = static_cast<int>(s.integer(0));
  }
  auto [plan, answer] = build(out.plan_version);
  out.answer = std::move(answer);
  {
    Statement s(db_, "INSERT INTO plans (mission_id, version, json) VALUES (?, ?, ?)");
    s.bind(1, mission).bind(2, static_cast<std::int64_t>(out.plan_version)).bind(3, plan);
    s.step();
  }
  {
    const std::int64_t now = unix_seconds_now();
    Statement s(db_,
                "INSERT INTO replans (mission_id, vehicle, request_id, request, answer,"
                " plan_version, created) VALUES (?, ?, ?, ?, ?, ?, ?)");
    s.bind(1, mission).bind(2, vehicle).bind(3, request_id).bind(4, request);
    s.bind(5, out.answer).bind(6, static_cast<std::int64_t>(out.plan_version)).bind(7, now);
    s.step();
  }
  transaction.commit();
  return out;
}

}  // namespace waverley::server
