#include "telemetry_store.hpp"

#include "database.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <mutex>

namespace waverley::server {
TelemetryStore::TelemetryStore(Database& db, std::size_t keep_per_vehicle)
    : db_(db), keep_(keep_per_vehicle) {}

TelemetryInsert TelemetryStore::insert(const std::string& mission, const std::string& vehicle,
                                       const std::vector<TelemetryRow>& rows) {
  TelemetryInsert out;
  out.inserted.reserve(rows.size());
  std::lock_guard lock(db_.mutex());
  // The vehicle's series: its previous last t is read and extended by one writer at a time.
  Transaction tx(db_, "telemetry/" + mission + "/" + vehicle);
  {
    Statement last(db_, "SELECT MAX(t) FROM telemetry WHERE mission_id = ? AND vehicle = ?");
    last.bind(1, mission).bind(2, vehicle);
    if (last.step() && !last.is_null(0)) out.previous_last_t = last.real(0);
  }
  for (const TelemetryRow& row : rows) {
    Statement s(db_,
                "INSERT INTO telemetry (mission_id, vehicle, t, sample) VALUES (?, ?, ?, ?)"
                " ON CONFLICT DO NOTHING");
    s.bind(1, mission).bind(2, vehicle).bind(3, row.t).bind(4, row.json);
    s.step();
    const bool added = s.changes() > 0;
    out.inserted.push_back(added);
    ++(added ? out.accepted : out.duplicates);
  }
  const bool pruned = prune_if_due(mission, vehicle, out.accepted);
  tx.commit();
  if (pruned) db_.reclaim_free_pages(kKeepFreePages, kReclaimPages);
  return out;
}

bool TelemetryStore::prune_if_due(const std::string& mission, const std::string& vehicle,
                                  std::size_t accepted) {
  if (keep_ == 0) return false;
  // Counted per vehicle since its last prune; a vehicle new to this process is pruned on its
  // first batch (a lowered retention takes effect at once).
  auto [it, fresh] = added_since_prune_.try_emplace(mission + '\n' + vehicle, kPruneEvery);
  it->second += accepted;
  if (it->second < std::min(kPruneEvery, keep_)) return false;
  it->second = 0;
  // The samples before the vehicle's keep_-th latest, oldest first, a bounded batch.
  Statement s(db_,
              "DELETE FROM telemetry WHERE mission_id = ?1 AND vehicle = ?2 AND t IN"
              " (SELECT t FROM telemetry WHERE mission_id = ?1 AND vehicle = ?2 AND t <"
              "  (SELECT t FROM telemetry WHERE mission_id = ?1 AND vehicle = ?2"
              "   ORDER BY t DESC LIMIT 1 OFFSET ?3)"
              "  ORDER BY t LIMIT ?4)");
  s.bind(1, mission)
      .bind(2, vehicle)
      .bind(3, static_cast<std::int64_t>(keep_) - 1)
      .bind(4, static_cast<std::int64_t>(kPruneBatch));
  s.step();
  // More left (retention lowered, or a huge batch): the next batch prunes again.
  if (s.changes() == static_cast<int>(kPruneBatch)) it->second = kPruneEvery;
  return s.changes() > 0;
}

TelemetryPage TelemetryStore::since(const std::string& mission, const std::string& vehicle,
                                    std::optional<double> after, std::size_t limit) {
  TelemetryPage page;
  std::lock_guard lock(db_.mutex());
  Statement s(db_,
              "SELECT sample FROM telemetry WHERE mission_id = ? AND vehicle = ? AND t > ?"
              " ORDER BY t LIMIT ?");
  // Samples have t >= 0, so the lowest double stands for "from the start".
  s.bind(1, mission)
      .bind(2, vehicle)
      .bind(3, after.value_or(std::numeric_limits<double>::lowest()))
      .bind(4, static_cast<std::int64_t>(limit) + 1);
  while (s.step()) {
    if (page.samples.size() == limit) {
      page.more = true;
      break;
    }
    page.samples.push_back(s.text(0));
  }
  return page;
}

}  // namespace waverley::server
