// Telemetry samples, durable in the server's SQLite file (table `telemetry`, created on first
// use beside the store's own tables). The key is (mission, vehicle, t): a vehicle that re-sends
// a buffered batch after a Wi-Fi dropout adds nothing twice (INSERT OR IGNORE, first copy wins).
// One transaction per batch, committed before insert() returns, so that what the server
// acknowledges is on disk (WAL, synchronous=FULL). Private to server/src.
#pragma once

#include <cstddef>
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
  explicit TelemetryStore(Database& db);

  // Stores the batch in one transaction; returns once it is committed. Throws Error(kInternal)
  // (after rolling back) when the database fails.
  TelemetryInsert insert(const std::string& mission, const std::string& vehicle,
                         const std::vector<TelemetryRow>& rows);

  // Samples with t > after (every sample when `after` is nothing), ascending, at most `limit`.
  TelemetryPage since(const std::string& mission, const std::string& vehicle,
                      std::optional<double> after, std::size_t limit);

 private:
  Database& db_;
};

}  // namespace waverley::server
