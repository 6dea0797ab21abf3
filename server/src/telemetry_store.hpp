// Telemetry samples, durable in the server's SQLite file (table `telemetry`, created on first
// use beside the store's own tables). The key is (mission, vehicle, t): a vehicle that re-sends
// a buffered batch after a Wi-Fi dropout adds nothing twice (INSERT OR IGNORE, first copy wins).
// One transaction per batch, committed before insert() returns, so that what the server
// acknowledges is on disk (WAL, synchronous=FULL). Private to server/src.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace waverley::server {

class Database;

struct TelemetryRow {
  double t = 0.0;
  std::string json;  // the validated sample, compact JSON
};

struct TelemetryInsert {
  std::size_t accepted = 0;    // samples new to the store
  std::size_t duplicates = 0;  // samples whose (mission, vehicle, t) was already stored
  std::vector<bool> inserted;  // per input sample: true when it was new
  // The vehicle's latest t in this mission before the batch (nothing if it had none).
  std::optional<double> previous_last_t;
};

struct TelemetryPage {
  std::vector<std::string> samples;  // compact JSON, ascending t
  bool more = false;                 // further samples after the last one returned
};

class TelemetryStore {
 public:
  // `keep_per_vehicle`: samples kept per (mission, vehicle), the latest by t (0: all). Older
  // ones are deleted in the inserting transaction, at most kPruneBatch at a time, once at least
  // kPruneEvery new samples arrived since the vehicle's last prune (so the bound is
  // keep_per_vehicle + kPruneEvery samples, and the cost of finding the cut is paid rarely).
  explicit TelemetryStore(Database& db, std::size_t keep_per_vehicle = 0);

  // Stores the batch in one transaction; returns once it is committed. Throws Error(kInternal)
  // (after rolling back) when the database fails.
  TelemetryInsert insert(const std::string& mission, const std::string& vehicle,
                         const std::vector<TelemetryRow>& rows);

  // Samples with t > after (every sample when `after` is nothing), ascending, at most `limit`.
  TelemetryPage since(const std::string& mission, const std::string& vehicle,
                      std::optional<double> after, std::size_t limit);

 private:
  static constexpr std::size_t kPruneEvery = 1000;
  static constexpr std::size_t kPruneBatch = 8192;  // > kMaxTelemetryBatch: pruning keeps up
  static constexpr std::int64_t kKeepFreePages = 1024;
  static constexpr std::int64_t kReclaimPages = 2048;

  // Under the database mutex, inside the insert's transaction; true when it deleted rows.
  bool prune_if_due(const std::string& mission, const std::string& vehicle, std::size_t accepted);

  Database& db_;
  std::size_t keep_;
  std::map<std::string, std::size_t> added_since_prune_;  // "mission\nvehicle" -> samples
};

}  // namespace waverley::server
