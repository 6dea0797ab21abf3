#include "replan_store.hpp"

#include "database.hpp"

#include <chrono>
#include <exception>

namespace waverley::server {

ReplanStore::ReplanStore(Database& db, RetentionPolicy retention)
    : db_(db), retention_(retention) {}

void ReplanStore::prune(const std::string& mission, const std::string& vehicle, int version) {
  if (retention_.plan_versions > 0) {
    // Versions 2 .. version - N go; version 1 (the initial plan) and the latest N stay.
    Statement s(db_,
                "DELETE FROM plans WHERE mission_id = ?1 AND version IN (SELECT version FROM plans"
                " WHERE mission_id = ?1 AND version > 1 AND version <= ?2 ORDER BY version"
                " LIMIT ?3)");
    s.bind(1, mission)
        .bind(2, static_cast<std::int64_t>(version) -
                     static_cast<std::int64_t>(retention_.plan_versions))
        .bind(3, kPruneBatch);
    s.step();
  }
  if (retention_.replans > 0) {
    // The vehicle's replans older than its N-th latest (they have distinct versions).
    Statement s(db_,
                "DELETE FROM replans WHERE mission_id = ?1 AND vehicle = ?2 AND plan_version IN"
                " (SELECT plan_version FROM replans"
                " WHERE mission_id = ?1 AND vehicle = ?2 AND plan_version <"
                " (SELECT plan_version FROM replans WHERE mission_id = ?1 AND vehicle = ?2"
                "  ORDER BY plan_version DESC LIMIT 1 OFFSET ?3)"
                " ORDER BY plan_version LIMIT ?4)");
    s.bind(1, mission)
        .bind(2, vehicle)
        .bind(3, static_cast<std::int64_t>(retention_.replans) - 1)
        .bind(4, kPruneBatch);
    s.step();
  }
}

std::optional<StoredReplan> ReplanStore::find(const std::string& mission,
                                              const std::string& vehicle,
                                              const std::string& request_id) {
  std::lock_guard lock(db_.mutex());
  return find_locked(mission, vehicle, request_id);
}

std::optional<StoredReplan> ReplanStore::find_locked(const std::string& mission,
                                                     const std::string& vehicle,
                                                     const std::string& request_id) {
  Statement s(db_,
              "SELECT request, answer, plan_version FROM replans"
              " WHERE mission_id = ? AND vehicle = ? AND request_id = ?");
  s.bind(1, mission).bind(2, vehicle).bind(3, request_id);
  if (!s.step()) return std::nullopt;
  return StoredReplan{s.text(0), s.text(1), static_cast<int>(s.integer(2)), true};
}

std::optional<StoredReplan> ReplanStore::commit(const std::string& mission,
                                                const std::string& vehicle,
                                                const std::string& request_id,
                                                const std::string& request, int base_version,
                                                const Build& build) {
  std::lock_guard lock(db_.mutex());
  Transaction transaction(db_, plan_lock(mission));
  if (auto stored = find_locked(mission, vehicle, request_id)) return stored;
  StoredReplan out;
  out.request = request;
  {
    Statement s(db_, "SELECT COALESCE(MAX(version), 0) FROM plans WHERE mission_id = ?");
    s.bind(1, mission);
    if (!s.step()) db_.fail("latest plan version");
    if (s.integer(0) != base_version) return std::nullopt;
    out.plan_version = base_version + 1;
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
  // In the same transaction (no second fsync), at most kPruneBatch rows per table.
  prune(mission, vehicle, out.plan_version);
  transaction.commit();
  if (++commits_ % kReclaimEvery == 0) db_.reclaim_free_pages(kKeepFreePages, kReclaimPages);
  return out;
}

}  // namespace waverley::server
